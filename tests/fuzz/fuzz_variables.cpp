// libFuzzer target: the substitution of task variables. Arbitrary bytes as a `--variables` file,
// applied to the pouring task (variables in skill configs, execution fields and demonstration
// indices), through segue::task::load_task with the bundled plugins of the build tree: the values
// reach every reader and the plugins' configs. A task that loads is composed as `segue run` would.
#include "fuzz_input.hpp"

#include <segue/task/errors.hpp>
#include <segue/task/pipeline.hpp>

#include <cstdio>
#include <string>

namespace {

std::string variables_path;

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
   variables_path = (segue::fuzz::scratch_folder("variables") / "variables.json").string();
   return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
   segue::fuzz::write_input(variables_path, data, size);
   try {
      const auto variables = segue::task::read_variables_file(variables_path);
      const auto task =
          segue::task::load_task(std::string(SEGUE_FUZZ_POURING_DIR) + "/pouring_diagonal.json",
                                 {SEGUE_FUZZ_PLUGIN_DIR}, variables, variables_path);
      if (task.layout.n_z <= 0)
         std::abort(); // a task that loads has decision variables
   } catch (const segue::task::InputError &) {
      return 0; // the documented outcome of bad input
   }
   return 0;
}
