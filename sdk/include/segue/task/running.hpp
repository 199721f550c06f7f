// `segue run` and `segue bench`: a task executed with learned weights or the manual sequence, its
// checks evaluated, and its outputs (trajectory.csv, metrics.json).
#pragma once

#include "segue/exec/executor.hpp"
#include "segue/exec/run.hpp"
#include "segue/task/checks.hpp"
#include "segue/task/task.hpp"
#include "segue/weights/weight_model.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace segue::task {

// A host SkillInstance seen by the executor.
class InstanceEvaluator final : public exec::SkillEvaluator {
 public:
   explicit InstanceEvaluator(host::SkillInstance &instance) : instance_(&instance) {}
   int         evaluate(const double *state,
                        int           state_size,
                        double        phase,
                        double        time,
                        double        dt,
                        double       *out,
                        int           out_size) noexcept override;
   const char *last_error() const noexcept override;

 private:
   host::SkillInstance *instance_;
};

// A learned WeightModel seen by the executor.
class ModelWeights final : public exec::WeightSource {
 public:
   explicit ModelWeights(const weights::WeightModel &model);
   void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept override;
   void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept override;

 private:
   const weights::WeightModel                      *model_;
   std::unique_ptr<weights::WeightModel::Workspace> workspace_;
};

// Everything a run needs, wired together; prepare()d.
struct Execution {
   std::vector<InstanceEvaluator>      evaluators;
   std::unique_ptr<exec::WeightSource> weights;
   std::unique_ptr<exec::Executor>     executor;
};
// The task's skills, robot and /execution options with the given weights.
std::unique_ptr<Execution> make_execution(Task &task, std::unique_ptr<exec::WeightSource> weights);
// The same with a learned model's W(s).
std::unique_ptr<Execution> make_execution(Task &task, const weights::WeightModel &model);

struct RunOutcome {
   std::string               mode = "blended"; // or "manual" (run_task_manual)
   exec::Trajectory          trajectory;
   RunRecord                 record;
   std::vector<CheckOutcome> checks;
};

// Runs the manifest's execution (steps + extra_steps from q0) and evaluates its checks.
RunOutcome run_task(Task &task, const weights::WeightModel &model);
// The same with the manual sequence instead of blended weights: one skill at a time at full weight
// (/execution/manual, exec::SequentialWeights); weight_rmse checks have no value (no model).
RunOutcome run_task_manual(Task &task);

// The outcome of a trajectory run elsewhere (segue-sim: measured joints from a physics
// simulation): its record (the state after each step, the quantities through `map`) and the
// manifest's checks; `model` null for the manual sequence (weight_rmse has no value).
RunOutcome finish_run(Task                       &task,
                      exec::Trajectory            trajectory,
                      const robot::TaskMap       &map,
                      const weights::WeightModel *model);

// trajectory.csv's content: per step the phase, time, joints, quantities and skill weights.
std::string trajectory_csv(const Task &task, const RunOutcome &outcome);

// trajectory.csv and metrics.json into the run folder `dir` (its parents created if needed),
// committed as a whole (files::OutputFolder): an existing run folder is replaced, anything else at
// `dir` (a file, a symlink, a folder with other files) is refused with InputError.
void write_run(const std::string &dir, const Task &task, const RunOutcome &outcome);

// The files a run folder may hold (report.html: segue run --report, segue report): an existing
// folder holding only these is a previous run, which a new run replaces.
inline const std::vector<std::string> run_folder_files{"trajectory.csv", "metrics.json",
                                                       "report.html"};

// An upper bound of the bytes write_run writes for `task` (its planned steps): for the free-space
// check before a run (files::check_free_space).
std::uint64_t predicted_run_bytes(const Task &task);

// A run holds its whole trajectory in memory (exec::Trajectory, the record, trajectory.csv's text):
// InputError naming /execution/steps when the planned steps need more memory than the kernel says
// is available (MemAvailable), so that they are refused before the first step rather than end in
// bad_alloc. run_task and run_task_manual call it.
void check_run_memory(const Task &task);

// metrics.json's content.
nlohmann::ordered_json metrics_json(const Task &task, const RunOutcome &outcome);

} // namespace segue::task
