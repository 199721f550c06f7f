#include "segue/train/adam.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace segue::train {

const char *to_string(Decay decay) noexcept {
   switch (decay) {
   case Decay::constant:
      return "constant";
   case Decay::cosine:
      return "cosine";
   case Decay::step:
      return "step";
   }
   return "cosine";
}

std::optional<Decay> decay_from_string(std::string_view name) noexcept {
   for (const auto decay : {Decay::constant, Decay::cosine, Decay::step})
      if (name == to_string(decay))
         return decay;
   return std::nullopt;
}

Adam::Adam(int n, const AdamOptions &options, int total_steps)
    : options_(options), total_steps_(std::max(total_steps, 1)), m_(Eigen::VectorXd::Zero(n)),
      v_(Eigen::VectorXd::Zero(n)), g_(Eigen::VectorXd::Zero(n)) {}

void Adam::restore(const AdamState &state) {
   if (state.m.size() != m_.size() || state.v.size() != v_.size() || state.steps < 0)
      throw std::invalid_argument(
          fmt::format("Adam state with |m| = {}, |v| = {}, steps = {}: expected {} parameters and "
                      "steps ≥ 0",
                      state.m.size(), state.v.size(), state.steps, m_.size()));
   m_ = state.m;
   v_ = state.v;
   t_ = state.steps;
}

double Adam::learning_rate(int step) const noexcept {
   const auto  &s = options_.schedule;
   const double lr = options_.learning_rate;
   if (step < s.warmup_steps)
      return lr * double(step + 1) / double(s.warmup_steps);
   const int after = step - s.warmup_steps;
   switch (s.decay) {
   case Decay::constant:
      return lr;
   case Decay::cosine: {
      const int    span = std::max(total_steps_ - s.warmup_steps - 1, 1);
      const double t = std::min(double(after) / double(span), 1.0);
      return lr * (s.final_fraction +
                   (1.0 - s.final_fraction) * 0.5 * (1.0 + std::cos(std::numbers::pi * t)));
   }
   case Decay::step:
      return lr * std::pow(s.step_factor, double(after / std::max(s.step_every, 1)));
   }
   return lr;
}

void Adam::step(Eigen::Ref<Eigen::VectorXd>              theta,
                const Eigen::Ref<const Eigen::VectorXd> &grad) noexcept {
   g_ = grad;
   last_norm_ = g_.norm();
   if (options_.clip_norm > 0.0 && last_norm_ > options_.clip_norm)
      g_ *= options_.clip_norm / last_norm_;
   const double lr = learning_rate(t_);
   ++t_;
   const double b1 = options_.beta1, b2 = options_.beta2;
   m_ = b1 * m_ + (1.0 - b1) * g_;
   v_ = b2 * v_ + (1.0 - b2) * g_.cwiseAbs2();
   const double c1 = 1.0 - std::pow(b1, t_), c2 = 1.0 - std::pow(b2, t_);
   theta.array() -= lr * (m_.array() / c1) / ((v_.array() / c2).sqrt() + options_.epsilon);
}

} // namespace segue::train
