#include "task_cli.hpp"

#include <segue/host/plugin_registry.hpp>
#include <segue/task/errors.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstring>
#include <exception>

namespace segue::cli {

std::optional<TaskArguments>
parse_task_arguments(int argc, char **argv, const std::vector<std::string> &allowed) {
   TaskArguments args;
   const auto    allows = [&](const char *flag) {
      return std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
   };
   const auto bad = [&](const std::string &what) -> std::optional<TaskArguments> {
      fmt::print(stderr, "segue {}: {}; see 'segue help {}'\n", argv[0], what, argv[0]);
      return std::nullopt;
   };
   for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> const char * { return i + 1 < argc ? argv[++i] : nullptr; };
      if ((arg == "-o" || arg == "--output") && allows("-o")) {
         const char *v = value();
         if (!v)
            return bad("-o needs a path");
         args.output = v;
      } else if (arg == "--model" && allows("--model")) {
         const char *v = value();
         if (!v)
            return bad("--model needs a model file");
         args.model = v;
      } else if (arg == "--seed" && allows("--seed")) {
         const char   *v = value();
         std::uint64_t seed = 0;
         if (!v || std::from_chars(v, v + std::strlen(v), seed).ec != std::errc() ||
             std::from_chars(v, v + std::strlen(v), seed).ptr != v + std::strlen(v))
            return bad("--seed needs a non-negative integer");
         args.seed = seed;
      } else if (arg == "--steps" && allows("--steps")) {
         const char *v = value();
         int         steps = 0;
         const auto  parsed =
             v ? std::from_chars(v, v + std::strlen(v), steps) : std::from_chars_result{};
         if (!v || parsed.ec != std::errc() || parsed.ptr != v + std::strlen(v) || steps < 1)
            return bad("--steps needs a positive integer");
         args.steps = steps;
      } else if (arg == "--plugin-path" && allows("--plugin-path")) {
         const char *v = value();
         if (!v)
            return bad("--plugin-path needs a file or folder");
         args.plugin_paths.emplace_back(v);
      } else if (arg == "--profile" && allows("--profile")) {
         const char *v = value();
         if (!v)
            return bad("--profile needs a CSV file");
         args.profile = v;
      } else if (arg == "--checkpoint" && allows("--checkpoint")) {
         const char *v = value();
         if (!v)
            return bad("--checkpoint needs a path");
         args.checkpoint = v;
      } else if (arg == "--checkpoint-every" && allows("--checkpoint-every")) {
         const char *v = value();
         int         every = 0;
         const auto  parsed =
             v ? std::from_chars(v, v + std::strlen(v), every) : std::from_chars_result{};
         if (!v || parsed.ec != std::errc() || parsed.ptr != v + std::strlen(v) || every < 1)
            return bad("--checkpoint-every needs a positive integer (epochs)");
         args.checkpoint_every = every;
      } else if (arg == "--resume" && allows("--resume")) {
         const char *v = value();
         if (!v)
            return bad("--resume needs a checkpoint file");
         args.resume = v;
      } else if (arg == "--variables" && allows("--variables")) {
         const char *v = value();
         if (!v)
            return bad("--variables needs a JSON file (an object: variable name -> value)");
         args.variables = v;
      } else if (arg == "--json" && allows("--json")) {
         args.json = true;
      } else if (arg == "--quiet" && allows("--quiet")) {
         args.quiet = true;
      } else if (!arg.empty() && arg[0] == '-') {
         return bad(fmt::format("unknown option '{}'", arg));
      } else if (args.manifest.empty()) {
         args.manifest = arg;
      } else {
         return bad(fmt::format("unexpected argument '{}'", arg));
      }
   }
   if (args.manifest.empty())
      return bad("missing MANIFEST");
   if (allows("--model") && args.model.empty())
      return bad("missing --model MODEL");
   if (allows("-o") && args.output.empty())
      return bad("missing -o OUTPUT");
   if (allows("--profile") && args.profile.empty())
      return bad("missing --profile PROFILE.csv");
   return args;
}

namespace {

bool verbose_on = false;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
   return std::chrono::duration<double>(Clock::now() - start).count();
}

// The files a plugin config names (keys ending in "_file", resolved by the manifest reader).
void config_files(const nlohmann::json &config, std::vector<std::string> &out) {
   if (config.is_object()) {
      for (auto it = config.begin(); it != config.end(); ++it)
         if (it->is_string() && it.key().size() > 5 && it.key().ends_with("_file"))
            out.push_back(it->get<std::string>());
         else
            config_files(*it, out);
   } else if (config.is_array()) {
      for (const auto &v : config)
         config_files(v, out);
   }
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
                                                      : task::read_variables_file(args.variables));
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
         config_files(skill.config, files);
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
   } catch (const task::InputError &e) {
      fmt::print(stderr, "segue {}: error: {}\n", command, e.what());
      return 2;
   } catch (const task::PluginFailure &e) {
      fmt::print(stderr, "segue {}: plugin error: {}\n", command, e.what());
      return 3;
   } catch (const std::exception &e) {
      fmt::print(stderr, "segue {}: internal error: {}\n", command, e.what());
      return 1;
   }
}

} // namespace segue::cli
