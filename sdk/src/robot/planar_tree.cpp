#include "segue/robot/planar_tree.hpp"

#include <fmt/format.h>

#include <cmath>

namespace segue::robot {

namespace {

struct PlanarCache final : KinematicsCache {
   explicit PlanarCache(int n) : theta(n), joint_position(2, n), link_end(2, n) {}
   Eigen::VectorXd  theta;          // absolute angle of each link
   Eigen::Matrix2Xd joint_position; // where each joint sits
   Eigen::Matrix2Xd link_end;       // the joint's frame
};

const PlanarCache &planar(const KinematicsCache &cache) noexcept {
   return static_cast<const PlanarCache &>(cache);
}

} // namespace

PlanarTree::PlanarTree(std::vector<PlanarJoint> joints, std::vector<FrameAlias> frames)
    : joints_(std::move(joints)) {
   if (joints_.empty())
      throw ModelError("a planar robot needs at least one joint");
   for (std::size_t i = 0; i < joints_.size(); ++i) {
      const PlanarJoint &j = joints_[i];
      if (j.name.empty())
         throw ModelError(fmt::format("joint {}: the name is empty", i));
      for (std::size_t k = 0; k < i; ++k)
         if (joints_[k].name == j.name)
            throw ModelError(
                fmt::format("joint {} ('{}'): the name is already used by joint {}", i, j.name, k));
      int parent = -1;
      if (!j.parent.empty()) {
         for (std::size_t k = 0; k < i; ++k)
            if (joints_[k].name == j.parent)
               parent = int(k);
         if (parent < 0)
            throw ModelError(
                fmt::format("joint {} ('{}'): parent '{}' is not a joint declared before it", i,
                            j.name, j.parent));
      }
      if (!(j.length > 0.0) || !std::isfinite(j.length))
         throw ModelError(
             fmt::format("joint {} ('{}'): the link length must be a positive number, got {}", i,
                         j.name, j.length));
      if (!(j.limits.lower <= j.limits.upper) || std::isnan(j.limits.lower) ||
          std::isnan(j.limits.upper))
         throw ModelError(fmt::format("joint {} ('{}'): the limits [{}, {}] are not an interval", i,
                                      j.name, j.limits.lower, j.limits.upper));
      if (!(j.limits.velocity > 0.0) || !std::isfinite(j.limits.velocity))
         throw ModelError(
             fmt::format("joint {} ('{}'): the velocity limit must be positive, got {}", i, j.name,
                         j.limits.velocity));
      parents_.push_back(parent);
      std::vector<int> chain = parent >= 0 ? chains_[std::size_t(parent)] : std::vector<int>{};
      chain.push_back(int(i));
      chains_.push_back(std::move(chain));
      joint_names_.push_back(j.name);
      limits_.push_back(j.limits);
      frame_names_.push_back(j.name);
      frame_joint_.push_back(int(i));
   }
   for (const FrameAlias &f : frames) {
      if (f.name.empty())
         throw ModelError("a frame has an empty name");
      for (const std::string &existing : frame_names_)
         if (existing == f.name)
            throw ModelError(
                fmt::format("frame '{}': the name is already a joint or frame", f.name));
      int joint = -1;
      for (std::size_t k = 0; k < joints_.size(); ++k)
         if (joints_[k].name == f.joint)
            joint = int(k);
      if (joint < 0)
         throw ModelError(fmt::format("frame '{}': '{}' is not a joint", f.name, f.joint));
      frame_names_.push_back(f.name);
      frame_joint_.push_back(joint);
   }
}

std::unique_ptr<KinematicsCache> PlanarTree::make_cache() const {
   return std::make_unique<PlanarCache>(dof());
}

void PlanarTree::forward(const Eigen::Ref<const Eigen::VectorXd> &q,
                         KinematicsCache                         &cache) const noexcept {
   auto &c = static_cast<PlanarCache &>(cache);
   // Parents precede children, so one pass in joint order sees every parent already placed.
   for (int i = 0; i < dof(); ++i) {
      const int p = parents_[std::size_t(i)];
      c.theta[i] = (p >= 0 ? c.theta[p] : 0.0) + q[i];
      c.joint_position.col(i) =
          p >= 0 ? Eigen::Vector2d(c.link_end.col(p)) : Eigen::Vector2d::Zero();
      const double length = joints_[std::size_t(i)].length;
      c.link_end(0, i) = c.joint_position(0, i) + length * std::cos(c.theta[i]);
      c.link_end(1, i) = c.joint_position(1, i) + length * std::sin(c.theta[i]);
   }
}

void PlanarTree::frame_position(const KinematicsCache      &cache,
                                int                         frame,
                                Eigen::Ref<Eigen::VectorXd> out) const noexcept {
   out = planar(cache).link_end.col(frame_joint(frame));
}

void PlanarTree::frame_orientation(const KinematicsCache      &cache,
                                   int                         frame,
                                   Eigen::Ref<Eigen::VectorXd> out) const noexcept {
   const double theta = planar(cache).theta[frame_joint(frame)];
   out[0] = std::cos(theta);
   out[1] = std::sin(theta);
}

void PlanarTree::position_jacobian(const KinematicsCache      &cache,
                                   int                         frame,
                                   Eigen::Ref<Eigen::MatrixXd> J) const noexcept {
   const PlanarCache &c = planar(cache);
   const int          joint = frame_joint(frame);
   const double       x = c.link_end(0, joint), y = c.link_end(1, joint);
   J.setZero();
   // A revolute joint at p moves the point e with velocity ẑ × (e − p) per unit q̇.
   for (const int a : chains_[std::size_t(joint)]) {
      J(0, a) = -(y - c.joint_position(1, a));
      J(1, a) = x - c.joint_position(0, a);
   }
}

void PlanarTree::orientation_jacobian(const KinematicsCache &,
                                      int                         frame,
                                      Eigen::Ref<Eigen::MatrixXd> J) const noexcept {
   J.setZero();
   for (const int a : chains_[std::size_t(frame_joint(frame))])
      J(0, a) = 1.0;
}

} // namespace segue::robot
