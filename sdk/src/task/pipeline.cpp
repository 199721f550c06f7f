#include "segue/task/pipeline.hpp"

#include "segue/task/csv_table.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/diagonal_weights.hpp"
#include "segue/weights/full_weights.hpp"
#include "segue/weights/phase_table_weights.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <sstream>

namespace segue::task {
namespace fs = std::filesystem;
namespace {

weights::Activation activation(const std::string &name) {
   return name == "tanh" ? weights::Activation::tanh : weights::Activation::silu;
}

std::vector<train::Sample> to_samples(const Dataset &data) {
   std::vector<train::Sample> samples(data.phase.size());
   for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i].phase = data.phase[i];
      samples[i].z_hat = data.z_hat.col(long(i));
      samples[i].z_tilde = data.z_tilde.col(long(i));
   }
   return samples;
}

train::TrainOptions train_options(const TrainingEntry &t, std::uint64_t seed, int epochs) {
   train::TrainOptions o;
   o.loss = t.loss == "reference" ? train::Loss::reference : train::Loss::paper;
   o.epochs = epochs;
   o.batch_size = t.batch;
   o.seed = seed;
   o.adam.learning_rate = t.learning_rate;
   o.adam.schedule.decay = t.schedule == "constant" ? train::Decay::constant
                           : t.schedule == "step"   ? train::Decay::step
                                                    : train::Decay::cosine;
   o.solver = t.solver == "qp"            ? train::SolverPath::qp
              : t.solver == "closed_form" ? train::SolverPath::closed_form
                                          : train::SolverPath::automatic;
   return o;
}

// Mixes a user seed into independent streams (model initialisation, shuffling, second stage).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
   std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
   z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
   z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
   return z ^ (z >> 31);
}

// First difference between two JSON values, as "pointer: what" (empty when equal).
std::string first_difference(const nlohmann::json &a,
                             const nlohmann::json &b,
                             const std::string    &at,
                             const char           *holder = "the model") {
   const bool both_numbers = a.is_number() && b.is_number(); // 6 and 6u are the same dimension
   if ((a.type() != b.type() && !both_numbers) || (!a.is_structured() && a != b))
      return fmt::format("{}: {} has {}, this task has {}", at.empty() ? "/" : at, holder, a.dump(),
                         b.dump());
   if (a.is_object()) {
      // Keys both sides have first: a different weight type says more than a key it implies.
      for (auto it = a.begin(); it != a.end(); ++it) {
         if (!b.contains(it.key()))
            continue;
         auto d = first_difference(*it, b.at(it.key()), at + "/" + it.key(), holder);
         if (!d.empty())
            return d;
      }
      for (auto it = a.begin(); it != a.end(); ++it)
         if (!b.contains(it.key()))
            return fmt::format("{}/{}: {} has {}, this task has nothing", at, it.key(), holder,
                               it->dump());
      for (auto it = b.begin(); it != b.end(); ++it)
         if (!a.contains(it.key()))
            return fmt::format("{}/{}: {} has nothing, this task has {}", at, it.key(), holder,
                               it->dump());
   } else if (a.is_array()) {
      if (a.size() != b.size())
         return fmt::format("{}: {} has {} entries, this task has {}", at.empty() ? "/" : at,
                            holder, a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
         auto d = first_difference(a[i], b[i], fmt::format("{}/{}", at, i), holder);
         if (!d.empty())
            return d;
      }
   }
   return {};
}

std::string csv_number(double v) {
   return fmt::format("{:.17g}", v);
}

} // namespace

// ---- training ---------------------------------------------------------------------------------

