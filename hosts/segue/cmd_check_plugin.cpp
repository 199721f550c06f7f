// `segue check-plugin LIB [--json] [--only-failed] [--skill ID] [--timeout S] [--budget-us X]
// [--seed N]`: the conformance suite (docs/conformance.md). Exit 0 if conformant, 1 if a check
// FAILED, CRASHED or TIMED OUT, 2 on bad input.
#include "arguments.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "process_guard.hpp"

#include <segue/conformance/runner.hpp>

#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <string>
#include <type_traits>

namespace segue::cli {

int cmd_check_plugin(int argc, char **argv) {
   conformance::SuiteOptions options;
   bool                      json = false, only_failed = false;
   // A positive number (seconds, microseconds, a seed) into `target`.
   const auto number = [](const char *option, auto &target) {
      return [option, &target](const char *text) {
         char        *end = nullptr;
         const double v = std::strtod(text, &end);
         if (end == text || *end != '\0' || !(v > 0))
            return fmt::format("{} expects a positive number, got '{}'", option, text);
         target = static_cast<std::remove_reference_t<decltype(target)>>(v);
         return std::string();
      };
   };
   CommandLine line;
   line.options = {
       flag_option({"--json"}, json),
       flag_option({"--only-failed"}, only_failed),
       value_option({"--skill"}, "--skill needs a skill id", options.skill),
       value_option({"--config"}, "--config needs a JSON object", options.config),
       {{"--timeout"}, "--timeout needs seconds", number("--timeout", options.timeout_seconds)},
       {{"--budget-us"},
        "--budget-us needs microseconds",
        number("--budget-us", options.evaluate_budget_us)},
       {{"--seed"}, "--seed needs a seed", number("--seed", options.seed)},
   };
   line.positional = [&](const std::string &arg) {
      if (!options.library.empty())
         return fmt::format("one library at a time (got '{}' and '{}')", options.library, arg);
      options.library = arg;
      return std::string();
   };
   line.unknown = [](const std::string &arg) {
      return fmt::format("unknown option '{}'; see 'segue help check-plugin'", arg);
   };
   line.error = [](const std::string &text) {
      fmt::print(stderr, "segue check-plugin: {}\n", text);
   };
   if (!parse_command_line(line, argc, argv))
      return 2;
   if (options.library.empty()) {
      line.error(
          "missing LIB; usage: segue check-plugin LIB [--json] [--only-failed] [--skill ID]");
      return 2;
   }
   try {
      const conformance::Report report = conformance::run_suite(options);
      fmt::print(output(), "{}",
                 json ? conformance::format_json(report, only_failed)
                      : conformance::format_text(report, only_failed));
      return report.ok() ? 0 : 1;
   } catch (const std::exception &e) {
      if (broken_pipe(e))
         return 0;
      fmt::print(stderr, "segue check-plugin: {}\n", e.what());
      return 2;
   }
}

} // namespace segue::cli
