// `segue demo MANIFEST RECORDING -o DEMO.csv [--rate HZ] [--cutoff HZ] [--demonstration N]
//  [--time-column T] [--joint JOINT=COLUMN]... [--ignore A,B,...]... [--variables FILE]
//  [--plugin-path P]... [--json] [--quiet]`: a joint recording made into a demonstration
// (segue/task/recording.hpp, docs/demonstrations.md).
#include "arguments.hpp"
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/task/errors.hpp>
#include <segue/task/json_reader.hpp>
#include <segue/task/recording.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace segue::cli {

namespace {

struct DemoArguments {
   TaskArguments          task; // manifest, -o, --variables, --plugin-path, --json, --quiet
   std::string            recording;
   task::RecordingOptions options;
};

// A positive finite number, the whole text.
std::optional<double> positive_number(const char *text) {
   double     value = 0.0;
   const auto end = text + std::strlen(text);
   const auto [ptr, ec] = std::from_chars(text, end, value);
   if (ec != std::errc() || ptr != end || !std::isfinite(value) || !(value > 0.0))
      return std::nullopt;
   return value;
}

std::optional<DemoArguments> parse_demo_arguments(int argc, char **argv) {
   DemoArguments args;
   const auto    hz = [](std::optional<double> &target, const char *flag) {
      return [&target, flag](const char *v) {
         target = positive_number(v);
         return target ? std::string()
                          : fmt::format("{} needs a positive number of hertz, not '{}'", flag, v);
      };
   };
   CommandLine line;
   line.options = {
       value_option({"-o", "--output"}, "-o needs a path", args.task.output),
       {{"--rate"}, "--rate needs a number (Hz)", hz(args.options.rate, "--rate")},
       {{"--cutoff"}, "--cutoff needs a number (Hz)", hz(args.options.cutoff, "--cutoff")},
       {{"--demonstration"},
        "--demonstration needs an index",
        [&](const char *v) {
           int        n = -1;
           const auto end = v + std::strlen(v);
           const auto [ptr, ec] = std::from_chars(v, end, n);
           if (ec != std::errc() || ptr != end || n < 0)
              return fmt::format("--demonstration needs a non-negative integer, not '{}'", v);
           args.options.demonstration = n;
           return std::string();
        }},
       value_option({"--time-column"}, "--time-column needs a column name",
                    args.options.time_column),
       {{"--joint"},
        "--joint needs JOINT=COLUMN",
        [&](const char *v) {
           const std::string text = v;
           const auto        eq = text.find('=');
           if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
              return fmt::format("--joint needs JOINT=COLUMN, not '{}'", text);
           args.options.joint_columns[text.substr(0, eq)] = text.substr(eq + 1);
           return std::string();
        }},
       {{"--ignore"},
        "--ignore needs column names (A,B,...)",
        [&](const char *v) {
           std::stringstream in(v);
           for (std::string item; std::getline(in, item, ',');)
              if (!item.empty())
                 args.options.ignore.push_back(item);
           return std::string();
        }},
       value_option({"--variables"},
                    "--variables needs a JSON file (an object: variable name -> value)",
                    args.task.variables),
       {{"--plugin-path"},
        "--plugin-path needs a file or folder",
        [&](const char *v) {
           args.task.plugin_paths.emplace_back(v);
           return std::string();
        }},
       flag_option({"--json"}, args.task.json),
       flag_option({"--quiet"}, args.task.quiet),
   };
   line.positional = [&](const std::string &arg) {
      if (args.task.manifest.empty())
         args.task.manifest = arg;
      else if (args.recording.empty())
         args.recording = arg;
      else
         return fmt::format("unexpected argument '{}'", arg);
      return std::string();
   };
   line.unknown = [](const std::string &arg) { return fmt::format("unknown option '{}'", arg); };
   const auto bad = [](const std::string &what) {
      fmt::print(stderr, "segue demo: {}; see 'segue help demo'\n", what);
   };
   line.error = bad;
   if (!parse_command_line(line, argc, argv))
      return std::nullopt;
   const char *missing = args.task.manifest.empty() ? "missing MANIFEST"
                         : args.recording.empty()   ? "missing RECORDING (a joint recording CSV)"
                         : args.task.output.empty() ? "missing -o OUTPUT.csv"
                                                    : nullptr;
   if (missing != nullptr) {
      bad(missing);
      return std::nullopt;
   }
   return args;
}

// -o naming the recording itself would replace the input with the output.
void check_not_the_recording(const DemoArguments &args) {
   std::error_code ec;
   if (std::filesystem::equivalent(args.task.output, args.recording, ec) && !ec)
      throw task::InputError(fmt::format("{}: -o is the recording itself; write the "
                                         "demonstration to another file",
                                         args.task.output));
}

void print_report(const DemoArguments &args, const task::Demonstration &demo) {
   const auto &r = demo.report;
   auto       *out = output();
   fmt::print(out,
              "{}: {} rows over {:.6g} s, {:.6g} Hz (median step {:.6g} s, jitter {:.3g} s "
              "RMS, steps {:.6g} to {:.6g} s)\n",
              r.file, r.rows, r.duration, r.rate, r.median_dt, r.jitter_rms, r.min_dt, r.max_dt);
   if (r.gaps.empty()) {
      fmt::print(out, "  no gaps (no step above twice the median)\n");
   } else {
      const auto largest = std::max_element(r.gaps.begin(), r.gaps.end(),
                                            [](auto &a, auto &b) { return a.length < b.length; });
      fmt::print(out,
                 "  {} gap{} (steps above twice the median), the largest {:.6g} s at t = {:.6g} "
                 "s (line {})\n",
                 r.gaps.size(), r.gaps.size() == 1 ? "" : "s", largest->length, largest->time,
                 largest->line);
   }
   fmt::print(out, "wrote {}: {} rows at {:.6g} Hz{}{}, {} columns\n", args.task.output,
              r.output_rows, r.output_rate, r.resampled ? " (resampled)" : "",
              r.cutoff ? fmt::format(", low-pass {:g} Hz", *r.cutoff) : std::string(),
              demo.columns.size());
}

} // namespace

int cmd_demo(int argc, char **argv) {
   const auto args = parse_demo_arguments(argc, argv);
   if (!args)
      return 2;
   return guarded("demo", [&] {
      const auto task = load_task(args->task);
      verbose_line("reading recording {}", args->recording);
      const auto recording = task::read_csv(args->recording);
      const auto demo = task::demo_from_joints(task, recording, args->options);
      check_not_the_recording(*args);
      task::write_file_atomically(args->task.output, task::demonstration_csv(demo));
      for (const auto &w : demo.report.warnings)
         fmt::print(stderr, "segue demo: warning: {}: {}\n", args->recording, w);
      if (args->task.json) {
         auto j = task::report_json(demo);
         j["output"] = args->task.output;
         fmt::print(output(), "{}\n", task::json_text(j));
      } else if (!args->task.quiet) {
         print_report(*args, demo);
      }
      return 0;
   });
}

} // namespace segue::cli
