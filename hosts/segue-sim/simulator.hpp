// Physics in the loop (docs/simulation.md): a task's manifest run in MuJoCo through
// segue::Controller.
//
// Per control step (the manifest's /execution/dt): the joint positions are read from MuJoCo
// (measured, not integrated), Controller::step gives the joint-velocity command q̇, the servos get
// q_ref ← clamp(q_ref + q̇·dt, q ± windup, limits) (position servo) and q̇ (velocity servo), and
// MuJoCo steps dt / timestep times. A controller fault stops the run (zero command), and so does
// an unstable simulation (a non-finite or reset MuJoCo state: fault non_finite_state naming the
// step).
#pragma once

#include <segue/task/running.hpp>
#include <segue/task/task.hpp>
#include <segue/weights/weight_model.hpp>

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

struct mjModel_;

namespace segue::sim {

struct ModelDeleter {
   void operator()(mjModel_ *m) const noexcept;
};
using ModelPointer = std::unique_ptr<mjModel_, ModelDeleter>;

// Compiles an MJCF text with MuJoCo (from memory, mj_loadXML on a virtual file). Throws
// task::InputError "<where>: MuJoCo cannot compile the simulation model: <MuJoCo's error>".
ModelPointer compile_mjcf(const std::string &xml, const std::string &where);

// A rendered frame of the run (docs/simulation.md, "Pictures").
struct Frame {
   std::string file;          // frame_phase_0.50.png, frame_time_1.20s.png
   std::string at;            // "phase" or "time": what was asked for
   double      requested = 0; // the phase or the time [s] asked for
   int         step = 0;      // the state after `step` control steps (0: the initial state)
   double      time = 0.0;    // step × dt [s]
   double      phase = 0.0;   // the controller's phase at that step
   std::string png;
};

struct SimulationOutcome {
   task::RunOutcome                run;      // measured trajectory, the manifest's /checks
   std::vector<task::CheckOutcome> checks;   // /simulation/checks
   nlohmann::ordered_json          measures; // metrics.json's "simulation" object
   std::string objects_csv; // per control step: time, each free body's pose, contacts
   std::string mjcf;        // the generated model
   bool        unstable = false;
   // MuJoCo's qpos after each completed control step (row 0: the initial state), for the frames.
   std::vector<std::vector<double>> states;
   std::vector<Frame>               frames;         // rendered after the run (render.hpp)
   std::string                      frames_skipped; // why there are none, when rendering was off
   bool                             frames_wanted = true;
};

// The model MuJoCo compiles for `task` (its /simulation section; an empty one when absent).
std::string task_mjcf(const task::Task &task);

// Runs the task in MuJoCo; `model` null: the manual sequence. Throws task::InputError for a
// simulation that cannot start (MuJoCo's compile error, overlapping bodies, an object out of
// reach) and task::PluginFailure when a skill fails to reset.
SimulationOutcome simulate(std::shared_ptr<task::Task>                 task,
                           std::shared_ptr<const weights::WeightModel> model);

// metrics.json's content: `segue run`'s, the simulation checks in "checks", the "simulation"
// object.
nlohmann::ordered_json simulation_metrics(const task::Task &task, const SimulationOutcome &out);

// The run folder: trajectory.csv, metrics.json, objects.csv, model.xml, committed as a whole.
void write_simulation(const std::string &dir, const task::Task &task, const SimulationOutcome &out);
inline const std::vector<std::string> simulation_folder_files{
    "trajectory.csv", "metrics.json", "objects.csv", "model.xml", "report.html", "frame_*.png"};

// The outcome's exit code as `segue run`'s: 0 all checks pass, 1 a check failed or the run
// stopped, 3 a skill was excluded or failed.
int exit_code(const SimulationOutcome &out);

} // namespace segue::sim
