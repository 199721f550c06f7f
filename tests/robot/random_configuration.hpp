// A configuration drawn uniformly within a robot model's joint limits (the robot tests' shared
// helper).
#pragma once

#include "segue/robot/model.hpp"

#include <Eigen/Core>

#include <random>

namespace segue::robot::testing {

inline Eigen::VectorXd random_within_limits(const RobotModel &model, std::mt19937 &rng) {
   Eigen::VectorXd q(model.dof());
   for (int i = 0; i < model.dof(); ++i) {
      const JointLimits &l = model.limits()[std::size_t(i)];
      q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
   }
   return q;
}

} // namespace segue::robot::testing
