// `segue train`: trains a task's weight model on its demonstrations (docs/learning.md), with
// checkpoints to resume an interrupted training from.
#pragma once

#include "segue/task/dataset.hpp"
#include "segue/task/task.hpp"
#include "segue/weights/weight_model.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace segue::task {

struct TrainOutcome {
   std::unique_ptr<weights::WeightModel> model;
   nlohmann::json                        model_file; // what write_model_file() writes
   double                                seconds = 0.0;
   int                                   epochs = 0; // all stages
   double                                final_loss = 0.0;
   std::vector<double>                   loss_history; // all stages, one entry per epoch
   // What the training decided that the user should know (one line each; `segue train` prints
   // them as notes): e.g. a full stage that did not improve on the diagonal one and was dropped.
   std::vector<std::string> notes;
};

// stage: "diagonal" or "full"; epoch counts from 1 within the stage.
using TrainProgress = std::function<void(const char *stage, int epoch, int epochs, double loss)>;

// Checkpoints of a training (docs/manifest.md, Outputs): a "segue.checkpoint" JSON file holding the
// fingerprint, the training settings, the stage and its epochs done, the parameters, Adam's state,
// the loss history and, in the full stage, the trained diagonal model.
struct TrainCheckpoints {
   std::string path;      // write checkpoints here, atomically (empty: none)
   int         every = 0; // every this many epochs of a stage, and at the end of each stage;
                          // 0: the resumed checkpoint's, else 100
   std::string resume;    // continue from this checkpoint (empty: from the start)
};

// Trains the manifest's weight model: a diagonal model, a full model (its diagonal part first, then
// the full model initialised from it), or fits the phase table (no training, no checkpoints).
// `seed` overrides the manifest's. A resumed training gives the same model file, byte for byte, as
// the uninterrupted one; a checkpoint from another task or with other training settings, or one
// that is truncated or garbled, is an InputError naming the file and field.
TrainOutcome train_task(Task                        &task,
                        const Dataset               &data,
                        std::optional<std::uint64_t> seed = {},
                        const TrainProgress         &progress = {},
                        const TrainCheckpoints      &checkpoints = {});

} // namespace segue::task
