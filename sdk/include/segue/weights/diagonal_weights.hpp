// Diagonal W (eq. 7): an MLP maps s to one logit per skill, one softmax per layout group turns them
// into weights w_k > 0 summing to 1 in each group, W = diag(w_1 I_{z_dim_1}, …, w_K I_{z_dim_K}).
#pragma once

#include "segue/weights/mlp.hpp"
#include "segue/weights/weight_model.hpp"

namespace segue::weights {

struct DiagonalOptions {
   std::vector<int> hidden{20, 20}; // hidden layer sizes of the phase → logits network
   Activation       activation = Activation::silu;
   double           negative_slope = 0.01; // LeakyReLU only
   // Logits more than this far below their group's maximum are clamped to it: the weight stays
   // ≥ e^logit_floor / K and never becomes a denormal (the reference's softmax saturated into
   // denormals, docs/method.md §6). Clamped entries pass no gradient.
   double logit_floor = -30.0;
};

class DiagonalWeights final : public WeightModel {
 public:
   // A freshly initialised network (PyTorch-style uniform init from `seed`).
   DiagonalWeights(const BlendLayout &layout, const DiagonalOptions &options, std::uint64_t seed);
   // A given network; its output size must be the layout's skill count.
   DiagonalWeights(SkillBlocks blocks, Mlp network, double logit_floor = -30.0);

   std::string                  type() const override { return to_string(WeightType::diagonal); }
   bool                         is_diagonal() const noexcept override { return true; }
   std::unique_ptr<WeightModel> clone() const override;
   int  n_parameters() const noexcept override { return network_.n_parameters(); }
   void get_parameters(Eigen::Ref<Eigen::VectorXd> theta) const noexcept override;
   void set_parameters(const Eigen::Ref<const Eigen::VectorXd> &theta) noexcept override;
   std::unique_ptr<Workspace> make_workspace(int capacity = 1) const override;
   void forward_batch(std::span<const double> phases, Workspace &ws) const noexcept override;
   void backward_batch(Workspace &ws, Eigen::Ref<Eigen::VectorXd> grad) const noexcept override;
   nlohmann::json to_json() const override;

   const Mlp &network() const noexcept { return network_; }
   double     logit_floor() const noexcept { return logit_floor_; }

   // Used by FullWeights, which embeds a diagonal model: the per-skill weights of the last
   // forward_batch (n_skills × batch), and backward from dL/dw (n_skills × batch).
   struct Pass;
   std::unique_ptr<Pass>  make_pass(int capacity) const;
   void                   forward_pass(std::span<const double> phases, Pass &pass) const noexcept;
   const Eigen::MatrixXd &pass_weights(const Pass &pass) const noexcept;
   void                   backward_pass(const Eigen::Ref<const Eigen::MatrixXd> &dL_dw,
                                        Pass                                    &pass,
                                        Eigen::Ref<Eigen::VectorXd>              grad) const noexcept;

 protected:
   void batch_skill_weights(const Workspace            &ws,
                            int                         b,
                            Eigen::Ref<Eigen::VectorXd> w) const noexcept override;

 private:
   Mlp    network_;
   double logit_floor_;
};

// Deleter-visible definition so unique_ptr<Pass> works in user code.
struct DiagonalWeights::Pass {
   Mlp::Cache      cache;
   Eigen::MatrixXd input;   // 1 × capacity
   Eigen::MatrixXd w;       // n_skills × capacity
   Eigen::MatrixXd clamped; // n_skills × capacity, 1 where the logit hit the floor
   Eigen::MatrixXd d_logit; // n_skills × capacity
};

} // namespace segue::weights
