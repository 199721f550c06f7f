// `segue report DIR [--manifest MANIFEST] [--model MODEL] [--quiet]`
#include "arguments.hpp"
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/report/report.hpp>

#include <fmt/format.h>

#include <string>

namespace segue::cli {

int cmd_report(int argc, char **argv) {
   std::string           dir;
   report::ReportOptions options;
   bool                  quiet = false;
   CommandLine           line;
   line.options = {
       value_option({"--manifest"}, "--manifest needs a file", options.manifest),
       value_option({"--model"}, "--model needs a file", options.model),
       flag_option({"--quiet"}, quiet),
   };
   line.positional = [&](const std::string &arg) {
      if (!dir.empty())
         return fmt::format("unexpected argument '{}'", arg);
      dir = arg;
      return std::string();
   };
   line.unknown = [](const std::string &arg) { return fmt::format("unknown option '{}'", arg); };
   line.error = [](const std::string &text) {
      fmt::print(stderr, "segue report: {}; see 'segue help report'\n", text);
   };
   if (!parse_command_line(line, argc, argv))
      return 2;
   if (dir.empty()) {
      line.error("missing DIR (the output folder of 'segue run')");
      return 2;
   }
   return guarded("report", [&] {
      const std::string path = report::write_report(dir, options);
      if (!quiet)
         fmt::print(output(), "wrote {}\n", path);
      return 0;
   });
}

} // namespace segue::cli
