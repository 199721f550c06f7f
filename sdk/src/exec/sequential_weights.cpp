#include "segue/exec/executor.hpp"
#include "segue/exec/weight_source.hpp"

#include <stdexcept>
#include <string>

namespace segue::exec {

SequentialWeights::SequentialWeights(const BlendLayout &layout,
                                     std::vector<int>   order,
                                     double             speed_fraction,
                                     int                min_steps)
    : layout_(&layout), order_(std::move(order)), group_of_(layout.skills.size(), -1),
      fraction_(speed_fraction), min_steps_(min_steps) {
   if (order_.empty())
      throw std::invalid_argument("SequentialWeights: the order names no skill");
   for (int k : order_)
      if (k < 0 || k >= int(layout.skills.size()))
         throw std::invalid_argument("SequentialWeights: skill index " + std::to_string(k) +
                                     " out of range");
   if (!(speed_fraction > 0.0 && speed_fraction < 1.0))
      throw std::invalid_argument("SequentialWeights: speed_fraction must be in (0, 1)");
   if (min_steps < 1)
      throw std::invalid_argument("SequentialWeights: min_steps must be at least 1");
   for (std::size_t g = 0; g < layout.groups.size(); ++g)
      for (int k : layout.groups[g])
         group_of_[std::size_t(k)] = int(g);
   reset();
}

void SequentialWeights::reset() noexcept {
   stage_ = 0;
   steps_in_stage_ = 0;
   peak_ = 0.0;
   w_.setZero(Eigen::Index(layout_->skills.size()));
   w_[order_[0]] = 1.0;
}

void SequentialWeights::observe(const StepRecord &record) noexcept {
   const auto  &skill = layout_->skills[std::size_t(order_[std::size_t(stage_)])];
   const double speed = record.d.segment(skill.z_offset, skill.z_dim).norm();
   peak_ = std::max(peak_, speed);
   ++steps_in_stage_;
   if (stage_ + 1 == int(order_.size()) || steps_in_stage_ < min_steps_ ||
       speed > fraction_ * peak_)
      return;
   ++stage_; // the next skill takes over its group alone; other groups keep theirs
   steps_in_stage_ = 0;
   peak_ = 0.0;
   const int next = order_[std::size_t(stage_)];
   for (int k : layout_->groups[std::size_t(group_of_[std::size_t(next)])])
      w_[k] = 0.0;
   w_[next] = 1.0;
}

void SequentialWeights::weights(double, Eigen::Ref<Eigen::MatrixXd> W) noexcept {
   diagonal_weights(*layout_, w_, W);
}

void SequentialWeights::skill_weights(double, Eigen::Ref<Eigen::VectorXd> w) noexcept {
   w = w_;
}

} // namespace segue::exec
