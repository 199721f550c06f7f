// The planar robots of the paper's pick-and-place experiment (docs/method.md §5A;
// samples/pick_and_place/robots/):
//   teacher  4 arm links of 4.0 ("arm0".."arm3"), student  10 arm links of 2.0 ("arm0".."arm9"),
//   both with two fingers of 3 links of 2.0 at the wrist: "lf0".."lf2" then "rf0".."rf2";
//   frame "wrist" = end of the last arm link; limits |q| ≤ 2π − 0.2, |q̇| ≤ 10.
// The same robots written as JSON are in docs/execution.md.
#pragma once

#include "segue/robot/planar_tree.hpp"

#include <memory>

namespace segue::robot {

inline constexpr double paper_position_limit = 2.0 * 3.14159265358979323846 - 0.2;
inline constexpr double paper_velocity_limit = 10.0;

// A planar arm of `arm_links` links of `arm_length` with the paper's two-finger gripper.
std::shared_ptr<PlanarTree> planar_arm_with_gripper(int arm_links, double arm_length);
std::shared_ptr<PlanarTree> paper_teacher(); // 4 × 4.0 + fingers: 10 joints
std::shared_ptr<PlanarTree> paper_student(); // 10 × 2.0 + fingers: 16 joints

} // namespace segue::robot
