// train_task: the weight model of a task trained on its demonstrations, stage by stage (restarts,
// the diagonal stage, the full stage) or the phase table fitted, with checkpoints and resumption.
#include "segue/task/training.hpp"

#include "checkpoint.hpp"

#include "segue/task/errors.hpp"
#include "segue/task/model_file.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/diagonal_weights.hpp"
#include "segue/weights/full_weights.hpp"
#include "segue/weights/phase_table_weights.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>

namespace segue::task {
namespace {

train::TrainOptions train_options(const TrainingEntry &t, std::uint64_t seed, int epochs) {
   train::TrainOptions o;
   o.loss = t.loss;
   o.epochs = epochs;
   o.batch_size = t.batch;
   o.seed = seed;
   o.adam.learning_rate = t.learning_rate;
   o.adam.schedule.decay = t.schedule;
   o.solver = t.solver;
   return o;
}

// Mixes a user seed into independent streams (model initialisation, shuffling, second stage).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
   std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
   z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
   z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
   return z ^ (z >> 31);
}

// One training in progress: what its stages share.
struct Training {
   Training(Task &task_, std::uint64_t seed_, const Dataset &data_, const TrainProgress &progress_)
       : task(task_), m(task_.manifest), t(*m.training), seed(seed_), data(data_),
         samples(to_samples(data_)),
         settings(training_settings(m, seed, samples.size(), SettingsFor::checkpoint)),
         progress(progress_) {}

