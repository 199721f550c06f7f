// Inverse kinematics on any RobotModel (planar trees, URDF chains): the joint angles that put one
// or more frames at a position and, optionally, an orientation (docs/execution.md "Inverse
// kinematics").
//
// Bound-constrained damped least squares (Levenberg–Marquardt): with the weighted residual
//   r(q) = [w_p (p* − p(q)); w_o Log_{x(q)}(x*)]   (log_map: R^d difference, rotation vector or
//   angle)
// and its Jacobian J (the model's frame Jacobians, rows scaled by the weights), each iteration
// solves
//   (J_Fᵀ J_F + λ I) δ_F = J_Fᵀ r
// over the free joints F, projects q + δ onto the joint limits (minus `limit_margin`) and accepts
// it when the cost ½|r|² decreases (λ ← λ/3), otherwise rejects it and raises λ (λ ← 4λ). A joint
// is not free when it sits on a limit and the gradient Jᵀr pushes it outward (an active set), so
// the solver converges to the closest point inside the limits instead of sliding along them. q
// never leaves the limits: the start is projected onto them first.
//
// Unreachable targets are no error: the solver returns the closest pose it found
// (converged == false, status stalled: the projected gradient vanished or no step lowers the cost).
// Not real-time (the solver owns its scratch, but the result's q is a new vector); one solver per
// thread.
#pragma once

#include "segue/robot/model.hpp"

#include <Eigen/Core>

#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace segue::robot {

// Where one frame should be. An empty position or orientation leaves it free.
struct IkGoal {
   int             frame = -1;  // RobotModel::frame_index
   Eigen::VectorXd position;    // workspace_dim() (2 planar, 3 spatial), or empty
   Eigen::VectorXd orientation; // orientation_dim(): planar (cos θ, sin θ), spatial (w, x, y, z)
   double          position_weight = 1.0;    // [1/m] scales the position rows of r and J
   double          orientation_weight = 1.0; // [1/rad] scales the orientation rows
};

struct IkOptions {
   int    max_iterations = 200;       // accepted and rejected steps together
   double tolerance = 1e-10;          // converged when |r| (weighted) ≤ tolerance
   double gradient_tolerance = 1e-14; // stalled when |projected Jᵀr|∞ ≤ this (a local minimum)
   double damping = 1e-3;             // initial λ
   double min_damping = 1e-12; // λ stays within [min_damping, max_damping]; a rejected step at
   double max_damping = 1e10;  // max_damping ends the solve as stalled
   double limit_margin = 0.0;  // [rad or m] keep q this far inside each limit (≥ 0)
   // The joints the solver may move (q indices); empty: every joint. The others keep their start.
   std::vector<int> joints{};
   // The metric of the joint steps, one positive weight per q index (empty: all 1): the solver
   // minimises |r|² + λ δᵀ diag(w) δ, so on a redundant robot a joint of higher weight moves less
   // (e.g. w_j = 1 / velocity_limit_j², the least time-scaled motion). Converged poses are the
   // same; which of the poses a redundant robot reaches, and how, follows the metric.
   std::vector<double> joint_weights{};
   // Limit avoidance (weighted least norm, Chan & Dubey 1995): a joint's weight grows by
   // |∂H/∂q_j|, H = Σ (u − l)² / (4 (u − q)(q − l)), while the step moves it toward its nearer
   // limit, so a redundant robot turns its other joints rather than run into a limit. Off: only
   // the projection and the active set keep q within the limits.
   bool limit_avoidance = false;
};

enum class IkStatus {
   converged = 1,      // |r| ≤ tolerance
   stalled = 2,        // a local minimum above the tolerance: the closest pose found
   max_iterations = 3, // out of iterations while still improving
};
std::string_view to_string(IkStatus status) noexcept;

struct IkResult {
   Eigen::VectorXd q;                 // inside the limits (minus the margin)
   bool            converged = false; // status == converged
   IkStatus        status = IkStatus::stalled;
   double          residual = 0.0;          // |r| weighted, at q
   double          position_error = 0.0;    // [m] largest |p* − p| over the goals
   double          orientation_error = 0.0; // [rad] largest geodesic distance over the goals
   int             iterations = 0;          // steps tried (accepted + rejected)
};

class InverseKinematics {
 public:
   // Throws std::invalid_argument on options that make no sense (negative tolerance or margin,
   // a joint index outside the model, limits narrower than twice the margin).
   explicit InverseKinematics(std::shared_ptr<const RobotModel> model, IkOptions options = {});
   ~InverseKinematics();
   InverseKinematics(InverseKinematics &&) noexcept;
   InverseKinematics &operator=(InverseKinematics &&) noexcept;

   // Solves from `start` (size dof(): the warm start; outside the limits it is projected onto
   // them). Throws std::invalid_argument for a goal that is malformed (unknown frame, a position or
   // orientation of the wrong size, non-finite values, a non-positive weight, no goal at all) or a
   // start of the wrong size; never for a target out of reach.
   IkResult solve(std::span<const IkGoal> goals, const Eigen::Ref<const Eigen::VectorXd> &start);
   IkResult solve(const IkGoal &goal, const Eigen::Ref<const Eigen::VectorXd> &start) {
      return solve(std::span<const IkGoal>(&goal, 1), start);
   }

   const RobotModel &model() const noexcept { return *model_; }
   const IkOptions  &options() const noexcept { return options_; }

 private:
   struct Scratch;
   std::shared_ptr<const RobotModel> model_;
   IkOptions                         options_;
   std::unique_ptr<Scratch>          scratch_;
};

} // namespace segue::robot
