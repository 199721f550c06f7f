// The robot as the executor sees it: joints with limits, named frames, forward kinematics and the
// frame Jacobians that linearise a task quantity at the current joint angles (docs/method.md §2,
// eq. 5).
//
// A model is immutable after construction and may be shared between threads; every per-step result
// lives in a KinematicsCache the caller owns (one per control loop), made by the model that fills
// it. Planar models (PlanarTree) work in the plane (positions in R², orientations as unit vectors
// (cos θ, sin θ)); a spatial serial chain (e.g. from URDF) implements the same interface with
// positions in R³ and orientations as unit quaternions (w, x, y, z).
#pragma once

#include "segue/geometry/manifold.hpp"

#include <Eigen/Core>

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace segue::robot {

// A robot description that cannot be built. When it comes from JSON the message starts with the
// JSON pointer of the offending value (e.g. "/robot/joints/3/length: expected a positive number");
// the caller prefixes the file name.
struct ModelError : std::runtime_error {
   using std::runtime_error::runtime_error;
};

struct JointLimits {
   double lower = 0.0;    // [rad]
   double upper = 0.0;    // [rad], ≥ lower
   double velocity = 0.0; // [rad/s], > 0: |q̇| ≤ velocity
};

// Scratch of one forward pass, owned by the caller, created by RobotModel::make_cache() and only
// meaningful to the model that created it.
class KinematicsCache {
 public:
   virtual ~KinematicsCache() = default;
};

class RobotModel {
 public:
   virtual ~RobotModel() = default;

   // Number of joints, the size of q.
   virtual int dof() const noexcept = 0;
   // 2 for planar models, 3 for spatial ones: the size of a frame position.
   virtual int workspace_dim() const noexcept = 0;
   // Joint names in q order.
   virtual const std::vector<std::string> &joint_names() const noexcept = 0;
   // Limits in q order.
   virtual const std::vector<JointLimits> &limits() const noexcept = 0;
   // Every frame a quantity can be bound to, in frame-index order.
   virtual const std::vector<std::string> &frame_names() const noexcept = 0;

   // How the model reports a frame orientation: planar unit_vector (dim 2, tangent 1, the angle);
   // spatial unit_quaternion (dim 4, tangent 3, the world-frame rotation vector).
   Geometry orientation_geometry() const noexcept {
      return workspace_dim() == 2 ? Geometry::unit_vector : Geometry::unit_quaternion;
   }
   int orientation_dim() const noexcept { return workspace_dim() == 2 ? 2 : 4; }
   int orientation_tangent_dim() const noexcept { return workspace_dim() == 2 ? 1 : 3; }

   // −1 when absent.
   int joint_index(std::string_view name) const noexcept;
   int frame_index(std::string_view name) const noexcept;

   // A cache sized for this model. Not real-time.
   virtual std::unique_ptr<KinematicsCache> make_cache() const = 0;

   // Fills `cache` with the kinematics at q (size dof()). Must precede the queries below.
   // [realtime]
   virtual void forward(const Eigen::Ref<const Eigen::VectorXd> &q,
                        KinematicsCache                         &cache) const noexcept = 0;

   // out (workspace_dim()) = position of frame `frame` in the base frame. [realtime]
   virtual void frame_position(const KinematicsCache      &cache,
                               int                         frame,
                               Eigen::Ref<Eigen::VectorXd> out) const noexcept = 0;
   // out (orientation_dim()) = orientation of the frame. [realtime]
   virtual void frame_orientation(const KinematicsCache      &cache,
                                  int                         frame,
                                  Eigen::Ref<Eigen::VectorXd> out) const noexcept = 0;
   // J (workspace_dim() × dof(), overwritten) = ∂ position / ∂q. [realtime]
   virtual void position_jacobian(const KinematicsCache      &cache,
                                  int                         frame,
                                  Eigen::Ref<Eigen::MatrixXd> J) const noexcept = 0;
   // J (orientation_tangent_dim() × dof(), overwritten): the orientation Jacobian in the tangent
   // coordinates of segue::log_map, i.e. Log_{x(q)}(x(q + δ)) ≈ J δ. Planar: ones on the frame's
   // chain; spatial: the world-frame angular-velocity Jacobian. [realtime]
   virtual void orientation_jacobian(const KinematicsCache      &cache,
                                     int                         frame,
                                     Eigen::Ref<Eigen::MatrixXd> J) const noexcept = 0;
};

} // namespace segue::robot
