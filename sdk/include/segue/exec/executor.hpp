// The executor: one control step of the blended skills in joint space (docs/method.md §2, eq. 5).
//
// A user calls it from their own control loop: measured joint state q in, joint velocity command q̇
// out; the caller integrates (q ← q + q̇·dt on a simulated robot). Per step at phase s and time t:
//
//   1. the task map gives each quantity's value ξ(q) and its tangent Jacobian;
//   2. each skill k maps its quantities' values to ξ̂_k;
//   3. per channel, the desired displacement this step in z coordinates:
//        target level    d = K · Log_ξ(ξ̂)      (K = gain, the fraction of the error removed per
//        step) velocity level  d = dt · v
//   4. W = W(s) from the WeightSource;
//   5. the joint-space QP (eq. 5), J stacking each z block's quantity Jacobian:
//        min_Δq ½ (d − J Δq)ᵀ W (d − J Δq) + ½ λ ‖Δq‖²
//        s.t.   lo − q ≤ Δq ≤ hi − q,  |Δq| ≤ q̇_max · dt
//      solved by segue::qp::Solver, warm-started from the previous step's active set;
//   6. q̇ = Δq / dt.
// Without limits this is the reference's q ← q + K · (weighted least-squares step).
//
// Safety: a non-finite value anywhere (q, a quantity, W, the solution) or a QP that is not solved
// to optimality never reaches the robot: the command is zero joint velocity, the status names the
// fault, the constraint and the step; the executor then latches and commands zero until reset().
// A skill that fails, returns a non-finite output or overruns its time budget is excluded from then
// on (exclusions()) and the other skills of its group take over; when no skill is left for a
// quantity the executor latches zero (Fault::no_skill_left).
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/exec/skill_evaluator.hpp"
#include "segue/exec/weight_source.hpp"
#include "segue/qp/solver.hpp"
#include "segue/robot/model.hpp"
#include "segue/robot/task_map.hpp"

