// `segue run MANIFEST --model MODEL -o DIR [--json] [--quiet]`
#include "commands.hpp"
#include "task_cli.hpp"

#include <segue/task/pipeline.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace segue::cli {

int cmd_run(int argc, char **argv) {
   const auto args = parse_task_arguments(argc, argv, {"--model", "-o", "--json", "--quiet", "--plugin-path"});
   if (!args) return 2;
   return guarded("run", [&] {
      auto       task = task::load_task(args->manifest, args->plugin_paths);
      const auto model = task::load_model_file(args->model, task);
      const auto outcome = task::run_task(task, *model);
      task::write_run(args->output, task, outcome);

      const auto &status = outcome.trajectory.status;
      bool        all_pass = true;
      for (const auto &c : outcome.checks) all_pass = all_pass && c.pass;
      const int code = !status.ok() ? exec::exit_code(status.fault) : (all_pass ? 0 : 1);
      if (args->json) {
         fmt::print("{}\n", task::metrics_json(task, outcome).dump());
      } else if (!args->quiet) {
         fmt::print("{}: {} steps", task.manifest.name, outcome.trajectory.completed);
         if (!status.ok()) fmt::print(" (stopped: {})", outcome.trajectory.message);
         fmt::print("\n");
         for (const auto &c : outcome.checks)
            fmt::print("  {:<30} {:>12.6g}  {:<14} {}\n", c.name, c.value,
                       c.bound ? fmt::format("<= {:g}", *c.bound) : std::string("(reported)"),
                       c.bound ? (c.pass ? "pass" : "FAIL") : "");
         fmt::print("wrote {}/trajectory.csv and {}/metrics.json\n", args->output, args->output);
      }
      if (!status.ok())
         fmt::print(stderr, "segue run: {}\n", outcome.trajectory.message);
      return code;
   });
}

} // namespace segue::cli
