// Checkpoints of a training: the "segue.checkpoint" file written after every `every` epochs of a
// stage, read back by `segue train --resume`, and the training settings it shares with model files.
#include "checkpoint.hpp"
#include "json_difference.hpp"

#include "segue/task/csv_table.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"
#include "segue/task/model_file.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace segue::task {
namespace {

Eigen::VectorXd to_vector(const std::vector<double> &v) {
   return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
}

nlohmann::json to_json_array(const Eigen::VectorXd &v) {
   // nlohmann writes the shortest decimal that reads back as the same double: exact round trip.
   return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

// The checkpoint is a Segue checkpoint of this task, written with these settings.
void check_origin(const JsonNode       &root,
                  const std::string    &path,
                  const Task           &task,
                  const nlohmann::json &settings) {
   if (!root.value().is_object() || root.get_string("format", std::string()) != "segue.checkpoint")
      root.fail("not a Segue checkpoint (expected \"format\": \"segue.checkpoint\")");
   root.allow_only({"format", "version", "task", "fingerprint", "training", "stage", "epochs_done",
                    "parameters", "adam", "shuffle", "loss_history", "diagonal",
                    "checkpoint_every"});
   if (root.get_int("version", 0) != 1)
      root.at("version").fail("this segue reads checkpoints of version 1");
   const auto difference = first_difference(root.at("fingerprint").value(), fingerprint(task),
                                            "/fingerprint", "the checkpoint");
   if (!difference.empty())
      throw InputError(fmt::format("{}: made for another task: {}", path, difference));
   const auto training = root.at("training");
   training.expect_object();
   for (auto it = settings.begin(); it != settings.end(); ++it) {
      const auto value = training.at(it.key());
      if (value.value() != *it)
         value.fail(fmt::format(
             "the checkpoint has {}, this run has {} (resume with the same manifest and --seed)",
             value.value().dump(), it->dump()));
   }
}

// checkpoint_every, the stage and its epochs done.
void read_stage(const JsonNode &root, const Manifest &m, Checkpoint &c) {
   const bool full_model = m.weights.type == weights::WeightType::full;
   c.every = root.get_int("checkpoint_every", 100);
   if (c.every < 1)
      root.at("checkpoint_every")
          .fail(fmt::format("expected a positive integer, found {}", c.every));
   const auto stage = root.at("stage");
   c.stage = stage.as_string();
   if (c.stage != "diagonal" && !(c.stage == "full" && full_model))
      stage.fail(fmt::format("expected {}, found \"{}\"",
                             full_model ? "\"diagonal\" or \"full\"" : "\"diagonal\"", c.stage));
   const int  stage_epochs = c.stage == "full" ? m.training->full_epochs : m.training->epochs;
   const auto epochs_done = root.at("epochs_done");
   c.state.epoch = epochs_done.as_int();
   if (c.state.epoch < 0 || c.state.epoch > stage_epochs)
      epochs_done.fail(fmt::format("expected 0 to {} (the {} stage's epochs), found {}",
                                   stage_epochs, c.stage, c.state.epoch));
}

// The parameters and Adam's state after the epochs done.
void read_optimiser(const JsonNode &root, int batches, Checkpoint &c) {
   c.state.theta = to_vector(root.at("parameters").as_numbers());
   const auto adam = root.at("adam");
   adam.expect_object();
   adam.allow_only({"m", "v", "steps"});
   c.state.adam.m = to_vector(adam.at("m").as_numbers());
   c.state.adam.v = to_vector(adam.at("v").as_numbers());
   c.state.adam.steps = adam.get_int("steps");
   if (c.state.adam.steps != c.state.epoch * batches)
      adam.at("steps").fail(fmt::format("expected {} ({} epochs of {} batches), found {}",
                                        c.state.epoch * batches, c.state.epoch, batches,
                                        c.state.adam.steps));
}

// The loss history of every stage so far and, in the full stage, the trained diagonal model.
void read_history(const JsonNode &root, const Task &task, Checkpoint &c) {
   const bool        full = c.stage == "full";
   const auto        history = root.at("loss_history");
   const std::size_t before = full ? std::size_t(task.manifest.training->epochs) : 0;
   c.loss_history = history.as_numbers();
   if (c.loss_history.size() != before + std::size_t(c.state.epoch))
      history.fail(fmt::format("expected {} entries (one per epoch done), found {}",
                               before + std::size_t(c.state.epoch), c.loss_history.size()));
   c.state.loss_history.assign(c.loss_history.begin() + long(before), c.loss_history.end());
   if (!full) {
      if (root.has("diagonal"))
         root.at("diagonal").fail("only a checkpoint of the full stage holds the diagonal model");
      return;
   }
   const auto diagonal = root.at("diagonal");
   try {
      auto model = weights::weight_model_from_json(diagonal.value(), task.layout);
      if (auto *d = dynamic_cast<weights::DiagonalWeights *>(model.get())) {
         model.release();
         c.diagonal.reset(d);
      }
   } catch (const std::exception &e) {
      diagonal.fail(e.what());
   }
   if (!c.diagonal)
      diagonal.fail("expected a diagonal weight model");
}

} // namespace

nlohmann::json
training_settings(const Manifest &m, std::uint64_t seed, std::size_t samples, SettingsFor where) {
   const TrainingEntry &t = *m.training;
   const auto           type = m.weights.type;
   nlohmann::json       settings = {
             {"loss", train::to_string(t.loss)},
             {"epochs", type == weights::WeightType::phase_table ? 0 : t.epochs}, // none trained
             {"full_epochs", type == weights::WeightType::full ? t.full_epochs : 0},
             {"batch", t.batch},
             {"learning_rate", t.learning_rate},
             {"schedule", train::to_string(t.schedule)},
             {"seed", seed},
             {"samples", samples}};
   if (where == SettingsFor::checkpoint)
      settings["solver"] = train::to_string(t.solver);
   if (t.init_from_phase_table && type != weights::WeightType::phase_table)
      settings["init"] = {{"from", "phase_table"}, {"epochs", t.init_epochs}};
   // Only for tasks with bounds: the files of every other task stay as they were.
   if (std::any_of(m.quantities.begin(), m.quantities.end(),
                   [](const QuantityEntry &q) { return !q.lower.empty(); }))
      settings["bounds"] = t.bounds;
   if (t.restarts > 1) // only then: the files of a single initialisation stay as they were
      settings["restarts"] = {{"count", t.restarts}, {"epochs", t.restart_epochs}};
   return settings;
}

void write_checkpoint(const std::string       &path,
                      const Task              &task,
                      const nlohmann::json    &settings,
                      const CheckpointStage   &where,
                      const train::TrainState &state) {
   nlohmann::json c;
   c["format"] = "segue.checkpoint";
   c["version"] = 1;
   c["task"] = task.manifest.name;
   c["fingerprint"] = fingerprint(task);
   c["training"] = settings;
   c["stage"] = where.stage;
   c["epochs_done"] = state.epoch;
   c["checkpoint_every"] = where.every;
   c["parameters"] = to_json_array(state.theta);
   c["adam"] = {{"m", to_json_array(state.adam.m)},
                {"v", to_json_array(state.adam.v)},
                {"steps", state.adam.steps}};
   // Not stored: the shuffling generator, recreated by replaying the seeded shuffles.
   c["shuffle"] = {{"seed", where.shuffle_seed}, {"replayed_epochs", state.epoch}};
   std::vector<double> history = *where.earlier_losses;
   history.insert(history.end(), state.loss_history.begin(), state.loss_history.end());
   c["loss_history"] = history;
   if (where.diagonal != nullptr)
      c["diagonal"] = *where.diagonal;
   write_file_atomically(path, json_text(c, 1) + "\n");
}

Checkpoint read_checkpoint(const std::string    &path,
                           const Task           &task,
                           const nlohmann::json &settings,
                           int                   batches) {
   const nlohmann::json file = read_json_file(path);
   const JsonNode       root(file, path);
   check_origin(root, path, task, settings);
   Checkpoint c;
   read_stage(root, task.manifest, c);
   read_optimiser(root, batches, c);
   read_history(root, task, c);
   return c;
}

} // namespace segue::task
