// What a run writes: trajectory.csv (one row per step) and metrics.json (status, exclusions and
// check values), committed as one folder (files::OutputFolder: never a mix of two runs, never
// half).
#include "segue/task/running.hpp"

#include "segue/files/files.hpp"
#include "segue/task/csv_table.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace segue::task {
namespace fs = std::filesystem;
nlohmann::ordered_json metrics_json(const Task &task, const RunOutcome &outcome) {
   nlohmann::ordered_json j;
   const auto            &status = outcome.trajectory.status;
   j["task"] = task.manifest.name;
   j["manifest"] =
       fs::absolute(task.manifest.file).lexically_normal().string(); // for `segue report DIR`
   if (!task.manifest.variables.empty())
      for (const auto &[name, value] : task.manifest.variables)
         j["variables"][name] = nlohmann::ordered_json::parse(value.dump());
   j["mode"] = outcome.mode;
   j["steps"] = outcome.trajectory.completed;
   j["planned_steps"] = task.manifest.execution.steps + task.manifest.execution.extra_steps;
   j["status"] = {
       {"ok", status.ok()},
       {"fault", exec::to_string(status.fault)},
       {"step", status.step},
       {"skill", status.skill >= 0
                     ? nlohmann::ordered_json(task.layout.skills[std::size_t(status.skill)].name)
                     : nlohmann::ordered_json()},
       {"message", outcome.trajectory.message}};
   nlohmann::ordered_json excluded = nlohmann::ordered_json::array();
   for (const auto &e : outcome.trajectory.exclusions)
      excluded.push_back({{"skill", task.layout.skills[std::size_t(e.skill)].name},
                          {"step", e.step},
                          {"fault", exec::to_string(e.fault)},
                          {"message", std::string(e.message.data())}});
   j["excluded"] = excluded;
   nlohmann::ordered_json checks = nlohmann::ordered_json::object();
   for (const auto &c : outcome.checks) {
      checks[c.name] = {
          {"value",
           std::isfinite(c.value) ? nlohmann::ordered_json(c.value) : nlohmann::ordered_json()},
          {"bound", c.bound ? nlohmann::ordered_json(*c.bound) : nlohmann::ordered_json()},
          {"pass", c.pass}};
      if (c.min_bound) // a lower bound too (tilt_duration, ...): only then, so older readers
         checks[c.name]["min"] = *c.min_bound; // of metrics.json see what they know
      if (!c.skipped.empty()) // the same: only for a check that does not apply to this run
         checks[c.name]["skipped"] = c.skipped;
   }
   j["checks"] = checks;
   return j;
}

namespace {

std::string csv_number(double v) {
   return fmt::format("{:.17g}", v);
}

} // namespace

// trajectory.csv: per step the phase, time, joints, every quantity's coordinates and skill weights.
std::string trajectory_csv(const Task &task, const RunOutcome &outcome) {
   const auto        &layout = task.layout;
   const auto        &traj = outcome.trajectory;
   const auto        &record = outcome.record;
   std::ostringstream csv;
   csv << "step,phase,time";
   for (const auto &name : task.robot->joint_names())
      csv << ",q_" << name;
   for (std::size_t qi = 0; qi < layout.quantities.size(); ++qi)
      for (int i = 0; i < layout.quantities[qi].dim; ++i)
         csv << ',' << layout.quantities[qi].name << '[' << i << ']';
   for (const auto &s : layout.skills)
      csv << ",w_" << s.name;
   csv << '\n';
   for (int t = 0; t < record.steps(); ++t) {
      csv << t << ',' << csv_number(record.phase[t]) << ',' << csv_number(traj.time[t]);
      for (long j = 0; j < record.q.cols(); ++j)
         csv << ',' << csv_number(record.q(t, j));
      for (const auto &values : record.quantities)
         for (long i = 0; i < values.cols(); ++i)
            csv << ',' << csv_number(values(t, i));
      for (long k = 0; k < record.skill_weights.cols(); ++k)
         csv << ',' << csv_number(record.skill_weights(t, k));
      csv << '\n';
   }
   return csv.str();
}

std::uint64_t predicted_run_bytes(const Task &task) {
   const auto   &layout = task.layout;
   std::uint64_t columns =
       3 + std::uint64_t(task.robot->joint_names().size()) + layout.skills.size();
   for (const auto &q : layout.quantities)
      columns += std::uint64_t(q.dim);
   const auto rows = std::uint64_t(task.manifest.execution.steps) +
                     std::uint64_t(task.manifest.execution.extra_steps) + 2;
   // A number is at most 24 characters ("-1.2345678901234567e-308") and its comma; metrics.json and
   // a report are far below 1 MiB.
   return rows * columns * 25 + (std::uint64_t(1) << 20);
}

void write_run(const std::string &dir, const Task &task, const RunOutcome &outcome) {
   try {
      files::OutputFolder folder(dir, run_folder_files);
      folder.write("trajectory.csv", trajectory_csv(task, outcome));
      folder.write("metrics.json", json_text(metrics_json(task, outcome), 1) + "\n");
      folder.commit();
   } catch (const files::FileError &e) {
      throw InputError(e.what());
   }
}

} // namespace segue::task