#include <Eigen/Core>

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace segue::exec {

enum class Fault : int {
   none = 0,
   not_prepared,     // step() before prepare()
   bad_input,        // q has the wrong size or a non-finite entry (constraint = the joint)
   joint_limit,      // measured q beyond a position limit by more than limit_tolerance (constraint)
   non_finite_state, // a quantity's value or Jacobian is not finite (constraint = the quantity)
   skill_error,      // a skill returned an error code (skill, code)
   skill_non_finite, // a skill output is NaN or infinite (skill, constraint = the output index)
   non_finite_weights, // W(s) has a non-finite entry
   qp_failed,          // the QP was not solved to optimality (qp_status) or gave a non-finite step
   skill_overrun,      // a skill's evaluate took longer than ExecutorOptions::skill_time_budget
   no_skill_left, // every skill driving a quantity has been excluded (constraint = the quantity)
};
const char *to_string(Fault fault) noexcept;

// The outcome of one step. When faulted, `step` is the step where the fault first happened and
// every later step returns the same status.
struct StepStatus {
   Fault fault = Fault::none;
   int   step = -1;       // index of the step (counted from prepare()/reset())
   int   skill = -1;      // the skill at fault (layout order), else −1
   int   constraint = -1; // the joint / quantity / output index at fault (see Fault), else −1
   int   code = 0;        // the skill's error code for skill_error
   qp::Status  qp_status = qp::Status::optimal;
   const char *message = ""; // one line, owned by the executor, valid until the next reset()
   bool        ok() const noexcept { return fault == Fault::none; }
};

// A bound on one component of a Euclidean task quantity (a floor, a wall), in its units.
struct QuantityBound {
   int    quantity = -1; // index into the layout's quantities
   int    component = 0; // 0 ≤ component < the quantity's dim
   double lower = -std::numeric_limits<double>::infinity();
   double upper = std::numeric_limits<double>::infinity();
};

struct ExecutorOptions {
   double dt = 0.01;   // [s] control period: velocity-level skills, velocity limits, q̇ = Δq/dt
   double gain = 0.05; // K: fraction of a target-level error removed per step (data: gain_K)
   double damping = 1e-6; // λ of eq. (5); needed for redundant robots (JᵀWJ singular)
   // Smallest total weight a quantity keeps in eq. (5): the sum of W's diagonal over the entries
   // of one of its components (1 when its group's skills all drive it). Below it, W's rows and
   // columns of that quantity's entries are scaled up to it — a departure from eq. (5) that leaves
   // the quantity's blend target (y*, for diagonal W) unchanged, so that a quantity whose weight
   // went to skills that do not drive it is not lost to the damping (docs/learning.md). 0: eq. (5).
   double quantity_weight_floor = 0.1;
   bool   position_limits = true;
   bool   velocity_limits = true;
   // A measured q may overshoot a position limit by this much (sensor noise); the step is then
   // bounded to move back toward the range. Beyond it the step faults with joint_limit.
   double limit_tolerance = 1e-3;
   // A skill that fails, returns a non-finite value or overruns its budget is excluded from then on
   // and the other skills of its softmax group take over (their weights renormalised); when no
   // skill is left for a quantity the executor latches a zero command (no_skill_left). false: the
   // first skill fault latches a zero command.
   bool exclude_faulty_skills = true;
   // [s] longest evaluate() accepted, measured when the call returns; 0: no budget.
   double skill_time_budget = 0.0;
   // Skill-space bounds (docs/execution.md, "Quantity bounds"): one entry per bounded component of
   // a Euclidean quantity, lower ≤ x_i + J_i Δq ≤ upper (x the quantity's value at the measured
   // q, J its Jacobian), linearised rows G Δq ≤ h of the per-step QP beside the joint bounds.
   // ±infinity: no bound on that side. Empty: no rows, the QP of eq. (5) with joint bounds only.
   std::vector<QuantityBound> quantity_bounds;
   qp::Options                qp;
};

// A skill taken out of the blend, and why. Preallocated: at most one per skill.
struct Exclusion {
   int                   skill = -1;
   int                   step = -1;
   Fault                 fault = Fault::none; // skill_error, skill_non_finite or skill_overrun
   int                   code = 0;            // the skill's error code for skill_error
   std::array<char, 256> message{};
};

// What a trajectory log needs from the last step, preallocated in prepare(): read it after step().
struct StepRecord {
   int             step = -1;
   double          phase = 0.0;
   double          time = 0.0;
   Eigen::VectorXd q;             // the measured state the step used
   Eigen::VectorXd qdot;          // the command (zero after a fault)
   Eigen::VectorXd values;        // every quantity's value at q (robot::TaskMap::values() layout)
   Eigen::VectorXd skill_weights; // WeightSource::skill_weights(phase)
   Eigen::VectorXd d;             // desired displacement per step in z coordinates
   int             qp_iterations = 0;
};

class Executor {
 public:
   // Non-owning: `skills` (one per layout skill, in layout order) and `weights` must outlive the
   // executor. `bindings` gives each layout quantity (same order) its meaning on the robot.
   // Throws robot::ModelError or std::invalid_argument on any mismatch (sizes, geometries, frames).
   Executor(const BlendLayout                         &layout,
            std::shared_ptr<const robot::RobotModel>   robot,
            const std::vector<robot::QuantityBinding> &bindings,
            std::vector<SkillEvaluator *>              skills,
            WeightSource                              &weights,
            const ExecutorOptions                     &options = {});
   ~Executor();
   Executor(const Executor &) = delete;
   Executor &operator=(const Executor &) = delete;

   // Allocates every buffer (QP, skill state/output, W, J, the record) and resets. Not real-time.
   void prepare();
   // Clears a latched fault, the step counter and the QP warm start. [realtime]
   void reset() noexcept;

   // One control step: q measured (size dof), phase s, time t [s]; qdot (size dof) receives the
   // command. [realtime] no allocation after prepare().
   StepStatus step(const Eigen::Ref<const Eigen::VectorXd> &q,
                   double                                   phase,
                   double                                   time,
                   Eigen::Ref<Eigen::VectorXd>              qdot) noexcept;

   const StepRecord &record() const noexcept { return record_; }
   // Skills excluded since prepare()/reset(), in the order it happened.
   std::span<const Exclusion> exclusions() const noexcept {
      return {exclusions_.data(), std::size_t(exclusion_count_)};
   }
   const StepStatus &status() const noexcept { return status_; }

   // The quantities' values at any q (e.g. the final state of a run), in record().values layout.
   // Uses the executor's task map: not concurrently with step(). [realtime]
   void quantity_values(const Eigen::Ref<const Eigen::VectorXd> &q,
                        Eigen::Ref<Eigen::VectorXd>              out) noexcept;

   const BlendLayout       &layout() const noexcept { return layout_; }
   const robot::TaskMap    &task_map() const noexcept { return task_; }
   const robot::RobotModel &robot() const noexcept { return task_.model(); }
   const ExecutorOptions   &options() const noexcept { return options_; }
   int                      dof() const noexcept { return task_.model().dof(); }

 private:
   StepStatus
   fail(Fault fault, int skill, int constraint, Eigen::Ref<Eigen::VectorXd> qdot) noexcept;
   // Excludes skill k (see ExecutorOptions::exclude_faulty_skills); message_ holds the reason.
   void exclude(int k, Fault fault, int code, int step) noexcept;
   // W ← D W D, D scaling each remaining skill by 1/Σ(remaining weights of its group), 0 if
   // excluded.
   void renormalise_weights() noexcept;
   void floor_quantity_weights() noexcept;
   int  bound_rows() const noexcept; // inequality rows of options_.quantity_bounds

   BlendLayout                   layout_;
   robot::TaskMap                task_;
   std::vector<SkillEvaluator *> skills_;
   WeightSource                 *weights_;
   ExecutorOptions               options_;
   bool                          prepared_ = false;
   int                           step_ = 0;
   StepStatus                    status_;
   StepRecord                    record_;
   std::array<char, 512>         message_{};

   Eigen::VectorXd  state_;  // every skill's state, skill after skill
   Eigen::VectorXd  output_; // every skill's output, skill after skill
   std::vector<int> state_base_, output_base_;
   Eigen::MatrixXd  J_;  // n_z × dof
   Eigen::MatrixXd  W_;  // n_z × n_z
   Eigen::MatrixXd  WJ_; // n_z × dof
   qp::Problem      problem_;
   qp::Solver       solver_;
   std::vector<int> warm_;
   int              warm_count_ = 0;

   std::vector<unsigned char> excluded_; // per skill
   std::vector<Exclusion>     exclusions_;
   int                        exclusion_count_ = 0;
   Eigen::VectorXd            scale_; // n_z: per-entry √factor of renormalise_weights()
   Eigen::VectorXd            group_sum_;
   Eigen::VectorXd            floor_scale_; // n_z: per-entry √factor of floor_quantity_weights()
};

} // namespace segue::exec