   Task                      &task;
   const Manifest            &m;
   const TrainingEntry       &t;
   std::uint64_t              seed;
   const Dataset             &data;
   std::vector<train::Sample> samples;
   nlohmann::json             settings; // training_settings(.., checkpoint)
   const TrainProgress       &progress;
   std::optional<Checkpoint>  resume;
   std::string                resume_path;
   std::string                checkpoint_path; // empty: no checkpoints
   int                        every = 100;
   nlohmann::json             diagonal_json; // the trained diagonal model (full stage)
   TrainOutcome               outcome;
};

train::TrainReport train_or_explain(const Training            &run,
                                    weights::WeightModel      &model,
                                    const train::TrainOptions &options) {
   try {
      return train::train(model, run.task.layout, run.samples, options);
   } catch (const std::invalid_argument &e) {
      throw InputError(fmt::format("{}: /training: {}", run.m.file, e.what()));
   }
}

// The resumed state of stage `name`, checked against the model it continues.
train::TrainState
resumed_state(const Training &run, const weights::WeightModel &model, const char *name) {
   const auto &state = run.resume->state;
   if (state.theta.size() != model.n_parameters())
      throw InputError(
          fmt::format("{}: /parameters: expected {} numbers (the {} model's), found {}",
                      run.resume_path, model.n_parameters(), name, state.theta.size()));
   for (const auto &[field, v] : {std::pair{"m", &state.adam.m}, std::pair{"v", &state.adam.v}})
      if (v->size() != model.n_parameters())
         throw InputError(
             fmt::format("{}: /adam/{}: expected {} numbers (one per parameter), found {}",
                         run.resume_path, field, model.n_parameters(), v->size()));
   return state;
}

// Trains `model` for one stage ("diagonal" or "full"), resumed and checkpointed as asked.
void train_stage(Training             &run,
                 weights::WeightModel &model,
                 const char           *name,
                 int                   epochs,
                 std::uint64_t         stream) {
   auto options = train_options(run.t, derive_seed(run.seed, stream), epochs);
   if (run.progress)
      options.progress = [&run, name, epochs](int epoch, double loss) {
         run.progress(name, epoch, epochs, loss);
      };
   if (run.resume && run.resume->stage == name)
      options.resume = resumed_state(run, model, name);
   if (!run.checkpoint_path.empty()) {
      options.checkpoint_every = run.every;
      CheckpointStage where;
      where.stage = name;
      where.every = run.every;
      where.shuffle_seed = options.seed;
      where.earlier_losses = &run.outcome.loss_history;
      where.diagonal = std::string(name) == "full" ? &run.diagonal_json : nullptr;
      options.checkpoint = [&run, where](int, const train::TrainState &state) {
         write_checkpoint(run.checkpoint_path, run.task, run.settings, where, state);
      };
   }
   const auto report = train_or_explain(run, model, options);
   run.outcome.epochs += epochs;
   run.outcome.final_loss = report.final_loss;
   run.outcome.loss_history.insert(run.outcome.loss_history.end(), report.loss_history.begin(),
                                   report.loss_history.end());
}

// Softmax weights can saturate early on a skill and stay there (the gradient vanishes): tries
// several initialisations for a few epochs and returns the seed of the one that got furthest.
std::uint64_t best_initialisation(const Training &run, const weights::DiagonalOptions &options) {
   double        best = std::numeric_limits<double>::infinity();
   std::uint64_t best_seed = derive_seed(run.seed, 0);
   for (int r = 0; r < run.t.restarts; ++r) {
      const std::uint64_t      init = r == 0 ? best_seed : derive_seed(run.seed, 100 + r);
      weights::DiagonalWeights probe(run.task.layout, options, init);
      const auto               report = train_or_explain(
                        run, probe, train_options(run.t, derive_seed(run.seed, 200 + r), run.t.restart_epochs));
      if (report.final_loss < best)
         best = report.final_loss, best_seed = init;
   }
   return best_seed;
}

// The per-phase fit as a starting point: the network's skill weights are fitted to it (mixed with
// 20 % of the uniform split of each group, so that no softmax starts saturated) before the loss
// takes over. A network trained from a random start can hold a skill's weight at 1 past its
// hand-over (the softmax's gradient vanishes there); the per-phase fit has no such memory.
void initialise_from_phase_table(Training &run, weights::DiagonalWeights &model) {
   const auto &layout = run.task.layout;
   const auto &phases = run.data.phase;
   const long  N = long(phases.size());
   const auto  table =
       weights::PhaseTableWeights::fit(layout, phases, run.data.z_hat, run.data.z_tilde);
   auto             ws = table.make_workspace();
   Eigen::VectorXd  w(table.n_skills());
   Eigen::MatrixXd  targets(table.n_skills(), N);
   constexpr double uniform = 0.2;
   for (long i = 0; i < N; ++i) {
      table.skill_weights(phases[std::size_t(i)], w, *ws);
      for (int k = 0; k < table.n_skills(); ++k) {
         const auto group_size =
             double(layout.groups[std::size_t(layout.skills[std::size_t(k)].group)].size());
         targets(k, i) = (1.0 - uniform) * w[k] + uniform / group_size;
      }
   }
   train::imitate(model, phases, targets,
                  train_options(run.t, derive_seed(run.seed, 300), run.t.init_epochs));
}

std::unique_ptr<weights::DiagonalWeights> train_diagonal(Training &run) {
   weights::DiagonalOptions options;
   options.hidden = run.m.weights.hidden;
   options.activation = run.m.weights.activation;
   const std::uint64_t init = run.t.restarts > 1 && !run.resume ? best_initialisation(run, options)
                                                                : derive_seed(run.seed, 0);
   auto diagonal = std::make_unique<weights::DiagonalWeights>(run.task.layout, options, init);
   if (run.t.init_from_phase_table && !run.resume)
      initialise_from_phase_table(run, *diagonal);
   train_stage(run, *diagonal, "diagonal", run.t.epochs, 1);
   return diagonal;
}

// The full model's diagonal part: trained, or from a checkpoint of the full stage.
std::unique_ptr<weights::DiagonalWeights> diagonal_for_full(Training &run) {
   if (!run.resume || run.resume->stage != "full")
      return train_diagonal(run);
   // The diagonal stage is done: its model and losses come from the checkpoint.
   run.outcome.epochs = run.t.epochs;
   run.outcome.loss_history.assign(run.resume->loss_history.begin(),
                                   run.resume->loss_history.begin() + run.t.epochs);
   return std::move(run.resume->diagonal);
}

// The full stage starts at the diagonal stage's model and may only improve it: the trained full
// model is kept when no quantity's solution loss is worse than with the diagonal stage's weights
// (within 10 % + 0.002), else the full model is the diagonal one with no coupling (W exactly
// diagonal). The stage can lower the total by trading one quantity for another: where the
// demonstration leaves a quantity undriven (its skills' total weight 0, e.g. the wrist angle while
// only position-only skills act), that quantity's residual cannot be removed by skill weights, and
// the couplings of W, whose effect on y*_q grows like √(w_a / S_q) as q's total weight S_q → 0,
// buy it down at the cost of the driven quantities (docs/learning.md, "The full stage").
std::unique_ptr<weights::FullWeights>
keep_full_stage_if_better(Training                             &run,
                          const weights::DiagonalWeights       &diagonal,
                          weights::FullOptions                  options,
                          std::unique_ptr<weights::FullWeights> full) {
   const auto &layout = run.task.layout;
   options.output_scale = 0.0; // U_k = 0: every off-diagonal block exactly 0
   options.norm_bias = 0.0;
   auto decoupled =
       std::make_unique<weights::FullWeights>(diagonal, options, derive_seed(run.seed, 2));
   const auto  trained = train::quantity_losses(*full, layout, run.samples, run.t.solver);
   const auto  before = train::quantity_losses(*decoupled, layout, run.samples, run.t.solver);
   std::string worse;
   for (std::size_t q = 0; q < trained.size(); ++q)
      if (trained[q] > 1.1 * before[q] + 0.002)
         worse += fmt::format("{}'{}' {:.3g} → {:.3g}", worse.empty() ? "" : ", ",
                              layout.quantities[q].name, before[q], trained[q]);
   if (worse.empty())
      return full;
   run.outcome.notes.push_back(fmt::format(
       "the full stage fitted {} worse than the diagonal stage (solution loss per quantity): the "
       "full model keeps the diagonal stage's weights, with no coupling",
       worse));
   run.outcome.final_loss =
       train::mean_loss(*decoupled, layout, run.samples, run.t.loss, run.t.solver);
   return decoupled;
}

std::unique_ptr<weights::FullWeights> train_full(Training &run) {
   const auto diagonal = diagonal_for_full(run);
   run.diagonal_json = diagonal->to_json();
   weights::FullOptions options;
   options.hidden = run.m.weights.hidden;
   options.activation = run.m.weights.activation;
   options.v_max = run.m.weights.max_correlation;
   options.coupling = run.m.weights.coupling;
   auto full = std::make_unique<weights::FullWeights>(*diagonal, options, derive_seed(run.seed, 2));
   train_stage(run, *full, "full", run.t.full_epochs, 3);
   return keep_full_stage_if_better(run, *diagonal, options, std::move(full));
}

// The paper's per-phase comparison (§V-A): the loss minimised independently at every demonstrated
// phase, no network.
std::unique_ptr<weights::PhaseTableWeights> fit_phase_table(Training &run, const Dataset &data) {
   std::unique_ptr<weights::PhaseTableWeights> model;
   try {
      model = std::make_unique<weights::PhaseTableWeights>(
          weights::PhaseTableWeights::fit(run.task.layout, data.phase, data.z_hat, data.z_tilde));
   } catch (const std::invalid_argument &e) {
      throw InputError(fmt::format("{}: /training: {}", run.m.file, e.what()));
   }
   run.outcome.final_loss = train::mean_loss(*model, run.task.layout, run.samples, run.t.loss);
   return model;
}

std::unique_ptr<weights::WeightModel> train_model(Training &run, const Dataset &data) {
   switch (run.m.weights.type) {
   case weights::WeightType::diagonal:
      return train_diagonal(run);
   case weights::WeightType::full:
      return train_full(run);
   case weights::WeightType::phase_table:
      return fit_phase_table(run, data);
   }
   return nullptr;
}

} // namespace

