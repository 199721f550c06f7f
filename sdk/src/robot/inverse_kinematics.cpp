#include "segue/robot/inverse_kinematics.hpp"

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace segue::robot {

std::string_view to_string(IkStatus status) noexcept {
   switch (status) {
   case IkStatus::converged:
      return "converged";
   case IkStatus::stalled:
      return "stalled";
   case IkStatus::max_iterations:
      return "max_iterations";
   }
   return "unknown";
}

struct InverseKinematics::Scratch {
   std::unique_ptr<KinematicsCache> cache;
   Eigen::VectorXd                  lower, upper; // the limits minus the margin, per q index
   std::vector<int>                 active;       // q indices the solver moves
   Eigen::VectorXd                  scale;        // per active joint: 1 / sqrt(its weight)
   Eigen::VectorXd                  value, tangent;
   Eigen::MatrixXd                  frame_jacobian;
};

InverseKinematics::InverseKinematics(std::shared_ptr<const RobotModel> model, IkOptions options)
    : model_(std::move(model)), options_(std::move(options)),
      scratch_(std::make_unique<Scratch>()) {
   if (!model_)
      throw std::invalid_argument("inverse kinematics: no robot model");
   const IkOptions &o = options_;
   if (o.max_iterations < 0 || !(o.tolerance >= 0.0) || !(o.gradient_tolerance >= 0.0) ||
       !(o.damping > 0.0) || !(o.min_damping > 0.0) || !(o.max_damping >= o.min_damping) ||
       !(o.limit_margin >= 0.0))
      throw std::invalid_argument("inverse kinematics: options out of range (iterations ≥ 0, "
                                  "tolerances ≥ 0, 0 < min_damping ≤ max_damping, damping > 0, "
                                  "limit_margin ≥ 0)");
   const int n = model_->dof();
   Scratch  &s = *scratch_;
   s.cache = model_->make_cache();
   s.lower.resize(n);
   s.upper.resize(n);
   for (int j = 0; j < n; ++j) {
      const JointLimits &l = model_->limits()[std::size_t(j)];
      s.lower[j] = l.lower + o.limit_margin;
      s.upper[j] = l.upper - o.limit_margin;
      if (s.lower[j] > s.upper[j])
         throw std::invalid_argument(
             fmt::format("inverse kinematics: joint '{}' has limits [{}, {}], narrower than twice "
                         "the margin {}",
                         model_->joint_names()[std::size_t(j)], l.lower, l.upper, o.limit_margin));
   }
   if (o.joints.empty()) {
      for (int j = 0; j < n; ++j)
         s.active.push_back(j);
   } else {
      for (const int j : o.joints) {
         if (j < 0 || j >= n)
            throw std::invalid_argument(
                fmt::format("inverse kinematics: joint index {} outside 0..{}", j, n - 1));
         if (std::find(s.active.begin(), s.active.end(), j) != s.active.end())
            throw std::invalid_argument(
                fmt::format("inverse kinematics: joint index {} listed twice", j));
         s.active.push_back(j);
      }
   }
   if (!o.joint_weights.empty() && int(o.joint_weights.size()) != n)
      throw std::invalid_argument(fmt::format("inverse kinematics: {} joint weights for {} joints",
                                              o.joint_weights.size(), n));
   s.scale.resize(Eigen::Index(s.active.size()));
   for (std::size_t a = 0; a < s.active.size(); ++a) {
      const double w = o.joint_weights.empty() ? 1.0 : o.joint_weights[std::size_t(s.active[a])];
      if (!(w > 0.0) || !std::isfinite(w))
         throw std::invalid_argument(
             fmt::format("inverse kinematics: joint weight {} is not a positive number", w));
      s.scale[Eigen::Index(a)] = 1.0 / std::sqrt(w);
   }
   s.value.resize(std::max(model_->workspace_dim(), model_->orientation_dim()));
   s.tangent.resize(3);
   s.frame_jacobian.resize(3, n);
}

InverseKinematics::~InverseKinematics() = default;
InverseKinematics::InverseKinematics(InverseKinematics &&) noexcept = default;
InverseKinematics &InverseKinematics::operator=(InverseKinematics &&) noexcept = default;

namespace {

struct Evaluation {
   Eigen::VectorXd r; // weighted residual
   Eigen::MatrixXd J; // weighted, rows of r × active joints
   double          cost = 0.0;
   double          position_error = 0.0;
   double          orientation_error = 0.0;
};

} // namespace

IkResult InverseKinematics::solve(std::span<const IkGoal>                  goals,
                                  const Eigen::Ref<const Eigen::VectorXd> &start) {
   const RobotModel &m = *model_;
   Scratch          &s = *scratch_;
   const int         n = m.dof();
   const int wd = m.workspace_dim(), od = m.orientation_dim(), ot = m.orientation_tangent_dim();
   if (start.size() != n)
      throw std::invalid_argument(fmt::format(
          "inverse kinematics: the start has {} joints, the robot {}", start.size(), n));
   if (goals.empty())
      throw std::invalid_argument("inverse kinematics: no goal");
   int rows = 0;
   for (std::size_t g = 0; g < goals.size(); ++g) {
      const IkGoal &goal = goals[g];
      const auto    bad = [&](std::string_view what) {
         return std::invalid_argument(fmt::format("inverse kinematics: goal {}: {}", g, what));
      };
      if (goal.frame < 0 || goal.frame >= int(m.frame_names().size()))
         throw bad(fmt::format("frame index {} is not a frame of the robot", goal.frame));
      if (goal.position.size() == 0 && goal.orientation.size() == 0)
         throw bad("neither a position nor an orientation");
      if (goal.position.size() != 0) {
         if (goal.position.size() != wd)
            throw bad(fmt::format("the position has {} values, the robot's workspace {}",
                                  goal.position.size(), wd));
         if (!goal.position.allFinite() || !(goal.position_weight > 0.0) ||
             !std::isfinite(goal.position_weight))
            throw bad("the position or its weight is not a finite (positive) number");
         rows += wd;
      }
      if (goal.orientation.size() != 0) {
         if (goal.orientation.size() != od)
            throw bad(fmt::format("the orientation has {} values, expected {}",
                                  goal.orientation.size(), od));
         const double norm = goal.orientation.norm();
         if (!goal.orientation.allFinite() || !(std::abs(norm - 1.0) < 1e-6) ||
             !(goal.orientation_weight > 0.0) || !std::isfinite(goal.orientation_weight))
            throw bad("the orientation is not a unit vector/quaternion, or its weight is not a "
                      "finite positive number");
         rows += ot;
      }
   }
   const int       na = int(s.active.size());
   const Geometry  og = m.orientation_geometry();
   Eigen::VectorXd target_orientation(od);

   // r, J and the errors at q.
   const auto evaluate = [&](const Eigen::VectorXd &q, Evaluation &e) {
      e.r.resize(rows);
      e.J.resize(rows, na);
      e.position_error = e.orientation_error = 0.0;
      m.forward(q, *s.cache);
      int row = 0;
      for (const IkGoal &goal : goals) {
         if (goal.position.size() != 0) {
            auto p = s.value.head(wd);
            m.frame_position(*s.cache, goal.frame, p);
            e.r.segment(row, wd) = goal.position_weight * (goal.position - p);
            e.position_error = std::max(e.position_error, (goal.position - p).norm());
            auto Jf = s.frame_jacobian.topRows(wd);
            m.position_jacobian(*s.cache, goal.frame, Jf);
            for (int a = 0; a < na; ++a)
               e.J.block(row, a, wd, 1) = goal.position_weight * Jf.col(s.active[std::size_t(a)]);
            row += wd;
         }
         if (goal.orientation.size() != 0) {
            auto x = s.value.head(od);
            m.frame_orientation(*s.cache, goal.frame, x);
            target_orientation = goal.orientation.normalized();
            auto v = s.tangent.head(ot);
            log_map(og, x, target_orientation, v);
            e.r.segment(row, ot) = goal.orientation_weight * v;
            e.orientation_error = std::max(e.orientation_error, v.norm());
            auto Jf = s.frame_jacobian.topRows(ot);
            m.orientation_jacobian(*s.cache, goal.frame, Jf);
            for (int a = 0; a < na; ++a)
               e.J.block(row, a, ot, 1) =
                   goal.orientation_weight * Jf.col(s.active[std::size_t(a)]);
            row += ot;
         }
      }
      e.cost = 0.5 * e.r.squaredNorm();
   };

   IkResult result;
   result.q = start;
   for (const int j : s.active)
      result.q[j] = std::clamp(result.q[j], s.lower[j], s.upper[j]);
   Evaluation       now, next;
   Eigen::VectorXd  candidate(n), gradient(na), delta(na), scale(na);
   Eigen::MatrixXd  Js(rows, na);
   Eigen::MatrixXd  H(na, na);
   std::vector<int> free;
   evaluate(result.q, now);
   double lambda = std::clamp(options_.damping, options_.min_damping, options_.max_damping);
   result.status = IkStatus::max_iterations;
   for (;;) {
      if (std::sqrt(2.0 * now.cost) <= options_.tolerance) {
         result.status = IkStatus::converged;
         break;
      }
      // The step's metric: the joint weights, and near a limit the limit-avoidance weight when the
      // descent direction moves the joint toward it.
      gradient.noalias() = now.J.transpose() * now.r; // −∇cost: the descent direction
      for (int a = 0; a < na; ++a) {
         scale[a] = s.scale[a];
         const int j = s.active[std::size_t(a)];
         if (options_.limit_avoidance && s.upper[j] > s.lower[j]) {
            const double l = s.lower[j], u = s.upper[j], x = result.q[j];
            const bool   toward = (gradient[a] > 0.0) == (2.0 * x > u + l);
            if (toward) {
               const double d = std::max((u - x) * (x - l), 1e-300);
               const double dH = (u - l) * (u - l) * std::abs(2.0 * x - u - l) / (4.0 * d * d);
               scale[a] /= std::sqrt(std::min(1.0 + dH, 1e12));
            }
         }
         Js.col(a) = scale[a] * now.J.col(a);
      }
      // The free set: a joint on a limit whose descent direction points outward stays there.
      free.clear();
      double projected = 0.0;
      for (int a = 0; a < na; ++a) {
         const int  j = s.active[std::size_t(a)];
         const bool at_lower = result.q[j] <= s.lower[j] && gradient[a] < 0.0;
         const bool at_upper = result.q[j] >= s.upper[j] && gradient[a] > 0.0;
         if (!at_lower && !at_upper) {
            free.push_back(a);
            projected = std::max(projected, std::abs(gradient[a]));
         }
      }
      if (projected <= options_.gradient_tolerance) {
         result.status = IkStatus::stalled;
         break;
      }
      if (result.iterations >= options_.max_iterations)
         break;
      ++result.iterations;
      const int nf = int(free.size());
      H.resize(nf, nf);
      Eigen::VectorXd b(nf);
      for (int u = 0; u < nf; ++u) {
         b[u] = scale[free[std::size_t(u)]] * gradient[free[std::size_t(u)]];
         for (int v = 0; v <= u; ++v) {
            const double h = Js.col(free[std::size_t(u)]).dot(Js.col(free[std::size_t(v)]));
            H(u, v) = H(v, u) = h;
         }
      }
      H.diagonal().array() += lambda;
      delta = H.ldlt().solve(b);
      candidate = result.q;
      for (int u = 0; u < nf; ++u) {
         const int j = s.active[std::size_t(free[std::size_t(u)])];
         candidate[j] = std::clamp(result.q[j] + scale[free[std::size_t(u)]] * delta[u], s.lower[j],
                                   s.upper[j]);
      }
      evaluate(candidate, next);
      if (next.cost < now.cost) {
         const bool tiny = (candidate - result.q).lpNorm<Eigen::Infinity>() <=
                           1e-15 * (1.0 + result.q.lpNorm<Eigen::Infinity>());
         result.q = candidate;
         std::swap(now, next);
         lambda = std::max(lambda / 3.0, options_.min_damping);
         if (tiny) {
            result.status = std::sqrt(2.0 * now.cost) <= options_.tolerance ? IkStatus::converged
                                                                            : IkStatus::stalled;
            break;
         }
      } else {
         if (lambda >= options_.max_damping) {
            result.status = IkStatus::stalled;
            break;
         }
         lambda = std::min(4.0 * lambda, options_.max_damping);
      }
   }
   result.converged = result.status == IkStatus::converged;
   result.residual = std::sqrt(2.0 * now.cost);
   result.position_error = now.position_error;
   result.orientation_error = now.orientation_error;
   return result;
}

} // namespace segue::robot
