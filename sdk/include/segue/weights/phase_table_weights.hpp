// The per-phase fit (/weights/type "phase_table"; the paper's comparison of §V-A): no network, W(s)
// fitted independently at every demonstrated phase.
// With diagonal W and only the shared-variable equalities the QP has the closed form
// z*_q = Σ_k w_k ẑ_k, and the loss (6) becomes, per sample, a small convex QP in the skill weights:
//   min_w Σ_q (1/m_q) ‖Σ_{k on q} w_k (z̃_q − ẑ_k)‖²   s.t. Σ_{k in g} w_k = 1 per group, w ≥ 0,
// solved with segue::qp::Solver. Between the demonstrated phases the weights are interpolated
// linearly; outside, held. It has no parameters to train.
#pragma once

#include "segue/weights/weight_model.hpp"

#include <Eigen/Core>

#include <span>

namespace segue::weights {

class PhaseTableWeights final : public WeightModel {
 public:
   // phases: sorted, strictly increasing; weights: n_skills × phases.size().
   PhaseTableWeights(SkillBlocks blocks, Eigen::VectorXd phases, Eigen::MatrixXd weights);

   // Fits one weight vector per sample (samples sorted by phase; equal phases are averaged).
   // phases[i], z_hat.col(i), z_tilde.col(i) as in segue::train::Sample.
   static PhaseTableWeights fit(const BlendLayout                       &layout,
                                std::span<const double>                  phases,
                                const Eigen::Ref<const Eigen::MatrixXd> &z_hat,
                                const Eigen::Ref<const Eigen::MatrixXd> &z_tilde);

   std::string                  type() const override { return to_string(WeightType::phase_table); }
   bool                         is_diagonal() const noexcept override { return true; }
   std::unique_ptr<WeightModel> clone() const override;
   int                          n_parameters() const noexcept override { return 0; }
   void get_parameters(Eigen::Ref<Eigen::VectorXd>) const noexcept override {}
   void set_parameters(const Eigen::Ref<const Eigen::VectorXd> &) noexcept override {}
   std::unique_ptr<Workspace> make_workspace(int capacity = 1) const override;
   void forward_batch(std::span<const double> phases, Workspace &ws) const noexcept override;
   void backward_batch(Workspace &, Eigen::Ref<Eigen::VectorXd>) const noexcept override {}
   nlohmann::json to_json() const override;

   static PhaseTableWeights from_json(const nlohmann::json &json, const SkillBlocks &blocks);

   const Eigen::VectorXd &phases() const noexcept { return phases_; }
   const Eigen::MatrixXd &table() const noexcept { return weights_; }

 protected:
   void batch_skill_weights(const Workspace            &ws,
                            int                         b,
                            Eigen::Ref<Eigen::VectorXd> w) const noexcept override;

 private:
   Eigen::VectorXd phases_;
   Eigen::MatrixXd weights_;
};

} // namespace segue::weights
