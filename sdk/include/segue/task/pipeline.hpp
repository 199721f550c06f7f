// The task pipeline behind `segue train`, `segue run` and `segue bench`: train a weight model on a
// task's demonstrations, save and load it as a model file with a fingerprint, and execute the task.
#pragma once

#include "segue/exec/executor.hpp"
#include "segue/exec/run.hpp"
#include "segue/task/checks.hpp"
#include "segue/task/dataset.hpp"
#include "segue/task/task.hpp"
#include "segue/weights/weight_model.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace segue::task {

// ---- training ---------------------------------------------------------------------------------

struct TrainOutcome {
   std::unique_ptr<weights::WeightModel> model;
   nlohmann::json                        model_file; // what write_model_file() writes
   double                                seconds = 0.0;
   int                                   epochs = 0; // all stages
   double                                final_loss = 0.0;
   std::vector<double>                   loss_history; // all stages, one entry per epoch
};

// stage: "diagonal" or "full"; epoch counts from 1 within the stage.
using TrainProgress = std::function<void(const char *stage, int epoch, int epochs, double loss)>;

// Checkpoints of a training (docs/manifest.md, Outputs): a "segue.checkpoint" JSON file holding the
// fingerprint, the training settings, the stage and its epochs done, the parameters, Adam's state,
// the loss history and, in the full stage, the trained diagonal model.
struct TrainCheckpoints {
   std::string path;           // write checkpoints here, atomically (empty: none)
   int         every = 0;      // every this many epochs of a stage, and at the end of each stage;
                               // 0: the resumed checkpoint's, else 100
   std::string resume;         // continue from this checkpoint (empty: from the start)
   int         stop_after = 0; // > 0: throw TrainingStopped once a checkpoint at or after this
                               // epoch (counted over both stages) is written; for tests
};

// Training stopped on purpose (TrainCheckpoints::stop_after) after writing a checkpoint.
class TrainingStopped : public std::runtime_error {
 public:
   using std::runtime_error::runtime_error;
};

// Trains the manifest's weight model (a full model trains its diagonal part first, then the full
// model initialised from it). `seed` overrides the manifest's. A resumed training gives the same
// model file, byte for byte, as the uninterrupted one; a checkpoint from another task or with other
// training settings, or one that is truncated or garbled, is an InputError naming the file and
// field.
TrainOutcome train_task(Task                        &task,
                        const Dataset               &data,
                        std::optional<std::uint64_t> seed = {},
                        const TrainProgress         &progress = {},
                        const TrainCheckpoints      &checkpoints = {});

// ---- model files ------------------------------------------------------------------------------

// What a model's weights depend on: skill ids and plugin versions, channel bindings and sizes, the
// weight model's shape; not the robot, the goals or any other config.
nlohmann::json fingerprint(const Task &task);

// Writes atomically (temp file + fsync + rename).
void write_model_file(const std::string &path, const nlohmann::json &model_file);

// Reads a model file and checks its fingerprint against the task; throws InputError naming the file
// and the first difference.
std::unique_ptr<weights::WeightModel> load_model_file(const std::string &path, const Task &task);

// ---- execution --------------------------------------------------------------------------------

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
// The same as the manually sequenced baseline without blending (/execution/manual,
// exec::SequentialWeights); weight_rmse checks have no value (no model).
RunOutcome run_task_manual(Task &task);

// trajectory.csv and metrics.json into `dir` (created if needed), each written atomically.
void write_run(const std::string &dir, const Task &task, const RunOutcome &outcome);

// metrics.json's content.
nlohmann::ordered_json metrics_json(const Task &task, const RunOutcome &outcome);

} // namespace segue::task