namespace {

// The settings a checkpoint must share with the run resuming it: any of them changes the result.
nlohmann::json training_settings(const Manifest &m, std::uint64_t seed, std::size_t samples) {
   const TrainingEntry &t = *m.training;
   nlohmann::json       settings = {{"loss", t.loss},
                                    {"epochs", t.epochs},
                                    {"full_epochs", m.weights.type == "full" ? t.full_epochs : 0},
                                    {"batch", t.batch},
                                    {"learning_rate", t.learning_rate},
                                    {"schedule", t.schedule},
                                    {"solver", t.solver},
                                    {"seed", seed},
                                    {"samples", samples}};
   if (t.restarts > 1) // only then: the files of a single initialisation stay as they were
      settings["restarts"] = {{"count", t.restarts}, {"epochs", t.restart_epochs}};
   return settings;
}

Eigen::VectorXd to_vector(const std::vector<double> &v) {
   return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
}

nlohmann::json to_json_array(const Eigen::VectorXd &v) {
   // nlohmann writes the shortest decimal that reads back as the same double: exact round trip.
   return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

struct Checkpoint {
   std::string         stage;        // "diagonal" or "full"
   train::TrainState   state;        // of that stage; loss_history: that stage's only
   std::vector<double> loss_history; // all stages so far
   std::unique_ptr<weights::DiagonalWeights> diagonal;    // the trained diagonal model (full stage)
   int                                       every = 100; // the period it was written with
};

Checkpoint read_checkpoint(const std::string    &path,
                           const Task           &task,
                           const nlohmann::json &settings,
                           int                   batches) {
   const Manifest      &m = task.manifest;
   const nlohmann::json file = read_json_file(path);
   const JsonNode       root(file, path);
   if (!file.is_object() || root.get_string("format", std::string()) != "segue.checkpoint")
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

   Checkpoint c;
   c.every = root.get_int("checkpoint_every", 100);
   if (c.every < 1)
      root.at("checkpoint_every")
          .fail(fmt::format("expected a positive integer, found {}", c.every));
   const auto stage = root.at("stage");
   c.stage = stage.as_string();
   if (c.stage != "diagonal" && !(c.stage == "full" && m.weights.type == "full"))
      stage.fail(fmt::format("expected {}, found \"{}\"",
                             m.weights.type == "full" ? "\"diagonal\" or \"full\"" : "\"diagonal\"",
                             c.stage));
   const bool full = c.stage == "full";
   const int  stage_epochs = full ? m.training->full_epochs : m.training->epochs;
   const auto epochs_done = root.at("epochs_done");
   c.state.epoch = epochs_done.as_int();
   if (c.state.epoch < 0 || c.state.epoch > stage_epochs)
      epochs_done.fail(fmt::format("expected 0 to {} (the {} stage's epochs), found {}",
                                   stage_epochs, c.stage, c.state.epoch));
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
   const auto history = root.at("loss_history");
   c.loss_history = history.as_numbers();
   const std::size_t before = full ? std::size_t(m.training->epochs) : 0;
   if (c.loss_history.size() != before + std::size_t(c.state.epoch))
      history.fail(fmt::format("expected {} entries (one per epoch done), found {}",
                               before + std::size_t(c.state.epoch), c.loss_history.size()));
   c.state.loss_history.assign(c.loss_history.begin() + long(before), c.loss_history.end());
   if (full) {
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
   } else if (root.has("diagonal")) {
      root.at("diagonal").fail("only a checkpoint of the full stage holds the diagonal model");
   }
   return c;
}

} // namespace

TrainOutcome train_task(Task                        &task,
                        const Dataset               &data,
                        std::optional<std::uint64_t> seed_override,
                        const TrainProgress         &progress,
                        const TrainCheckpoints      &checkpoints) {
   const Manifest      &m = task.manifest;
   const TrainingEntry &t = *m.training;
   const std::uint64_t  seed = seed_override.value_or(t.seed);
   const auto           samples = to_samples(data);
   const auto           start = std::chrono::steady_clock::now();
   const auto           settings = training_settings(m, seed, samples.size());
   const int            n_samples = int(samples.size());
   const int            batch = std::max(1, std::min(t.batch, n_samples));
   const int            batches = n_samples > 0 ? (n_samples + batch - 1) / batch : 0;

   std::optional<Checkpoint> resume;
   if (!checkpoints.resume.empty()) {
      if (m.weights.type == "baseline")
         throw InputError(
             fmt::format("{}: a baseline model is fitted, not trained: nothing to resume", m.file));
      resume = read_checkpoint(checkpoints.resume, task, settings, batches);
   }
   const std::string checkpoint_path =
       !checkpoints.path.empty() ? checkpoints.path : checkpoints.resume;
   const int every = checkpoints.every > 0 ? checkpoints.every : resume ? resume->every : 100;

   TrainOutcome             outcome;
   weights::DiagonalOptions diagonal_options;
   diagonal_options.hidden = m.weights.hidden;
   diagonal_options.activation = activation(m.weights.activation);
   auto diagonal = std::make_unique<weights::DiagonalWeights>(task.layout, diagonal_options,
                                                              derive_seed(seed, 0));
   nlohmann::json diagonal_json; // the trained diagonal model, for the full stage's checkpoints

   const auto stage = [&](weights::WeightModel &model, const char *name, int epochs,
                          std::uint64_t stream) {
      auto options = train_options(t, derive_seed(seed, stream), epochs);
      if (progress)
         options.progress = [&, name, epochs](int epoch, double loss) {
            progress(name, epoch, epochs, loss);
         };
      if (resume && resume->stage == name) {
         if (resume->state.theta.size() != model.n_parameters())
            throw InputError(fmt::format(
                "{}: /parameters: expected {} numbers (the {} model's), found {}",
                checkpoints.resume, model.n_parameters(), name, resume->state.theta.size()));
         for (const auto &[field, v] :
              {std::pair{"m", &resume->state.adam.m}, std::pair{"v", &resume->state.adam.v}})
            if (v->size() != model.n_parameters())
               throw InputError(
                   fmt::format("{}: /adam/{}: expected {} numbers (one per parameter), found {}",
                               checkpoints.resume, field, model.n_parameters(), v->size()));
         options.resume = resume->state;
      }
      const int epochs_before = outcome.epochs; // of the earlier stage
      if (!checkpoint_path.empty()) {
         options.checkpoint_every = every;
         options.checkpoint = [&, name, epochs_before](int epoch, const train::TrainState &state) {
            nlohmann::json c;
            c["format"] = "segue.checkpoint";
            c["version"] = 1;
            c["task"] = m.name;
            c["fingerprint"] = fingerprint(task);
            c["training"] = settings;
            c["stage"] = name;
            c["epochs_done"] = epoch;
            c["checkpoint_every"] = every;
            c["parameters"] = to_json_array(state.theta);
            c["adam"] = {{"m", to_json_array(state.adam.m)},
                         {"v", to_json_array(state.adam.v)},
                         {"steps", state.adam.steps}};
            // Not stored: the shuffling generator, recreated by replaying the seeded shuffles.
            c["shuffle"] = {{"seed", options.seed}, {"replayed_epochs", epoch}};
            std::vector<double> history = outcome.loss_history;
            history.insert(history.end(), state.loss_history.begin(), state.loss_history.end());
            c["loss_history"] = history;
            if (std::string(name) == "full")
               c["diagonal"] = diagonal_json;
            write_file_atomically(checkpoint_path, c.dump(1) + "\n");
            if (checkpoints.stop_after > 0 && epochs_before + epoch >= checkpoints.stop_after)
               throw TrainingStopped(
                   fmt::format("stopped after epoch {} of the {} stage, checkpoint {}", epoch, name,
                               checkpoint_path));
         };
      }
      train::TrainReport report;
      try {
         report = train::train(model, task.layout, samples, options);
      } catch (const std::invalid_argument &e) {
         throw InputError(fmt::format("{}: /training: {}", m.file, e.what()));
      }
      outcome.epochs += epochs;
      outcome.final_loss = report.final_loss;
      outcome.loss_history.insert(outcome.loss_history.end(), report.loss_history.begin(),
                                  report.loss_history.end());
   };
   if (m.weights.type == "baseline") {
      // The paper's baseline: the loss minimised independently at every demonstrated phase.
      try {
         outcome.model = std::make_unique<weights::PhaseTableWeights>(
             weights::PhaseTableWeights::fit(task.layout, data.phase, data.z_hat, data.z_tilde));
      } catch (const std::invalid_argument &e) {
         throw InputError(fmt::format("{}: /training: {}", m.file, e.what()));
      }
      outcome.final_loss =
          train::mean_loss(*outcome.model, task.layout, samples, train::Loss::paper);
   } else if (resume && resume->stage == "full") {
      // The diagonal stage is done: its model and losses come from the checkpoint.
      outcome.epochs = t.epochs;
      outcome.loss_history.assign(resume->loss_history.begin(),
                                  resume->loss_history.begin() + t.epochs);
      outcome.model = std::move(resume->diagonal);
   } else {
      if (t.restarts > 1 && !resume) {
         // Softmax weights can saturate early on a skill and stay there (the gradient vanishes):
         // try several initialisations for a few epochs and train the one that got furthest.
         double        best = std::numeric_limits<double>::infinity();
         std::uint64_t best_seed = derive_seed(seed, 0);
         for (int r = 0; r < t.restarts; ++r) {
            const std::uint64_t      init = r == 0 ? best_seed : derive_seed(seed, 100 + r);
            weights::DiagonalWeights probe(task.layout, diagonal_options, init);
            train::TrainReport       report;
            try {
               report =
                   train::train(probe, task.layout, samples,
                                train_options(t, derive_seed(seed, 200 + r), t.restart_epochs));
            } catch (const std::invalid_argument &e) {
               throw InputError(fmt::format("{}: /training: {}", m.file, e.what()));
            }
            if (report.final_loss < best)
               best = report.final_loss, best_seed = init;
         }
         diagonal =
             std::make_unique<weights::DiagonalWeights>(task.layout, diagonal_options, best_seed);
      }
      stage(*diagonal, "diagonal", t.epochs, 1);
      outcome.model = std::move(diagonal);
   }
   if (m.weights.type == "full") {
      const auto &trained = static_cast<const weights::DiagonalWeights &>(*outcome.model);
      diagonal_json = trained.to_json();
      weights::FullOptions full_options;
      full_options.hidden = m.weights.hidden;
      full_options.activation = activation(m.weights.activation);
      full_options.v_max = m.weights.max_correlation;
      full_options.coupling = *weights::coupling_from_string(m.weights.coupling); // checked
      auto full =
          std::make_unique<weights::FullWeights>(trained, full_options, derive_seed(seed, 2));
      stage(*full, "full", t.full_epochs, 3);
      outcome.model = std::move(full);
   }
   outcome.seconds =
       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

   // No timings in the file: the same seed gives a byte-identical model.
   nlohmann::json file;
   file["format"] = "segue.model";
   file["version"] = 1;
   file["task"] = m.name;
   file["fingerprint"] = fingerprint(task);
   file["training"] = {{"loss", t.loss},
                       {"epochs", m.weights.type == "baseline" ? 0 : t.epochs},
                       {"full_epochs", m.weights.type == "full" ? t.full_epochs : 0},
                       {"batch", t.batch},
                       {"learning_rate", t.learning_rate},
                       {"schedule", t.schedule},
                       {"seed", seed},
                       {"samples", samples.size()},
                       {"final_loss", outcome.final_loss}};
   if (settings.contains("restarts"))
      file["training"]["restarts"] = settings["restarts"];
   file["weights"] = outcome.model->to_json();
   outcome.model_file = std::move(file);
   return outcome;
}

// ---- model files ------------------------------------------------------------------------------

nlohmann::json fingerprint(const Task &task) {
   const Manifest &m = task.manifest;
   nlohmann::json  f;
   f["quantities"] = nlohmann::json::array();
   for (const auto &q : task.layout.quantities)
      f["quantities"].push_back(
          {{"name", q.name}, {"geometry", to_string(q.geometry)}, {"dim", q.dim}});
   f["skills"] = nlohmann::json::array();
   for (std::size_t k = 0; k < task.layout.skills.size(); ++k) {
      const auto    &skill = task.layout.skills[k];
      const auto    &info = task.skills[k]->info();
      nlohmann::json channels = nlohmann::json::array();
      for (int c : skill.channels) {
         const auto &ch = task.layout.channels[std::size_t(c)];
         channels.push_back({{"quantity", task.layout.quantities[std::size_t(ch.quantity)].name},
                             {"level", ch.level == Level::target ? "target" : "velocity"},
                             {"tangent_dim", ch.tangent_dim}});
      }
      f["skills"].push_back({{"name", skill.name},
                             {"plugin", info.id},
                             {"plugin_version", info.version},
                             {"group", skill.group},
                             {"channels", channels}});
   }
   f["weights"] = {{"type", m.weights.type},
                   {"hidden", m.weights.hidden},
                   {"activation", m.weights.activation}};
   if (m.weights.type == "full")
      f["weights"]["max_correlation"] = m.weights.max_correlation;
   if (m.weights.type == "full" && m.weights.coupling != "all") // older fingerprints unchanged
      f["weights"]["coupling"] = m.weights.coupling;
   return f;
}

void write_model_file(const std::string &path, const nlohmann::json &model_file) {
   write_file_atomically(path, model_file.dump(1) + "\n");
}

std::unique_ptr<weights::WeightModel> load_model_file(const std::string &path, const Task &task) {
   const nlohmann::json file = read_json_file(path);
   const JsonNode       root(file, path);
   if (root.get_string("format", std::string()) != "segue.model")
      root.fail("not a Segue model file (expected \"format\": \"segue.model\")");
   if (root.get_int("version", 0) != 1)
      root.at("version").fail("this segue reads model files of version 1");
   const auto difference =
       first_difference(root.at("fingerprint").value(), fingerprint(task), "/fingerprint");
   if (!difference.empty())
      throw InputError(fmt::format("{}: made for another task: {} (retrain with `segue train {}`)",
                                   path, difference, task.manifest.file));
   try {
      return weights::weight_model_from_json(root.at("weights").value(), task.layout);
   } catch (const std::exception &e) {
      throw InputError(fmt::format("{}: /weights: {}", path, e.what()));
   }
}

// ---- execution --------------------------------------------------------------------------------

int InstanceEvaluator::evaluate(const double *state,
                                int           state_size,
                                double        phase,
                                double        time,
                                double        dt,
                                double       *out,
                                int           out_size) noexcept {
   return instance_->evaluate(state, state_size, phase, time, dt, out, out_size);
}

const char *InstanceEvaluator::last_error() const noexcept {
   return instance_->last_error();
}

ModelWeights::ModelWeights(const weights::WeightModel &model)
    : model_(&model), workspace_(model.make_workspace(1)) {}

void ModelWeights::weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept {
   model_->evaluate(s, W, *workspace_);
}

void ModelWeights::skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept {
   model_->skill_weights(s, w, *workspace_);
}

std::unique_ptr<Execution> make_execution(Task &task, const weights::WeightModel &model) {
   return make_execution(task, std::make_unique<ModelWeights>(model));
}

std::unique_ptr<Execution> make_execution(Task &task, std::unique_ptr<exec::WeightSource> weights) {
   auto run = std::make_unique<Execution>();
   run->evaluators.reserve(task.skills.size());
   std::vector<exec::SkillEvaluator *> skills;
   for (auto &instance : task.skills) {
      run->evaluators.emplace_back(*instance);
      skills.push_back(&run->evaluators.back());
   }
   run->weights = std::move(weights);
   exec::ExecutorOptions options;
   options.dt = task.manifest.execution.dt;
   options.gain = task.manifest.execution.gain;
   options.damping = task.manifest.execution.damping;
   options.skill_time_budget = task.manifest.execution.skill_time_budget_us * 1e-6;
   options.exclude_faulty_skills = task.manifest.execution.exclude_faulty_skills;
   run->executor = std::make_unique<exec::Executor>(task.layout, task.robot, task.bindings, skills,
                                                    *run->weights, options);
   run->executor->prepare();
   return run;
}

namespace {

RunOutcome run_with(Task &task, Execution &execution, const weights::WeightModel *model) {
   const Manifest &m = task.manifest;
   for (auto &instance : task.skills)
      instance->reset();
   const Eigen::Map<const Eigen::VectorXd> q0(m.execution.q0.data(), long(m.execution.q0.size()));
   RunOutcome                              outcome;
   outcome.trajectory =
       exec::run(*execution.executor, q0, {m.execution.steps, m.execution.extra_steps});
   const auto &traj = outcome.trajectory;

   // One record row per completed step: the state after it (trajectory row t + 1).
   const int steps = traj.completed;
   auto     &record = outcome.record;
   record.dt = m.execution.dt;
   record.phase = traj.phase.head(steps);
   record.q = traj.q.middleRows(1, steps);
   record.skill_weights = traj.skill_weights.topRows(steps);
   const auto &map = execution.executor->task_map();
   for (int i = 0; i < map.size(); ++i)
      record.quantities.push_back(
          traj.values.block(1, map.entry(i).value_offset, steps, map.entry(i).dim));

   std::vector<CsvTable>        demos;
   std::vector<Eigen::MatrixXd> learned;
   if (m.training) {
      for (const auto &d : m.training->demonstrations)
         demos.push_back(read_csv(d.file));
   }
   if (m.training && model) {
      auto workspace = model->make_workspace(1);
      for (std::size_t i = 0; i < demos.size(); ++i) {
         const auto     &d = m.training->demonstrations[i];
         const auto     &table = demos[i];
         const int       phase_column = table.column(d.phase_column);
         Eigen::MatrixXd w(table.rows.rows(), model->n_skills());
         Eigen::VectorXd row(model->n_skills());
         for (long r = 0; r < table.rows.rows(); ++r) {
            model->skill_weights(table.rows(r, phase_column), row, *workspace);
            w.row(r) = row.transpose();
         }
         learned.push_back(std::move(w));
      }
   }
   outcome.checks = evaluate_checks(m, record, demos, learned);
   return outcome;
}

} // namespace

RunOutcome run_task(Task &task, const weights::WeightModel &model) {
   const auto execution = make_execution(task, model);
   return run_with(task, *execution, &model);
}

RunOutcome run_task_manual(Task &task) {
   const Manifest  &m = task.manifest;
   std::vector<int> order;
   // The manifest reader checked the names; no order given: the skills in manifest order.
   for (const auto &name : m.execution.manual_order)
      order.push_back(m.skill_index(name));
   if (order.empty())
      for (std::size_t k = 0; k < m.skills.size(); ++k)
         order.push_back(int(k));
   const auto execution =
       make_execution(task, std::make_unique<exec::SequentialWeights>(
                                task.layout, order, m.execution.manual_speed_fraction,
                                m.execution.manual_min_steps));
   auto outcome = run_with(task, *execution, nullptr);
   outcome.mode = "manual";
   return outcome;
}

nlohmann::ordered_json metrics_json(const Task &task, const RunOutcome &outcome) {
   nlohmann::ordered_json j;
   const auto            &status = outcome.trajectory.status;
   j["task"] = task.manifest.name;
   j["manifest"] =
       fs::absolute(task.manifest.file).lexically_normal().string(); // for `segue report DIR`
   if (!task.manifest.variables.empty())
      for (const auto &[name, value] : task.manifest.variables)
         j["variables"][name] = nlohmann::ordered_json::parse(value.dump());
   j["mode"] = outcome.mode;
   j["steps"] = outcome.trajectory.completed;
   j["planned_steps"] = task.manifest.execution.steps + task.manifest.execution.extra_steps;
   j["status"] = {
       {"ok", status.ok()},
       {"fault", exec::to_string(status.fault)},
       {"step", status.step},
       {"skill", status.skill >= 0
                     ? nlohmann::ordered_json(task.layout.skills[std::size_t(status.skill)].name)
                     : nlohmann::ordered_json()},
       {"message", outcome.trajectory.message}};
   nlohmann::ordered_json excluded = nlohmann::ordered_json::array();
   for (const auto &e : outcome.trajectory.exclusions)
      excluded.push_back({{"skill", task.layout.skills[std::size_t(e.skill)].name},
                          {"step", e.step},
                          {"fault", exec::to_string(e.fault)},
                          {"message", std::string(e.message.data())}});
   j["excluded"] = excluded;
   nlohmann::ordered_json checks = nlohmann::ordered_json::object();
   for (const auto &c : outcome.checks) {
      checks[c.name] = {
          {"value",
           std::isfinite(c.value) ? nlohmann::ordered_json(c.value) : nlohmann::ordered_json()},
          {"bound", c.bound ? nlohmann::ordered_json(*c.bound) : nlohmann::ordered_json()},
          {"pass", c.pass}};
      if (c.min_bound) // a lower bound too (tilt_duration, ...): only then, so older readers
         checks[c.name]["min"] = *c.min_bound; // of metrics.json see what they know
   }
   j["checks"] = checks;
   return j;
}

void write_run(const std::string &dir, const Task &task, const RunOutcome &outcome) {
   std::error_code ec;
   fs::create_directories(dir, ec);
   if (ec)
      throw InputError(fmt::format("{}: cannot create the output folder: {}", dir, ec.message()));

   const auto        &layout = task.layout;
   const auto        &traj = outcome.trajectory;
   const auto        &record = outcome.record;
   std::ostringstream csv;
   csv << "step,phase,time";
   for (const auto &name : task.robot->joint_names())
      csv << ",q_" << name;
   for (std::size_t qi = 0; qi < layout.quantities.size(); ++qi)
      for (int i = 0; i < layout.quantities[qi].dim; ++i)
         csv << ',' << layout.quantities[qi].name << '[' << i << ']';
   for (const auto &s : layout.skills)
      csv << ",w_" << s.name;
   csv << '\n';
   for (int t = 0; t < record.steps(); ++t) {
      csv << t << ',' << csv_number(record.phase[t]) << ',' << csv_number(traj.time[t]);
      for (long j = 0; j < record.q.cols(); ++j)
         csv << ',' << csv_number(record.q(t, j));
      for (const auto &values : record.quantities)
         for (long i = 0; i < values.cols(); ++i)
            csv << ',' << csv_number(values(t, i));
      for (long k = 0; k < record.skill_weights.cols(); ++k)
         csv << ',' << csv_number(record.skill_weights(t, k));
      csv << '\n';
   }
   const auto metrics = metrics_json(task, outcome);
   write_file_atomically((fs::path(dir) / "trajectory.csv").string(), csv.str());
   write_file_atomically((fs::path(dir) / "metrics.json").string(), metrics.dump(1) + "\n");
}

} // namespace segue::task
