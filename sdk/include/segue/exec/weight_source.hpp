// Where the executor gets W(s), the blend weights of eq. (3) (METHOD.md §3). The learned
// WeightModel is adapted to it by the host; FixedWeights is a constant diagonal W for tests and
// hand-made sequences.
#pragma once

#include "segue/compose/blend_layout.hpp"

#include <Eigen/Core>

#include <vector>

namespace segue::exec {

struct WeightSource {
   virtual ~WeightSource() = default;

   // W (n_z × n_z, preallocated by the caller, overwritten) = W(s), symmetric positive
   // semi-definite, rows and columns in z order (BlendLayout::Channel::z_offset). [realtime]
   virtual void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept = 0;
   // w (one per skill, overwritten) = each skill's scalar weight at s, for logging. [realtime]
   virtual void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept = 0;
};

// A constant diagonal W = diag(w_1 I_1, ..., w_K I_K), one weight per skill.
class FixedWeights final : public WeightSource {
 public:
   // Throws std::invalid_argument when the number of weights differs from the layout's skills or a
   // weight is negative or not finite.
   FixedWeights(const BlendLayout &layout, std::vector<double> skill_weights);

   void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept override;
   void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept override;

 private:
   Eigen::VectorXd w_;        // per skill
   Eigen::VectorXd diagonal_; // per z entry
};

} // namespace segue::exec
