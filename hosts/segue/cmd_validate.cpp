// `segue validate MANIFEST [--json]`: everything short of training and running.
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/task/dataset.hpp>
#include <segue/task/json_reader.hpp>
#include <segue/task/task.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace segue::cli {

int cmd_validate(int argc, char **argv) {
   const auto args =
       parse_task_arguments(argc, argv, {"--json", "--quiet", "--plugin-path", "--variables"});
   if (!args)
      return 2;
   return guarded("validate", [&] {
      auto   task = load_task(*args);
      size_t samples = 0;
      if (task.manifest.training)
         samples = task::build_dataset(task).phase.size();
      if (args->json) {
         nlohmann::ordered_json j;
         j["valid"] = true;
         j["skills"] = task.layout.skills.size();
         j["quantities"] = task.layout.quantities.size();
         j["n_z"] = task.layout.n_z;
         j["groups"] = task.layout.groups.size();
         j["samples"] = samples;
         fmt::print(output(), "{}\n", task::json_text(j));
      } else if (!args->quiet) {
         fmt::print(
             output(),
             "{}: valid — {} skills on {} quantities (z has {} entries, {} softmax groups), {} "
             "training samples\n",
             args->manifest, task.layout.skills.size(), task.layout.quantities.size(),
             task.layout.n_z, task.layout.groups.size(), samples);
      }
      return 0;
   });
}

} // namespace segue::cli
