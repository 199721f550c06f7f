// Shared by the task commands (train, run, bench, validate, generate, demo): their options (on the
// one parser, arguments.hpp), loading the task, --verbose, and guarded() (exit codes:
// exit_codes.hpp).
#pragma once

#include <segue/task/task.hpp>

#include <fmt/format.h>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace segue::cli {

struct TaskArguments {
   std::string                  manifest;
   std::string                  model;   // --model
   std::string                  output;  // -o / --output
   std::string                  profile; // generate: --profile
   std::optional<std::uint64_t> seed;    // --seed
   bool                         json = false;
   bool                         quiet = false;
   int                          steps = 0;            // bench: --steps
   std::vector<std::string>     plugin_paths;         // --plugin-path
   std::string                  checkpoint;           // train: --checkpoint
   int                          checkpoint_every = 0; // train: --checkpoint-every (0: not given)
   std::string                  resume;               // train: --resume
   std::string                  variables; // --variables FILE: values of the manifest's /variables
};

// Parses `argv[1..]` for the options listed in `allowed` ("--model", "-o", "--seed", "--json",
// "--quiet", "--steps", "--plugin-path", "--profile", "--checkpoint", "--checkpoint-every",
// "--resume", "--variables"); prints an error and returns nullopt on a bad command line.
std::optional<TaskArguments>
parse_task_arguments(int argc, char **argv, const std::vector<std::string> &allowed);

// The task of the command line: its manifest, --plugin-path and --variables.
task::Task load_task(const TaskArguments &args);

// --verbose (a global flag, taken out by main()): what the host does, on stderr, one
// "segue: ..." line each: the plugin search path, each library loaded or refused, the files read,
// stage timings. Never with --quiet.
void set_verbose(bool on);

bool verbose();

template <typename... Args> void verbose_line(fmt::format_string<Args...> format, Args &&...args) {
   if (verbose())
      fmt::print(stderr, "segue: {}\n", fmt::format(format, std::forward<Args>(args)...));
}

// Runs `body`, turning the task layer's exceptions into one-line errors on stderr and exit codes
// (report_error, exit_codes.hpp; with --verbose, also its duration).
int guarded(const char *command, const std::function<int()> &body);

} // namespace segue::cli
