// `segue run MANIFEST (--model MODEL | --manual) -o DIR [--variables FILE] [--report] [--json]
// [--quiet]`
#include "commands.hpp"
#include "exit_codes.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/files/files.hpp>
#include <segue/report/report.hpp>
#include <segue/task/json_reader.hpp>
#include <segue/task/pipeline.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

namespace segue::cli {
namespace {

std::string bounds_text(const task::CheckOutcome &c) {
   if (c.bound && c.min_bound)
      return fmt::format("in [{:g}, {:g}]", *c.min_bound, *c.bound);
   if (c.min_bound)
      return fmt::format(">= {:g}", *c.min_bound);
   return c.bound ? fmt::format("<= {:g}", *c.bound) : std::string("(reported)");
}

} // namespace

int cmd_run(int argc, char **argv) {
   // --report and --manual are ours alone: take them out before the shared parser sees them.
   std::vector<char *> rest(argv, argv + argc);
   const auto          take = [&](std::string_view flag) {
      const auto it = std::find_if(rest.begin(), rest.end(),
                                            [&](const char *a) { return std::string_view(a) == flag; });
      if (it == rest.end())
         return false;
      rest.erase(it);
      return true;
   };
   const bool               with_report = take("--report");
   const bool               manual = take("--manual");
   std::vector<std::string> allowed{"-o", "--json", "--quiet", "--plugin-path", "--variables"};
   if (!manual)
      allowed.emplace_back("--model");
   const auto args = parse_task_arguments(int(rest.size()), rest.data(), allowed);
   if (!args)
      return 2;
   return guarded("run", [&] {
      auto task = load_task(*args);
      // Steps that cannot fit in memory, a bad -o or a disk that cannot hold the trajectory are
      // refused before the run, not after.
      task::check_run_memory(task);
      files::check_output_folder(args->output, task::run_folder_files);
      files::check_free_space(args->output, task::predicted_run_bytes(task));
      const auto outcome = manual ? task::run_task_manual(task)
                                  : task::run_task(task, *task::load_model_file(args->model, task));
      task::write_run(args->output, task, outcome);
      const std::string report_path =
          with_report ? report::write_report(args->output, {args->manifest, args->model})
                      : std::string();

      const auto &status = outcome.trajectory.status;
      bool        all_pass = true;
      for (const auto &c : outcome.checks)
         all_pass = all_pass && c.pass;
      // A misbehaving plugin is exit 3 even when the others took over and the checks pass.
      const bool excluded = !outcome.trajectory.exclusions.empty();
      const int  code = !status.ok() ? exit_code(status.fault) : excluded ? 3 : (all_pass ? 0 : 1);
      if (args->json) {
         fmt::print(output(), "{}\n", task::json_text(task::metrics_json(task, outcome)));
      } else if (!args->quiet) {
         fmt::print(output(), "{}: {} steps", task.manifest.name, outcome.trajectory.completed);
         if (!status.ok())
            fmt::print(output(), " (stopped: {})", outcome.trajectory.message);
         fmt::print(output(), "\n");
         for (const auto &c : outcome.checks)
            fmt::print(output(), "  {:<30} {:>12.6g}  {:<14} {}\n", c.name, c.value, bounds_text(c),
                       !c.skipped.empty()       ? "skipped: " + c.skipped
                       : c.bound || c.min_bound ? (c.pass ? "pass" : "FAIL")
                                                : "");
         fmt::print(output(), "wrote {}/trajectory.csv and {}/metrics.json\n", args->output,
                    args->output);
         if (with_report)
            fmt::print(output(), "wrote {}\n", report_path);
      }
      for (const auto &e : outcome.trajectory.exclusions)
         fmt::print(stderr, "segue run: skill '{}' excluded at step {}: {}\n",
                    task.layout.skills[std::size_t(e.skill)].name, e.step, e.message.data());
      if (!status.ok())
         fmt::print(stderr, "segue run: {}\n", outcome.trajectory.message);
      return code;
   });
}

} // namespace segue::cli
