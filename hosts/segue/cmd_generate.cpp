// `segue generate MANIFEST --profile PROFILE.csv -o DEMO.csv`
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/task/generate.hpp>

#include <fmt/format.h>

namespace segue::cli {

int cmd_generate(int argc, char **argv) {
   const auto args = parse_task_arguments(
       argc, argv, {"--profile", "-o", "--quiet", "--plugin-path", "--variables"});
   if (!args)
      return 2;
   return guarded("generate", [&] {
      auto       task = load_task(*args);
      const auto profile = task::read_csv(args->profile);
      task::write_file_atomically(args->output, task::generate_demonstration(task, profile));
      if (!args->quiet)
         fmt::print(output(), "wrote {} ({} steps)\n", args->output, task.manifest.execution.steps);
      return 0;
   });
}

} // namespace segue::cli
