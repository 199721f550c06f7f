// A planar kinematic tree of revolute joints (docs/method.md §5A; samples/pick_and_place/robots/).
//
// Each joint's angle adds to its parent's absolute angle; a joint sits at the end of its parent's
// link (the base joints at the origin); its own link of `length` follows it. The frame of a joint
// is the end of its link; extra frame names may alias joints (e.g. "wrist" → "arm3").
#pragma once

#include "segue/robot/model.hpp"

#include <string>
#include <utility>
#include <vector>

namespace segue::robot {

struct PlanarJoint {
   std::string name;
   std::string parent; // a joint declared earlier, or "" for the base
   double      length = 0.0;
   JointLimits limits;
};

// A named frame at the end of a joint's link.
struct FrameAlias {
   std::string name;
   std::string joint;
};

class PlanarTree final : public RobotModel {
 public:
   // Throws ModelError naming the joint or frame at fault (duplicate or empty name, unknown or
   // later parent, non-positive length, lower > upper, non-positive velocity limit, unknown frame
   // joint).
   PlanarTree(std::vector<PlanarJoint> joints, std::vector<FrameAlias> frames = {});

   int                             dof() const noexcept override { return int(joints_.size()); }
   int                             workspace_dim() const noexcept override { return 2; }
   const std::vector<std::string> &joint_names() const noexcept override { return joint_names_; }
   const std::vector<JointLimits> &limits() const noexcept override { return limits_; }
   // The joints' own frames first (frame i = end of joint i's link), then the aliases.
   const std::vector<std::string> &frame_names() const noexcept override { return frame_names_; }

   const std::vector<PlanarJoint> &joints() const noexcept { return joints_; }
   // −1 for a base joint.
   int parent_index(int joint) const noexcept { return parents_[std::size_t(joint)]; }
   // The joint a frame sits on.
   int frame_joint(int frame) const noexcept { return frame_joint_[std::size_t(frame)]; }

   std::unique_ptr<KinematicsCache> make_cache() const override;
   void                             forward(const Eigen::Ref<const Eigen::VectorXd> &q,
                                            KinematicsCache                         &cache) const noexcept override;
   void                             frame_position(const KinematicsCache      &cache,
                                                   int                         frame,
                                                   Eigen::Ref<Eigen::VectorXd> out) const noexcept override;
   void                             frame_orientation(const KinematicsCache      &cache,
                                                      int                         frame,
                                                      Eigen::Ref<Eigen::VectorXd> out) const noexcept override;
   void                             position_jacobian(const KinematicsCache      &cache,
                                                      int                         frame,
                                                      Eigen::Ref<Eigen::MatrixXd> J) const noexcept override;
   void                             orientation_jacobian(const KinematicsCache      &cache,
                                                         int                         frame,
                                                         Eigen::Ref<Eigen::MatrixXd> J) const noexcept override;

 private:
   std::vector<PlanarJoint>      joints_;
   std::vector<std::string>      joint_names_;
   std::vector<JointLimits>      limits_;
   std::vector<std::string>      frame_names_;
   std::vector<int>              parents_;
   std::vector<int>              frame_joint_;
   std::vector<std::vector<int>> chains_; // per joint: it and its ancestors, base first
};

} // namespace segue::robot
