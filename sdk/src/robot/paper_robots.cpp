#include "segue/robot/paper_robots.hpp"

#include <string>

namespace segue::robot {

std::shared_ptr<PlanarTree> planar_arm_with_gripper(int arm_links, double arm_length) {
   const JointLimits limits{-paper_position_limit, paper_position_limit, paper_velocity_limit};
   std::vector<PlanarJoint> joints;
   std::string              parent;
   for (int i = 0; i < arm_links; ++i) {
      joints.push_back({"arm" + std::to_string(i), parent, arm_length, limits});
      parent = joints.back().name;
   }
   const std::string wrist = parent;
   for (const char *finger : {"lf", "rf"}) {
      parent = wrist;
      for (int i = 0; i < 3; ++i) {
         joints.push_back({finger + std::to_string(i), parent, 2.0, limits});
         parent = joints.back().name;
      }
   }
   return std::make_shared<PlanarTree>(std::move(joints),
                                       std::vector<FrameAlias>{{"wrist", wrist}});
}

std::shared_ptr<PlanarTree> paper_teacher() {
   return planar_arm_with_gripper(4, 4.0);
}
std::shared_ptr<PlanarTree> paper_student() {
   return planar_arm_with_gripper(10, 2.0);
}

} // namespace segue::robot
