// Spatial serial chains read from URDF (docs/execution.md "URDF robots").
//
// urdfdom parses the file; each chain from a base link to a tip link becomes a KDL::Chain, whose
// forward kinematics (ChainFkSolverPos_recursive) and Jacobians (ChainJntToJacSolver) the model
// reports. Several chains may share the base (e.g. both arms of a humanoid from its torso): q holds
// every moving joint once, in chain order, so a joint two chains pass through is one column of
// both.
//
// Positions are in the base link's frame (R³); orientations are unit quaternions (w, x, y, z) of
// the link frame in the base frame, w ≥ 0; the orientation Jacobian is the base-frame angular
// velocity Jacobian, which is the derivative of segue::log_map's world-frame rotation vector.
#pragma once

#include "segue/robot/model.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace segue::robot {

// A URDF that cannot be loaded, or options that do not fit it. `field` names the option at fault,
// relative to UrdfOptions: "file", "base", "chains/<i>/tip", "frames/<name>"; empty when the URDF
// text itself is at fault. The message says what to try (e.g. the closest link names).
struct UrdfError : ModelError {
   UrdfError(std::string field_, const std::string &message)
       : ModelError(message), field(std::move(field_)) {}
   std::string field;
};

// An extra frame name for a link of one of the chains (e.g. "tool" → "/wam7").
struct LinkAlias {
   std::string name;
   std::string link;
};

// An actuated joint outside the URDF's chains (e.g. the finger of a hand the URDF does not model):
// it comes after the chains' joints in q and moves no frame.
struct ExtraJoint {
   std::string name;
   JointLimits limits;
};

struct UrdfOptions {
   // The link every chain starts from; positions and orientations are in its frame.
   std::string base;
   // The last link of each chain; each must be a descendant of `base`. At least one.
   std::vector<std::string> tips;
   std::vector<LinkAlias>   frames;
   // [rad/s or m/s] for a joint whose URDF gives no positive velocity limit (a continuous joint
   // without <limit>, or velocity="0").
   double default_velocity = 1.0;
   // [rad] the range reported for a continuous joint: [−r, r].
   double continuous_range = 1e6;
   // Joints outside the chains, after their joints in q (a hand the URDF does not model).
   std::vector<ExtraJoint> extra_joints{};
};

class UrdfChain final : public RobotModel {
 public:
   // Parses `urdf` (the XML text; `source` names it in messages, e.g. the file path). Throws
   // UrdfError: malformed URDF, unknown or non-descendant link, unsupported joint type (floating,
   // planar) or a mimic joint on a chain, a chain without moving joints, a duplicate frame name.
   UrdfChain(const std::string &urdf, const UrdfOptions &options, std::string source = "URDF");
   // Reads the file (UrdfError with field "file" when it cannot be read) and parses it.
   static std::shared_ptr<UrdfChain> load(const std::filesystem::path &file,
                                          const UrdfOptions           &options);
   ~UrdfChain() override;

   int dof() const noexcept override { return int(joint_names_.size()); }
   int workspace_dim() const noexcept override { return 3; }
   const std::vector<std::string> &joint_names() const noexcept override { return joint_names_; }
   // From the URDF's <limit>: lower, upper, velocity (metres for a prismatic joint).
   const std::vector<JointLimits> &limits() const noexcept override { return limits_; }
   // The base link, then each chain's links in order (a link two chains share is listed once),
   // then the aliases.
   const std::vector<std::string> &frame_names() const noexcept override { return frame_names_; }

   const std::string &robot_name() const noexcept { return robot_name_; }
   const std::string &base_link() const noexcept { return base_; }
   int                chain_count() const noexcept { return int(chains_.size()); }
   // The q indices of chain c's moving joints, base to tip.
   const std::vector<int> &chain_joints(int chain) const noexcept;
   // The frames of chain c's links, base to tip: the base frame (0), then one per URDF link on the
   // way (a link shared with an earlier chain is that chain's frame). What a drawing of the robot
   // joins with segments.
   const std::vector<int> &chain_frames(int chain) const noexcept;
   // The chain a frame is computed on (0 for the base frame), and the URDF link it is.
   int                frame_chain(int frame) const noexcept;
   const std::string &frame_link(int frame) const noexcept;

   // The cache holds its own copy of the KDL chains and solvers: it stays valid on its own.
   std::unique_ptr<KinematicsCache> make_cache() const override;
   // One KDL forward pass per chain. [realtime] (no allocation: tests/robot)
   void forward(const Eigen::Ref<const Eigen::VectorXd> &q,
                KinematicsCache                         &cache) const noexcept override;
   void frame_position(const KinematicsCache      &cache,
                       int                         frame,
                       Eigen::Ref<Eigen::VectorXd> out) const noexcept override;
   void frame_orientation(const KinematicsCache      &cache,
                          int                         frame,
                          Eigen::Ref<Eigen::VectorXd> out) const noexcept override;
   // KDL's Jacobian up to the frame's segment, reference point at the frame origin, in base
   // coordinates; computed on the first query of a frame after forward(), reused by the other.
   void position_jacobian(const KinematicsCache      &cache,
                          int                         frame,
                          Eigen::Ref<Eigen::MatrixXd> J) const noexcept override;
   void orientation_jacobian(const KinematicsCache      &cache,
                             int                         frame,
                             Eigen::Ref<Eigen::MatrixXd> J) const noexcept override;

   struct Chains; // the KDL chains (urdf_chain.cpp)

 private:
   struct Frame {
      std::string link;
      int         chain = 0;
      int         segments = 0; // KDL segments from the base to this link (0: the base itself)
   };

   std::string                   robot_name_;
   std::string                   base_;
   std::vector<std::string>      joint_names_;
   std::vector<JointLimits>      limits_;
   std::vector<std::string>      frame_names_;
   std::vector<Frame>            frames_;
   std::vector<std::vector<int>> chains_;       // per chain: q index of each moving joint
   std::vector<std::vector<int>> chain_frames_; // per chain: frame index of each link
   std::unique_ptr<const Chains> kdl_;
};

} // namespace segue::robot
