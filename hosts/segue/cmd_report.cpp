// `segue report DIR [--manifest MANIFEST] [--model MODEL] [--quiet]`
#include "commands.hpp"
#include "task_cli.hpp"

#include <segue/report/report.hpp>

#include <fmt/format.h>

#include <string>

namespace segue::cli {

int cmd_report(int argc, char **argv) {
   std::string           dir;
   report::ReportOptions options;
   bool                  quiet = false;
   for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> const char * { return i + 1 < argc ? argv[++i] : nullptr; };
      if (arg == "--manifest" || arg == "--model") {
         const char *v = value();
         if (!v) {
            fmt::print(stderr, "segue report: {} needs a file; see 'segue help report'\n", arg);
            return 2;
         }
         (arg == "--manifest" ? options.manifest : options.model) = v;
      } else if (arg == "--quiet") {
         quiet = true;
      } else if (!arg.empty() && arg[0] == '-') {
         fmt::print(stderr, "segue report: unknown option '{}'; see 'segue help report'\n", arg);
         return 2;
      } else if (dir.empty()) {
         dir = arg;
      } else {
         fmt::print(stderr, "segue report: unexpected argument '{}'; see 'segue help report'\n",
                    arg);
         return 2;
      }
   }
   if (dir.empty()) {
      fmt::print(stderr, "segue report: missing DIR (the output folder of 'segue run'); see 'segue "
                         "help report'\n");
      return 2;
   }
   return guarded("report", [&] {
      const std::string path = report::write_report(dir, options);
      if (!quiet)
         fmt::print("wrote {}\n", path);
      return 0;
   });
}

} // namespace segue::cli
