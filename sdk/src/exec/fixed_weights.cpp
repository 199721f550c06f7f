#include "segue/exec/weight_source.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace segue::exec {

void diagonal_weights(const BlendLayout                       &layout,
                      const Eigen::Ref<const Eigen::VectorXd> &w,
                      Eigen::Ref<Eigen::MatrixXd>              W) noexcept {
   W.setZero();
   for (std::size_t k = 0; k < layout.skills.size(); ++k) {
      const auto &skill = layout.skills[k];
      W.diagonal().segment(skill.z_offset, skill.z_dim).setConstant(w[Eigen::Index(k)]);
   }
}

FixedWeights::FixedWeights(const BlendLayout &layout, std::vector<double> skill_weights)
    : w_(Eigen::VectorXd::Zero(Eigen::Index(layout.skills.size()))),
      diagonal_(Eigen::VectorXd::Zero(layout.n_z)) {
   if (skill_weights.size() != layout.skills.size())
      throw std::invalid_argument("FixedWeights: " + std::to_string(skill_weights.size()) +
                                  " weights for " + std::to_string(layout.skills.size()) +
                                  " skills");
   for (std::size_t k = 0; k < skill_weights.size(); ++k) {
      const double w = skill_weights[k];
      if (!std::isfinite(w) || w < 0.0)
         throw std::invalid_argument("FixedWeights: the weight of skill '" + layout.skills[k].name +
                                     "' must be finite and ≥ 0, got " + std::to_string(w));
      w_[Eigen::Index(k)] = w;
      const auto &skill = layout.skills[k];
      diagonal_.segment(skill.z_offset, skill.z_dim).setConstant(w);
   }
}

void FixedWeights::weights(double, Eigen::Ref<Eigen::MatrixXd> W) noexcept {
   W.setZero();
   W.diagonal() = diagonal_;
}

void FixedWeights::skill_weights(double, Eigen::Ref<Eigen::VectorXd> w) noexcept {
   w = w_;
}

} // namespace segue::exec
