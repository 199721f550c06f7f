// In-process skills for the executor tests and benchmark: small real controllers of the kinds the
// paper uses (attractor DS on a position and an orientation, joint-position targets for the
// gripper).
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/exec/skill_evaluator.hpp"
#include "segue/robot/paper_robots.hpp"
#include "segue/robot/task_map.hpp"

#include <Eigen/Core>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace segue::test {

inline constexpr double pi = std::numbers::pi;

// Target level on [position (2), orientation (2)]: a linear attractor x̂ = x + α (goal − x) and a
// constant desired orientation (the pick / place skills of docs/method.md §5A, with a linear DS).
class PoseAttractor final : public exec::SkillEvaluator {
 public:
   PoseAttractor(Eigen::Vector2d goal, double angle, double alpha = 1.0)
       : goal_(goal), direction_(std::cos(angle), std::sin(angle)), alpha_(alpha) {}
   int evaluate(const double *state,
                int           state_size,
                double,
                double,
                double,
                double *out,
                int     out_size) noexcept override {
      if (state_size != 4 || out_size != 4)
         return 1;
      out[0] = state[0] + alpha_ * (goal_[0] - state[0]);
      out[1] = state[1] + alpha_ * (goal_[1] - state[1]);
      out[2] = direction_[0];
      out[3] = direction_[1];
      return 0;
   }
   const char *last_error() const noexcept override { return "expected 4 state and 4 outputs"; }

 private:
   Eigen::Vector2d goal_, direction_;
   double          alpha_;
};

// Velocity level on a position: constant speed toward the goal, v = speed (g − x)/|g − x|. Its
// output is 0/0 = NaN exactly at the goal: the real failure mode of a normalised DS.
class ConstantSpeedAttractor final : public exec::SkillEvaluator {
 public:
   ConstantSpeedAttractor(Eigen::Vector2d goal, double speed) : goal_(goal), speed_(speed) {}
   int
   evaluate(const double *state, int, double, double, double, double *out, int) noexcept override {
      const double dx = goal_[0] - state[0], dy = goal_[1] - state[1];
      const double norm = std::sqrt(dx * dx + dy * dy);
      out[0] = speed_ * dx / norm;
      out[1] = speed_ * dy / norm;
      return 0;
   }
   const char *last_error() const noexcept override { return ""; }

 private:
   Eigen::Vector2d goal_;
   double          speed_;
};

// Target level on a joint vector: a constant joint-position target (the gripper's open / close). It
// refuses (error 7) when a measured joint is further than `max_error` from the target: a guard a
// real gripper controller has.
class JointTarget final : public exec::SkillEvaluator {
 public:
   explicit JointTarget(std::vector<double> target, double max_error = 1e9)
       : target_(std::move(target)), max_error_(max_error) {}
   int evaluate(const double *state,
                int           state_size,
                double,
                double,
                double,
                double *out,
                int     out_size) noexcept override {
      if (state_size != int(target_.size()) || out_size != state_size)
         return 1;
      for (int i = 0; i < state_size; ++i) {
         if (std::abs(state[i] - target_[std::size_t(i)]) > max_error_) {
            error_ = "a finger joint is too far from the target";
            return 7;
         }
         out[i] = target_[std::size_t(i)];
      }
      return 0;
   }
   const char *last_error() const noexcept override { return error_; }

 private:
   std::vector<double> target_;
   double              max_error_;
   const char         *error_ = "";
};

inline const std::vector<double> gripper_close{pi / 2, -pi / 2, -pi / 3, -pi / 2, pi / 2, pi / 3};
inline const std::vector<double> gripper_open{pi / 2, -pi / 3, 0.0, -pi / 2, pi / 3, 0.0};

// The paper's task structure: quantities wrist position, wrist orientation, gripper (6 finger
// joints); skills pick, place (position + orientation, target level), close, open (gripper, target
// level).
struct PaperTask {
   BlendLayout                         layout;
   std::vector<robot::QuantityBinding> bindings;
};

inline PaperTask paper_task(Level arm_level = Level::target, bool orientation = true) {
   std::vector<QuantitySpec>           quantities{{"wrist.position", Geometry::euclidean, 2},
                                        {"wrist.orientation", Geometry::unit_vector, 2},
                                        {"gripper", Geometry::euclidean, 6}};
   std::vector<robot::QuantityBinding> bindings{
       {robot::BindingKind::position, "wrist", {}},
       {robot::BindingKind::orientation, "wrist", {}},
       {robot::BindingKind::joints, "", {"lf0", "lf1", "lf2", "rf0", "rf1", "rf2"}}};
   if (!orientation) {
      quantities.erase(quantities.begin() + 1);
      bindings.erase(bindings.begin() + 1);
   }
   const auto arm = [&](const char *name) {
      SkillSpec s{name, {{"position", Geometry::euclidean, 2, arm_level, "wrist.position"}}, -1};
      if (orientation)
         s.channels.push_back(
             {"orientation", Geometry::unit_vector, 2, Level::target, "wrist.orientation"});
      return s;
   };
   std::vector<SkillSpec> skills{
       arm("pick"),
       arm("place"),
       {"close", {{"joints", Geometry::euclidean, 6, Level::target, "gripper"}}, -1},
       {"open", {{"joints", Geometry::euclidean, 6, Level::target, "gripper"}}, -1}};
   return {compose(quantities, skills), bindings};
}

// q0 of the student (samples/pick_and_place/student_diagonal.json) and a teacher start pose with a
// folded arm.
inline Eigen::VectorXd student_q0() {
   Eigen::VectorXd q(16);
   q << pi / 5, pi / 10, pi / 10, pi / 10, pi / 10, pi / 20, pi / 20, pi / 20, pi / 20, pi / 20,
       pi / 2, -pi / 3, -pi / 6, -pi / 2, pi / 3, pi / 6;
   return q;
}
inline Eigen::VectorXd teacher_q0() {
   Eigen::VectorXd q(10);
   q << pi / 4, pi / 4, pi / 4, pi / 4, pi / 2, -pi / 3, -pi / 6, -pi / 2, pi / 3, pi / 6;
   return q;
}

} // namespace segue::test
