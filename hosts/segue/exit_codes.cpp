// The exit codes of the `segue` command (exit_codes.hpp): faults and exceptions to codes.
#include "exit_codes.hpp"

#include <segue/files/files.hpp>
#include <segue/host/errors.hpp>
#include <segue/host/fit.hpp>
#include <segue/task/errors.hpp>

#include <fmt/format.h>

#include <exception>
#include <new>
#include <system_error>

namespace segue::cli {

int exit_code(exec::Fault fault) noexcept {
   switch (fault) {
   case exec::Fault::none:
      return exit_ok;
   case exec::Fault::skill_error:
   case exec::Fault::skill_non_finite:
   case exec::Fault::skill_overrun:
   case exec::Fault::no_skill_left:
      return exit_plugin_failed;
   default:
      return exit_task_failed;
   }
}

int report_error(const char *command) {
   // The host's errors reach here only from `segue fit`: the task layer turns them into InputError
   // or PluginFailure (task::create_skill).
   try {
      throw;
   } catch (const task::InputError &e) {
      fmt::print(stderr, "segue {}: error: {}\n", command, e.what());
      return exit_bad_input;
   } catch (const files::FileError &e) { // a bad -o, a full disk: the SDK's file checks
      fmt::print(stderr, "segue {}: error: {}\n", command, e.what());
      return exit_bad_input;
   } catch (const host::DemonstrationError &e) {
      fmt::print(stderr, "segue {}: error: {}\n", command, e.what());
      return exit_bad_input;
   } catch (const host::ConfigError &e) {
      fmt::print(stderr, "segue {}: error: {}\n", command, e.what());
      return exit_bad_input;
   } catch (const host::SkillNotFoundError &e) {
      fmt::print(stderr, "segue {}: error: {}\n", command, e.what());
      return exit_bad_input;
   } catch (const task::PluginFailure &e) {
      fmt::print(stderr, "segue {}: plugin error: {}\n", command, e.what());
      return exit_plugin_failed;
   } catch (const host::PluginError &e) {
      fmt::print(stderr, "segue {}: plugin error: {}\n", command, e.what());
      return exit_plugin_failed;
   } catch (const std::bad_alloc &) { // an input that asks for more memory than there is
      fmt::print(stderr,
                 "segue {}: error: out of memory: the input asks for more memory than this "
                 "machine has (fewer steps, samples or skills?)\n",
                 command);
      return exit_bad_input;
   } catch (const std::exception &e) {
      // The reader of the command's output went away (`segue run --json | head -c 10`; SIGPIPE is
      // ignored, main.cpp): nothing is left to say to it.
      if (broken_pipe(e))
         return exit_ok;
      fmt::print(stderr, "segue {}: internal error: {}\n", command, e.what());
      return exit_task_failed;
   }
}

bool broken_pipe(const std::exception &e) noexcept {
   const auto *error = dynamic_cast<const std::system_error *>(&e);
   return error != nullptr && error->code() == std::errc::broken_pipe;
}

} // namespace segue::cli
