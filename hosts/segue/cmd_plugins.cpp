// `segue plugins [--json] [--path P]...`: every skill found and every library rejected.
#include "arguments.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/host/plugin_registry.hpp>
#include <segue/task/json_reader.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <exception>
#include <string>
#include <vector>

namespace segue::cli {
namespace {

std::string dim_text(const host::ChannelInfo &c) {
   return c.dim == 0 ? std::string("config") : std::to_string(c.dim);
}

void print_text(const host::PluginRegistry &registry) {
   fmt::print(output(), "Skills ({}):\n", registry.skills().size());
   for (const auto &s : registry.skills()) {
      fmt::print(output(), "  {} {}  {}\n", s.id, s.version, s.library_path);
      for (const auto &c : s.channels)
         fmt::print(output(), "      {:<14} {:<16} dim {:<7} {}\n", c.name,
                    host::geometry_name(c.geometry), dim_text(c), host::level_name(c.level));
   }
   fmt::print(output(), "Rejected libraries ({}):\n", registry.rejected().size());
   for (const auto &r : registry.rejected())
      fmt::print(output(), "  {}\n      {}\n", r.library_path, r.reason);
   fmt::print(output(), "Searched: {}\n", fmt::join(registry.searched(), ":"));
}

} // namespace

int cmd_plugins(int argc, char **argv) {
   bool                     json = false;
   std::vector<std::string> paths;
   const auto               unexpected = [](const std::string &arg) {
      return fmt::format("unexpected argument '{}' (see 'segue help plugins')", arg);
   };
   CommandLine line;
   line.options = {
       flag_option({"--json"}, json),
       {{"--path"},
        unexpected("--path"),
        [&](const char *v) {
           paths.emplace_back(v);
           return std::string();
        }},
   };
   line.positional = unexpected;
   line.unknown = unexpected;
   line.error = [](const std::string &text) { fmt::print(stderr, "segue plugins: {}\n", text); };
   if (!parse_command_line(line, argc, argv))
      return 2;
   try {
      if (verbose()) {
         host::DiscoverOptions options;
         options.paths = paths;
         verbose_line("plugin search path: {}",
                      fmt::join(host::PluginRegistry::search_path(options), ":"));
      }
      const auto start = std::chrono::steady_clock::now();
      const auto registry = host::PluginRegistry::discover(paths);
      for (const auto &skill : registry.skills())
         verbose_line("loaded {} {} from {}", skill.id, skill.version, skill.library_path);
      for (const auto &r : registry.rejected())
         verbose_line("refused {}: {}", r.library_path, r.reason);
      verbose_line("search took {:.3f} s: {} skills, {} libraries refused",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   registry.skills().size(), registry.rejected().size());
      if (json)
         fmt::print(output(), "{}\n", task::json_text(registry.to_json(), 2));
      else
         print_text(registry);
   } catch (const std::exception &e) {
      if (broken_pipe(e))
         return 0;
      fmt::print(stderr, "segue plugins: {}\n", e.what());
      return 3;
   }
   return 0;
}

} // namespace segue::cli
