// Where the executor gets W(s), the blend weights of eq. (3) (docs/method.md §3). The learned
// WeightModel is adapted to it by the host; FixedWeights is a constant diagonal W for tests and
// hand-made sequences.
#pragma once

#include "segue/compose/blend_layout.hpp"

#include <Eigen/Core>

#include <vector>

namespace segue::exec {

struct StepRecord;

struct WeightSource {
   virtual ~WeightSource() = default;

   // Called by Executor::reset(): a source with state (SequentialWeights) starts over. [realtime]
   virtual void reset() noexcept {}
   // Called after every successful step with what it did (a state-driven source decides its next
   // weights from it). [realtime]
   virtual void observe(const StepRecord & /*record*/) noexcept {}

   // W (n_z × n_z, preallocated by the caller, overwritten) = W(s), symmetric positive
   // semi-definite, rows and columns in z order (BlendLayout::Channel::z_offset). [realtime]
   virtual void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept = 0;
   // w (one per skill, overwritten) = each skill's scalar weight at s, for logging. [realtime]
   virtual void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept = 0;
};

// W = diag(w_1 I_1, ..., w_K I_K) from one weight per skill (`w`, layout order). [realtime]
void diagonal_weights(const BlendLayout                       &layout,
                      const Eigen::Ref<const Eigen::VectorXd> &w,
                      Eigen::Ref<Eigen::MatrixXd>              W) noexcept;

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

// The manual sequence, without blending (what the paper's pouring experiment compares against):
// the skills of `order` run one at a time at full weight, each until its speed — the norm of its
// desired displacement per step — falls below `speed_fraction` of the peak it reached, then the
// next. A skill of another softmax group keeps the weight it was given last (a closed hand stays
// closed); a group none of whose skills has run yet has weight 0 (its quantities hold still).
class SequentialWeights final : public WeightSource {
 public:
   // `order`: skill indices in layout order (a skill may appear more than once). Throws
   // std::invalid_argument on an empty order, an index out of range, a fraction outside (0, 1) or
   // min_steps < 1.
   SequentialWeights(const BlendLayout &layout,
                     std::vector<int>   order,
                     double             speed_fraction = 0.01,
                     int                min_steps = 5);

   void reset() noexcept override;
   void observe(const StepRecord &record) noexcept override;
   void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept override;
   void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept override;

   // Index into `order` of the running skill.
   int stage() const noexcept { return stage_; }

 private:
   const BlendLayout *layout_;
   std::vector<int>   order_;
   std::vector<int>   group_of_; // per skill
   double             fraction_;
   int                min_steps_;
   int                stage_ = 0, steps_in_stage_ = 0;
   double             peak_ = 0.0;
   Eigen::VectorXd    w_; // per skill
};

} // namespace segue::exec
