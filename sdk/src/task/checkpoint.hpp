// Checkpoints of a training (train_task, TrainCheckpoints): the "segue.checkpoint" file, written
// and read side by side, and the training settings that checkpoints and model files record.
#pragma once

#include "segue/task/task.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/diagonal_weights.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace segue::task {

enum class SettingsFor { checkpoint, model_file };

// The settings of a training, one key list for both files: in a checkpoint, everything the run
// resuming it must share (any of them changes the result); in a model file the same, without the
// solver (model files never recorded it), for the reader's information.
nlohmann::json
training_settings(const Manifest &m, std::uint64_t seed, std::size_t samples, SettingsFor where);

// What a checkpoint holds besides the training state.
struct CheckpointStage {
   const char                *stage = "diagonal";       // or "full"
   int                        every = 100;              // the period it is written with
   std::uint64_t              shuffle_seed = 0;         // the stage's TrainOptions::seed
   const std::vector<double> *earlier_losses = nullptr; // of the stages before this one
   const nlohmann::json      *diagonal = nullptr;       // the trained diagonal model (full stage)
};

// Writes the checkpoint of `state` (after its epochs of `where.stage`) atomically.
void write_checkpoint(const std::string       &path,
                      const Task              &task,
                      const nlohmann::json    &settings,
                      const CheckpointStage   &where,
                      const train::TrainState &state);

struct Checkpoint {
   std::string         stage;        // "diagonal" or "full"
   train::TrainState   state;        // of that stage; loss_history: that stage's only
   std::vector<double> loss_history; // all stages so far
   std::unique_ptr<weights::DiagonalWeights> diagonal;    // the trained diagonal model (full stage)
   int                                       every = 100; // the period it was written with
};

// Reads a checkpoint written for `task` with `settings` (training_settings(.., checkpoint)) and
// `batches` mini-batches per epoch; throws InputError naming the file and field of the first
// mismatch.
Checkpoint read_checkpoint(const std::string    &path,
                           const Task           &task,
                           const nlohmann::json &settings,
                           int                   batches);

} // namespace segue::task
