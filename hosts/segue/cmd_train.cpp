// `segue train MANIFEST -o MODEL [--seed N] [--checkpoint CKPT [--checkpoint-every N]] [--resume
// CKPT]
//  [--json] [--quiet]`
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/files/files.hpp>
#include <segue/task/diagnostics.hpp>
#include <segue/task/json_reader.hpp>
#include <segue/task/pipeline.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include <unistd.h>

namespace segue::cli {
namespace {

// The space a model file (or a checkpoint) is assumed to need: its size is known only once the
// weight model is trained; the samples' largest (pouring's phase_table) is 0.8 MB.
constexpr std::uint64_t model_file_floor_bytes = std::uint64_t(4) << 20;

} // namespace

int cmd_train(int argc, char **argv) {
   const auto args =
       parse_task_arguments(argc, argv,
                            {"-o", "--seed", "--json", "--quiet", "--plugin-path", "--checkpoint",
                             "--checkpoint-every", "--resume", "--variables"});
   if (!args)
      return 2;
   task::TrainCheckpoints checkpoints;
   checkpoints.path = args->checkpoint;
   checkpoints.every = args->checkpoint_every;
   checkpoints.resume = args->resume;
   return guarded("train", [&] {
      auto task = load_task(*args);
      // Before training, not after: a bad -o or --checkpoint, or too little space for the model
      // file (and the checkpoint, written beside it, plus its temporary).
      files::check_output_file(args->output);
      if (!args->checkpoint.empty())
         files::check_output_file(args->checkpoint);
      files::check_free_space(args->output, model_file_floor_bytes);
      if (!args->checkpoint.empty())
         files::check_free_space(args->checkpoint, 2 * model_file_floor_bytes);
      const auto  data = task::build_dataset(task);
      const bool  bar = !args->quiet && !args->json && ::isatty(STDERR_FILENO);
      int         last_drawn = -1;
      std::string stage_drawn;
      auto        stage_start = std::chrono::steady_clock::now();
      const auto  progress = [&](const char *stage, int epoch, int epochs, double loss) {
         if (!bar)
            return;
         if (stage_drawn != stage) { // ETA per stage: a full model's second stage has its own pace
            stage_drawn = stage;
            stage_start = std::chrono::steady_clock::now();
         }
         const int percent = epochs ? 100 * epoch / epochs : 100;
         if (percent == last_drawn && epoch != epochs)
            return;
         last_drawn = percent;
         const int    filled = percent * 30 / 100;
         const double elapsed =
             std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
         const int eta = epoch > 0 ? int(std::lround(elapsed / epoch * (epochs - epoch))) : 0;
         fmt::print(stderr, "\r{:<8} [{:<30}] {:>3}%  epoch {:>5}/{}  loss {:.6g}  ETA {}:{:02}",
                     stage, std::string(std::size_t(filled), '#'), percent, epoch, epochs, loss,
                     eta / 60, eta % 60);
         if (epoch == epochs)
            fmt::print(stderr, "\n");
      };
      const auto outcome = task::train_task(task, data, args->seed, progress, checkpoints);
      task::write_model_file(args->output, outcome.model_file);
      // The model is written: a diagnosis that cannot be made is a warning.
      const task::Diagnostics diagnostics = task::diagnose_trained(task, data, *outcome.model);
      if (!args->json && !args->quiet)
         for (const auto &note : outcome.notes)
            fmt::print(stderr, "segue train: note: {}\n", note);
      if (!args->json)
         for (const auto &warning : diagnostics.warnings)
            fmt::print(stderr, "segue train: warning: {}\n", warning);
      if (args->json) {
         nlohmann::ordered_json j;
         j["model"] = args->output;
         j["train_seconds"] = outcome.seconds;
         j["epochs"] = outcome.epochs;
         j["final_loss"] = outcome.final_loss;
         j["samples"] = data.phase.size();
         // Machine-readable: the weight type as model files name it ("baseline" for phase_table).
         j["weights"] = outcome.model_file["fingerprint"]["weights"]["type"];
         j["loss"] = train::to_string(task.manifest.training->loss);
         j["notes"] = outcome.notes;
         j["diagnostics"] = diagnostics.to_json();
         fmt::print(output(), "{}\n", task::json_text(j));
      } else if (!args->quiet) {
         fmt::print(output(),
                    "trained {} W on {} samples: {} epochs in {:.2f} s, final loss {:.6g} -> {}\n",
                    weights::to_string(task.manifest.weights.type), data.phase.size(),
                    outcome.epochs, outcome.seconds, outcome.final_loss, args->output);
      }
      return 0;
   });
}

} // namespace segue::cli
