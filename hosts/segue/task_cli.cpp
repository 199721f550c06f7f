// What the task commands share (task_cli.hpp): their options on the one parser, loading the task
// with the exit code of each error, and --verbose.
#include "task_cli.hpp"
#include "process_guard.hpp"

#include "arguments.hpp"
#include "exit_codes.hpp"

#include <segue/host/plugin_registry.hpp>
#include <segue/task/config_files.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstring>
#include <exception>
#include <limits>
#include <utility>

namespace segue::cli {

namespace {

// "--seed N", "--steps N", "--checkpoint-every N": the whole text a number, and at least `min`.
template <typename Integer> bool read_integer(const char *text, Integer min, Integer &out) {
   const char *end = text + std::strlen(text);
   Integer     value = 0;
   const auto  parsed = std::from_chars(text, end, value);
   if (parsed.ec != std::errc() || parsed.ptr != end || value < min)
      return false;
   out = value;
   return true;
}

// Every option of the task commands, each named by its first spelling in the caller's `allowed`;
// each stores its value in `args`.
std::vector<Option> task_options(TaskArguments &args) {
   const auto integer = [](auto min, auto &target, const char *error) {
      return [min, &target, error](const char *v) {
         return read_integer(v, min, target) ? std::string() : std::string(error);
      };
   };
   return {
       value_option({"-o", "--output"}, "-o needs a path", args.output),
       value_option({"--model"}, "--model needs a model file", args.model),
       {{"--seed"},
        "--seed needs a non-negative integer",
        [&args](const char *v) {
           std::uint64_t seed = 0;
           if (!read_integer<std::uint64_t>(v, 0, seed))
              return std::string("--seed needs a non-negative integer");
           args.seed = seed;
           return std::string();
        }},
       {{"--steps"},
        "--steps needs a positive integer",
        [&args](const char *v) {
           // `segue bench` keeps a histogram of the step times: any count fits in memory.
           int steps = 0;
           if (!read_integer(v, 1, steps))
              return fmt::format("--steps needs a positive integer, at most {}",
                                 std::numeric_limits<int>::max());
           args.steps = steps;
           return std::string();
        }},
       {{"--plugin-path"},
        "--plugin-path needs a file or folder",
        [&args](const char *v) {
           args.plugin_paths.emplace_back(v);
           return std::string();
        }},
       value_option({"--profile"}, "--profile needs a CSV file", args.profile),
       value_option({"--checkpoint"}, "--checkpoint needs a path", args.checkpoint),
       {{"--checkpoint-every"},
        "--checkpoint-every needs a positive integer (epochs)",
        integer(1, args.checkpoint_every, "--checkpoint-every needs a positive integer (epochs)")},
       value_option({"--resume"}, "--resume needs a checkpoint file", args.resume),
       value_option({"--variables"},
                    "--variables needs a JSON file (an object: variable name -> value)",
                    args.variables),
       flag_option({"--json"}, args.json),
       flag_option({"--quiet"}, args.quiet),
   };
}

// The first argument the command requires and the command line lacks ("missing ..."), or "".
template <typename Allows>
std::string
missing_argument(const TaskArguments &args, const Allows &allows, const std::string &command) {
   if (args.manifest.empty())
      return "missing MANIFEST";
   if (allows("--model") && args.model.empty())
      return command == "run" ? "missing --model MODEL (or --manual: the manual sequence, no model)"
                              : "missing --model MODEL";
   if (allows("-o") && args.output.empty())
      return "missing -o OUTPUT";
   if (allows("--profile") && args.profile.empty())
      return "missing --profile PROFILE.csv";
   return "";
}

} // namespace

std::optional<TaskArguments>
parse_task_arguments(int argc, char **argv, const std::vector<std::string> &allowed) {
   TaskArguments     args;
   const std::string command = argv[0];
   const auto        bad = [&](const std::string &what) {
      fmt::print(stderr, "segue {}: {}; see 'segue help {}'\n", command, what, command);
   };
   const auto allows = [&](const std::string &flag) {
      return std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
   };
   CommandLine line;
   for (auto &option : task_options(args))
      if (allows(option.names.front()))
         line.options.push_back(std::move(option));
   line.positional = [&](const std::string &arg) {
      if (!args.manifest.empty())
         return fmt::format("unexpected argument '{}'", arg);
      args.manifest = arg;
      return std::string();
   };
   line.unknown = [](const std::string &arg) { return fmt::format("unknown option '{}'", arg); };
   line.error = bad;
   if (!parse_command_line(line, argc, argv))
      return std::nullopt;
   if (const std::string what = missing_argument(args, allows, command); !what.empty()) {
      bad(what);
      return std::nullopt;
   }
   return args;
}

namespace {

bool verbose_on = false;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
   return std::chrono::duration<double>(Clock::now() - start).count();
}

} // namespace

void set_verbose(bool on) {
   verbose_on = on;
}

bool verbose() {
   return verbose_on;
}

task::Task load_task(const TaskArguments &args) {
   const auto start = Clock::now();
   if (verbose_on) {
      host::DiscoverOptions options;
      options.paths = args.plugin_paths;
      verbose_line("plugin search path: {}",
                   fmt::join(host::PluginRegistry::search_path(options), ":"));
      verbose_line("reading manifest {}", args.manifest);
      if (!args.variables.empty())
         verbose_line("reading variables {}", args.variables);
   }
   auto task = task::load_task(args.manifest, args.plugin_paths,
                               args.variables.empty() ? task::Variables{}
                                                      : task::read_variables_file(args.variables),
                               args.variables);
   arm_watchdog(task::skill_call_limit(task.manifest.execution));
   if (verbose_on) {
      for (const auto &skill : task.registry->skills())
         verbose_line("loaded {} {} from {}", skill.id, skill.version, skill.library_path);
      for (const auto &r : task.registry->rejected())
         verbose_line("refused {}: {}", r.library_path, r.reason);
      const auto &m = task.manifest;
      if (m.robot_file != m.file)
         verbose_line("read robot {}", m.robot_file);
      std::vector<std::string> files;
      for (const auto &skill : m.skills)
         task::for_each_file_value(skill.config, [&](const nlohmann::json &path) {
            files.push_back(path.get<std::string>());
         });
      for (const auto &f : files)
         verbose_line("skill config names {}", f);
      if (m.training)
         for (const auto &d : m.training->demonstrations)
            verbose_line("demonstration {}", d.file);
      verbose_line("task loaded in {:.3f} s: {} skills on {} quantities, z has {} entries",
                   seconds_since(start), task.layout.skills.size(), task.layout.quantities.size(),
                   task.layout.n_z);
      if (!args.model.empty())
         verbose_line("reading model {}", args.model);
   }
   return task;
}

int guarded(const char *command, const std::function<int()> &body) {
   const auto start = Clock::now();
   try {
      const int code = body();
      verbose_line("{} finished in {:.3f} s, exit {}", command, seconds_since(start), code);
      return code;
   } catch (const std::exception &) {
      return report_error(command);
   }
}

} // namespace segue::cli
