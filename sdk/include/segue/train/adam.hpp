// Adam (Kingma & Ba) with a learning-rate schedule and global-norm gradient clipping.
// Deterministic: the same gradients give the same parameters bit for bit.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string_view>

namespace segue::train {

enum class Decay {
   constant, // lr
   cosine,   // lr · (f + (1 − f)·½(1 + cos(π t))), t = progress after warm-up ∈ [0, 1]
   step,     // lr · factor^⌊steps after warm-up / step_every⌋
};

// "constant", "cosine", "step" (a manifest's /training/schedule) and back; nullopt for any other.
const char          *to_string(Decay decay) noexcept;
std::optional<Decay> decay_from_string(std::string_view name) noexcept;

struct Schedule {
   Decay  decay = Decay::cosine;
   int    warmup_steps = 0;      // linear ramp from lr/warmup_steps to lr
   double final_fraction = 0.05; // cosine: the lr at the last step, as a fraction of lr
   int    step_every = 1000;     // step decay period (steps)
   double step_factor = 0.5;     // step decay factor
};

struct AdamOptions {
   double   learning_rate = 0.01;
   double   beta1 = 0.9;
   double   beta2 = 0.999;
   double   epsilon = 1e-8;
   double   clip_norm = 0.0; // > 0: rescale the gradient to at most this L2 norm before the update
   Schedule schedule;
};

// Everything an Adam instance carries from one step to the next: restoring it continues the same
// sequence of updates bit for bit (checkpoints).
struct AdamState {
   Eigen::VectorXd m;         // first-moment estimate, n
   Eigen::VectorXd v;         // second-moment estimate, n
   int             steps = 0; // steps taken (the schedule's position)
};

class Adam {
 public:
   // n parameters; total_steps is the schedule's horizon (cosine decay reaches its end there).
   Adam(int n, const AdamOptions &options, int total_steps);

   // The learning rate used by the step with 0-based index `step`.
   double learning_rate(int step) const noexcept;
   // θ ← θ − lr · m̂ / (√v̂ + ε). [realtime]: no allocation.
   void      step(Eigen::Ref<Eigen::VectorXd>              theta,
                  const Eigen::Ref<const Eigen::VectorXd> &grad) noexcept;
   int       steps_taken() const noexcept { return t_; }
   AdamState state() const { return {m_, v_, t_}; }
   // Continues from `state`; throws std::invalid_argument when its sizes are not n or steps < 0.
   void restore(const AdamState &state);
   // The gradient norm before clipping at the last step.
   double last_gradient_norm() const noexcept { return last_norm_; }

 private:
   AdamOptions     options_;
   int             total_steps_;
   int             t_ = 0;
   double          last_norm_ = 0.0;
   Eigen::VectorXd m_, v_, g_;
};

} // namespace segue::train
