// `segue fit PLUGIN_ID DEMO.csv... -o SKILL.json [--config JSON|FILE] [--columns A,B,..]
//  [--time-column T] [--plugin-path P]... [--json]`
#include "arguments.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "process_guard.hpp"

#include <segue/host/fit.hpp>
#include <segue/host/plugin_registry.hpp>
#include <segue/task/csv_table.hpp>
#include <segue/task/errors.hpp>
#include <segue/task/json_reader.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace segue::cli {

namespace {

struct FitArguments {
   std::string              skill_id, output, config = "{}", time_column = "t";
   std::vector<std::string> demos, columns, plugin_paths;
   bool                     json = false;
};

std::vector<std::string> split(const std::string &text) {
   std::vector<std::string> out;
   std::stringstream        in(text);
   for (std::string item; std::getline(in, item, ',');)
      if (!item.empty())
         out.push_back(item);
   return out;
}

// Inline JSON if it starts with '{', else a file to read.
std::string config_text(const std::string &value) {
   const auto first = value.find_first_not_of(" \t\r\n");
   if (first != std::string::npos && value[first] == '{')
      return value;
   struct stat st {};
   if (::stat(value.c_str(), &st) != 0)
      throw task::InputError(fmt::format("--config: '{}' is neither a JSON object nor a readable "
                                         "file",
                                         value));
   return task::read_input_file(value, "a JSON file"); // a FIFO or device is refused
}

// The time column and the value columns (in the skill's channel order) of one demonstration.
host::Demonstration read_demo(const std::string &path, const FitArguments &args, int width) {
   const task::CsvTable table = task::read_csv(path);
   int                  time = -1;
   for (int i = 0; i < int(table.columns.size()); ++i)
      if (table.columns[std::size_t(i)] == args.time_column ||
          (args.time_column == "t" && table.columns[std::size_t(i)] == "time"))
         time = i;
   if (time < 0)
      time = table.column(args.time_column); // throws with a did-you-mean
   std::vector<int> value_columns;
   if (!args.columns.empty()) {
      for (const auto &c : args.columns)
         value_columns.push_back(table.column(c));
   } else {
      for (int i = 0; i < int(table.columns.size()); ++i)
         if (i != time)
            value_columns.push_back(i);
   }
   if (int(value_columns.size()) != width)
      throw task::InputError(fmt::format(
          "{}: {} value columns, the skill's channels need {} (choose them with --columns)", path,
          value_columns.size(), width));
   host::Demonstration demo;
   for (Eigen::Index r = 0; r < table.rows.rows(); ++r) {
      demo.time.push_back(table.rows(r, time));
      for (int c : value_columns)
         demo.values.push_back(table.rows(r, c));
   }
   return demo;
}

// The command line of fit; prints the error (and returns nullopt) on a bad one.
std::optional<FitArguments> parse_fit_arguments(int argc, char **argv) {
   FitArguments args;
   CommandLine  line;
   line.options = {
       flag_option({"--json"}, args.json),
       value_option({"-o"}, "-o needs a value", args.output),
       value_option({"--output"}, "--output needs a value", args.output),
       value_option({"--config"}, "--config needs a value", args.config),
       {{"--columns"},
        "--columns needs a value",
        [&](const char *v) {
           args.columns = split(v);
           return std::string();
        }},
       value_option({"--time-column"}, "--time-column needs a value", args.time_column),
       {{"--plugin-path"},
        "--plugin-path needs a value",
        [&](const char *v) {
           args.plugin_paths.push_back(v);
           return std::string();
        }},
   };
   line.positional = [&](const std::string &arg) {
      (args.skill_id.empty() ? args.skill_id : args.demos.emplace_back()) = arg;
      return std::string();
   };
   line.unknown = [](const std::string &arg) {
      return fmt::format("unknown option '{}' (see segue help fit)", arg);
   };
   line.error = [](const std::string &text) { fmt::print(stderr, "segue fit: error: {}\n", text); };
   if (!parse_command_line(line, argc, argv))
      return std::nullopt;
   if (args.skill_id.empty() || args.demos.empty() || args.output.empty()) {
      fmt::print(stderr, "segue fit: error: usage: segue fit PLUGIN_ID DEMO.csv... -o SKILL.json "
                         "[--config JSON|FILE]\n");
      return std::nullopt;
   }
   return args;
}

// The fit quality a plugin recorded in its model ("fit_quality", docs/abi.md section 9), as one
// line: "reproduction 1.2 % of the workspace (timed 3.4 %), worst demos[2] 2.1 %, random starts
// converged 20/20".
std::string quality_line(const nlohmann::json &q) {
   const auto number = [&](const char *key) {
      return q.contains(key) && q[key].is_number() ? fmt::format("{:.3g}", q[key].get<double>())
                                                   : std::string("?");
   };
   std::string line =
       fmt::format("reproduction {} % of the workspace", number("reproduction_percent"));
   if (q.contains("timed_percent"))
      line += fmt::format(" (timed {} %)", number("timed_percent"));
   if (q.contains("worst_demo"))
      line += fmt::format(", worst demos[{}] {} %", q["worst_demo"].dump(),
                          number("worst_demo_reproduction_percent"));
   if (q.contains("random_starts"))
      line += fmt::format(", random starts converged {}/{}", q.value("random_starts_converged", 0),
                          q["random_starts"].dump());
   return line;
}

// What fit wrote: a line for people (and the fit quality, and the plugin's warnings on stderr), or
// one JSON object with --json.
void print_fitted(const FitArguments   &args,
                  std::size_t           demos,
                  std::size_t           samples,
                  const nlohmann::json &learned) {
   const nlohmann::json model = learned.value("model", nlohmann::json::object());
   const nlohmann::json quality = model.value("fit_quality", nlohmann::json());
   const nlohmann::json warnings = model.value("fit_warnings", nlohmann::json::array());
   for (const auto &w : warnings)
      if (w.is_string())
         fmt::print(stderr, "segue fit: warning: {}\n", w.get<std::string>());
   if (args.json) {
      nlohmann::ordered_json j;
      j["skill"] = args.skill_id;
      j["output"] = args.output;
      j["demonstrations"] = demos;
      j["samples"] = samples;
      j["fit_quality"] = quality;
      j["warnings"] = warnings;
      fmt::print(output(), "{}\n", task::json_text(j));
   } else {
      fmt::print(output(), "fitted {} on {} demonstration(s), {} samples -> {}\n", args.skill_id,
                 demos, samples, args.output);
      fmt::print(output(), "fit quality: {}\n",
                 quality.is_object() ? quality_line(quality)
                                     : std::string("not reported by the plugin"));
   }
}

// Fits the skill to the demonstrations and writes its learned config; throws the task layer's
// errors (reported by cmd_fit).
int fit_skill(const FitArguments &args) {
   const auto registry = host::PluginRegistry::discover(args.plugin_paths);
   const auto config = config_text(args.config);
   auto       skill = registry.create(args.skill_id, config);
   host::require_fit(*skill); // before the demonstrations are read
   std::vector<host::Demonstration> demos;
   std::size_t                      samples = 0;
   for (const auto &path : args.demos) {
      demos.push_back(read_demo(path, args, skill->info().state_size()));
      samples += demos.back().time.size();
   }
   const std::string    learned = host::fit_learned_config(registry, *skill, demos);
   const nlohmann::json learned_json = nlohmann::json::parse(learned);
   task::write_file_atomically(args.output, learned_json.dump(2) + std::string("\n"));
   print_fitted(args, demos.size(), samples, learned_json);
   return 0;
}

} // namespace

int cmd_fit(int argc, char **argv) {
   const auto args = parse_fit_arguments(argc, argv);
   if (!args)
      return 2;
   try {
      return fit_skill(*args);
   } catch (const std::exception &) {
      return report_error("fit");
   }
}

} // namespace segue::cli
