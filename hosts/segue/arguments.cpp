// The command-line parser of the `segue` commands (arguments.hpp).
#include "arguments.hpp"

#include <segue/task/json_reader.hpp>

#include <fmt/format.h>

#include <algorithm>

namespace segue::cli {

bool parse_command_line(const CommandLine &line, int argc, char **argv) {
   for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto  option = std::find_if(line.options.begin(), line.options.end(), [&](auto &o) {
         return std::find(o.names.begin(), o.names.end(), arg) != o.names.end();
      });
      std::string problem;
      if (option != line.options.end()) {
         const bool flag = option->missing.empty();
         if (!flag && i + 1 >= argc)
            problem = option->missing;
         else
            problem = option->take(flag ? nullptr : argv[++i]);
      } else if (!arg.empty() && arg[0] == '-') {
         problem = line.unknown(arg);
         std::vector<std::string> names;
         for (const auto &o : line.options)
            names.insert(names.end(), o.names.begin(), o.names.end());
         if (const auto hint = task::closest_match(arg, names);
             !problem.empty() && arg.size() > 2 && !hint.empty())
            problem += fmt::format(" (did you mean '{}'?)", hint);
      } else {
         problem = line.positional(arg);
      }
      if (!problem.empty()) {
         line.error(problem);
         return false;
      }
   }
   return true;
}

Option value_option(std::vector<std::string> names, std::string missing, std::string &target) {
   return {std::move(names), std::move(missing), [&target](const char *value) {
              target = value;
              return std::string();
           }};
}

Option flag_option(std::vector<std::string> names, bool &target) {
   return {std::move(names), "", [&target](const char *) {
              target = true;
              return std::string();
           }};
}

} // namespace segue::cli
