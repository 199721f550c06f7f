// `segue check-plugin LIB [--json] [--only-failed] [--skill ID] [--timeout S] [--budget-us X]
// [--seed N]`: the conformance suite (docs/conformance.md). Exit 0 if conformant, 1 if a check
// FAILED, CRASHED or TIMED OUT, 2 on bad input.
#include "commands.hpp"

#include <segue/conformance/runner.hpp>

#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

namespace segue::cli {

int cmd_check_plugin(int argc, char **argv) {
   conformance::SuiteOptions options;
   bool                      json = false, only_failed = false;
   for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      auto                   next = [&](const char *what) -> const char                   *{
         if (i + 1 >= argc) {
            fmt::print(stderr, "segue check-plugin: {} needs {}\n", a, what);
            std::exit(2);
         }
         return argv[++i];
      };
      auto number = [&](const char *what) {
         const char  *text = next(what);
         char        *end = nullptr;
         const double v = std::strtod(text, &end);
         if (end == text || *end != '\0' || !(v > 0)) {
            fmt::print(stderr, "segue check-plugin: {} expects a positive number, got '{}'\n", a,
                       text);
            std::exit(2);
         }
         return v;
      };
      if (a == "--json")
         json = true;
      else if (a == "--only-failed")
         only_failed = true;
      else if (a == "--skill")
         options.skill = next("a skill id");
      else if (a == "--config")
         options.config = next("a JSON object");
      else if (a == "--timeout")
         options.timeout_seconds = number("seconds");
      else if (a == "--budget-us")
         options.evaluate_budget_us = number("microseconds");
      else if (a == "--seed")
         options.seed = static_cast<unsigned>(number("a seed"));
      else if (!a.empty() && a[0] == '-') {
         fmt::print(stderr,
                    "segue check-plugin: unknown option '{}'; see 'segue help check-plugin'\n", a);
         return 2;
      } else if (options.library.empty())
         options.library = std::string(a);
      else {
         fmt::print(stderr, "segue check-plugin: one library at a time (got '{}' and '{}')\n",
                    options.library, a);
         return 2;
      }
   }
   if (options.library.empty()) {
      fmt::print(stderr, "segue check-plugin: missing LIB; usage: segue check-plugin LIB [--json] "
                         "[--only-failed] [--skill ID]\n");
      return 2;
   }
   try {
      const conformance::Report report = conformance::run_suite(options);
      fmt::print("{}", json ? conformance::format_json(report, only_failed)
                            : conformance::format_text(report, only_failed));
      return report.ok() ? 0 : 1;
   } catch (const std::exception &e) {
      fmt::print(stderr, "segue check-plugin: {}\n", e.what());
      return 2;
   }
}

} // namespace segue::cli
