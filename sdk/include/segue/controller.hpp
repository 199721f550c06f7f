// segue::Controller: the embedding facade. A task manifest and a model file (or the manual
// sequence) made into one object a control loop steps: measured joints and time in, joint
// velocities out, with the phase policy of `segue run` inside and the quantities and skill weights
// read by name (docs/embedding.md).
//
// Lifetime. A Controller owns what it runs: the task (plugins loaded, skills created), the weight
// model and the executor; it is move-only and nothing it returns outlives it. The constructors
// from a shared task share ownership of it: the task lives as long as its last owner, but its
// skills hold state, so at most one Controller may step a given task at a time.
//
// Threads. One Controller is driven by one thread at a time: reset(), step() and the readers
// (quantity(), skill_weight(), status(), ...) must not run concurrently with step() or reset() on
// the same Controller. It may move to another thread between calls (the caller synchronises, e.g.
// with the mutex or queue that hands it over). Distinct Controllers are independent, also when
// built from the same files. Construction reads files and loads plugins: any thread, not real-time.
//
// Real time. step() and the readers are [realtime]: after construction they allocate nothing and
// take no lock; step() and the readers by index never throw, those by name only on a name the task
// does not have (tests/task/test_controller_realtime.cpp counts every heap call of
// the process, plugins included). A fault (a non-finite q, a joint beyond its limit, a failing
// skill, a QP not solved) never throws either: the command is zero joint velocity, status() names
// it, and the controller keeps commanding zero until reset() (exec::Executor, docs/execution.md).
//
// Errors outside the real-time path are exceptions carrying the one-line messages of the `segue`
// command (file and JSON pointer): task::InputError for bad input (exit 2 there),
// task::PluginFailure for a misbehaving plugin (exit 3), std::invalid_argument for a misuse of the
// API (an unknown quantity or skill name, a q0 of the wrong size). Nothing here writes to stdout or
// stderr, or exits the process.
#pragma once

#include "segue/exec/executor.hpp"

#include <Eigen/Core>

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace segue {

namespace task {
struct Task;
}
namespace weights {
class WeightModel;
}

// What `segue run` takes besides the manifest and the model.
struct ControllerOptions {
   std::string              variables_file; // `--variables FILE` (empty: the manifest's values)
   std::vector<std::string> plugin_paths;   // `--plugin-path`: searched before SEGUE_PLUGIN_PATH
};

class Controller {
 public:
   // The task of `manifest` with the learned W(s) of `model_file` (`segue run --model`); the
   // model's fingerprint is checked against the task. Throws task::InputError, task::PluginFailure.
   Controller(const std::string       &manifest,
              const std::string       &model_file,
              const ControllerOptions &options = {});
   // The task's manual sequence instead of learned weights (`segue run --manual`).
   static Controller manual(const std::string &manifest, const ControllerOptions &options = {});
   // From a task already loaded (task::load_task) and a model (task::load_model_file), both shared
   // (e.g. by a Python object). Throws std::invalid_argument on a null pointer.
   Controller(std::shared_ptr<task::Task> task, std::shared_ptr<const weights::WeightModel> model);
   static Controller manual(std::shared_ptr<task::Task> task);

   Controller(Controller &&) noexcept;
   Controller &operator=(Controller &&) noexcept;
   Controller(const Controller &) = delete;
   Controller &operator=(const Controller &) = delete;
   ~Controller();

   // Starts a new run from the joint state q0 (size dof()): the skills and the executor are reset
   // (a latched fault cleared), the quantities are evaluated at q0, and the next step() starts the
   // clock (its measured_time is phase 0). Not real-time (a plugin's reset may allocate). Throws
   // std::invalid_argument on a q0 of the wrong size or with a non-finite entry,
   // task::PluginFailure when a skill fails to reset.
   void reset(const Eigen::Ref<const Eigen::VectorXd> &q0);
   // The same from the manifest's /execution/q0.
   void reset();

   // One control step: the measured joint state q (size dof()) at the caller's clock
   // measured_time [s]. The phase is that of `segue run`: with τ the time since the first step
   // after reset() and N = /execution/steps, s = (τ/dt)/(N − 1), held at 1 from then on (the
   // /execution/extra_steps); a τ within 1e-9 of a period of the dt grid counts as on it, so a loop
   // stepped at t·dt gets exactly `segue run`'s phases and trajectory. qdot (size dof()) receives
   // the joint velocity command; the caller applies it (a simulated robot: q ← q + q̇·dt). Returns
   // the step's status (ok, or the fault). [realtime]
   exec::StepStatus step(const Eigen::Ref<const Eigen::VectorXd> &q,
                         double                                   measured_time,
                         Eigen::Ref<Eigen::VectorXd>              qdot) noexcept;
   // The same, the command in a buffer the controller owns (valid until the next step() or
   // reset()). [realtime]
   const Eigen::VectorXd &step(const Eigen::Ref<const Eigen::VectorXd> &q,
                               double                                   measured_time) noexcept;

   // After the last step (or reset): [realtime]
   const exec::StepStatus &status() const noexcept;
   double                  phase() const noexcept; // the last step's phase s
   // true once the last step was the run's planned last one (N + extra steps, as `segue run`)
   bool finished() const noexcept;
   // Quantity `name` (as the manifest declares it) at the q of the last step (or of reset()): its
   // ambient coordinates, e.g. 2 for a planar position, 4 for a quaternion (w, x, y, z). Throws
   // std::invalid_argument naming the quantities when there is no such quantity (a misuse: look
   // names up once with quantity_index() in a loop that must not throw).
   Eigen::Map<const Eigen::VectorXd> quantity(std::string_view name) const;
   Eigen::Map<const Eigen::VectorXd> quantity(int index) const noexcept;
   // Skill `name`'s weight w_k(s) at the last step's phase (trajectory.csv's w_ columns).
   // Throws std::invalid_argument naming the skills when there is no such skill.
   double skill_weight(std::string_view name) const;
   double skill_weight(int index) const noexcept;
   // Skills excluded since reset() (a failing skill: the others took over).
   std::span<const exec::Exclusion> exclusions() const noexcept;

   // Names and sizes (not real-time: they return copies or throw):
   int quantity_index(std::string_view name) const; // throws std::invalid_argument when absent
   int skill_index(std::string_view name) const;    // throws std::invalid_argument when absent
   std::vector<std::string> quantity_names() const; // every quantity, in quantity_index() order
   std::vector<std::string> skill_names() const;    // the manifest's skills, in manifest order
   const std::vector<std::string> &joint_names() const noexcept;
   int                             dof() const noexcept;
   double                          dt() const noexcept;            // /execution/dt [s]
   int                             planned_steps() const noexcept; // N + extra steps
   Eigen::VectorXd                 q0() const;                     // /execution/q0
   const std::string              &name() const noexcept;          // the manifest's /name
   // The task it runs (segue/task/task.hpp): its manifest, layout, robot.
   const task::Task &task() const noexcept;

 private:
   struct Impl;
   explicit Controller(std::unique_ptr<Impl> impl);
   std::unique_ptr<Impl> impl_;
};

} // namespace segue