TrainOutcome train_task(Task                        &task,
                        const Dataset               &data,
                        std::optional<std::uint64_t> seed_override,
                        const TrainProgress         &progress,
                        const TrainCheckpoints      &checkpoints) {
   const Manifest &m = task.manifest;
   const auto      start = std::chrono::steady_clock::now();
   Training        run(task, seed_override.value_or(m.training->seed), data, progress);
   const int       n_samples = int(run.samples.size());
   const int       batch = std::max(1, std::min(run.t.batch, n_samples));
   const int       batches = n_samples > 0 ? (n_samples + batch - 1) / batch : 0;
   if (!checkpoints.resume.empty()) {
      if (m.weights.type == weights::WeightType::phase_table)
         throw InputError(fmt::format(
             "{}: a phase_table model is fitted, not trained: nothing to resume", m.file));
      run.resume = read_checkpoint(checkpoints.resume, task, run.settings, batches);
      run.resume_path = checkpoints.resume;
   }
   run.checkpoint_path = !checkpoints.path.empty() ? checkpoints.path : checkpoints.resume;
   run.every = checkpoints.every > 0 ? checkpoints.every : run.resume ? run.resume->every : 100;

   auto         model = train_model(run, data);
   TrainOutcome outcome = std::move(run.outcome);
   outcome.model = std::move(model);
   outcome.seconds =
       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
   auto training = training_settings(m, run.seed, run.samples.size(), SettingsFor::model_file);
   training["final_loss"] = outcome.final_loss;
   outcome.model_file = model_file_json(task, std::move(training), *outcome.model);
   return outcome;
}

} // namespace segue::task
