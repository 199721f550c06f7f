#include <segue/conformance/runner.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>

namespace segue::conformance {
namespace {

std::string summary(const Report &r) {
   char line[256];
   std::snprintf(line, sizeof line,
                 "%zu checks: %d passed, %d warning, %d skipped, %d failed, %d crashed, %d timeout "
                 "(%.2f s)",
                 r.results.size(), r.count(Status::passed), r.count(Status::warning),
                 r.count(Status::skipped), r.count(Status::failed), r.count(Status::crashed),
                 r.count(Status::timeout), r.seconds);
   return line;
}

} // namespace

std::string format_text(const Report &report, bool only_failed) {
   std::string out = "Library " + report.library;
   if (!report.abi_version.empty())
      out += " (ABI " + report.abi_version + ")";
   out += "\n";
   std::string current_skill;
   for (const auto &r : report.results) {
      if (only_failed && !is_failure(r.status))
         continue;
      if (r.skill != current_skill) {
         current_skill = r.skill;
         out += "Skill " + r.skill + "\n";
      }
      out += "  " + r.check + ": " + status_name(r.status);
      if (!r.reason.empty())
         out += " -- " + r.reason;
      if (r.status != Status::passed && !r.hint.empty())
         out += " (hint: " + r.hint + ")";
      out += "\n";
   }
   out += summary(report) + (report.ok() ? "" : " -- NOT CONFORMANT") + "\n";
   return out;
}

std::string format_json(const Report &report, bool only_failed) {
   nlohmann::json results = nlohmann::json::array();
   for (const auto &r : report.results) {
      if (only_failed && !is_failure(r.status))
         continue;
      results.push_back({{"check", r.check},
                         {"skill", r.skill},
                         {"status", status_name(r.status)},
                         {"reason", r.reason},
                         {"hint", r.hint},
                         {"seconds", r.seconds}});
   }
   nlohmann::json j{{"library", report.library},
                    {"abi_version", report.abi_version},
                    {"skills", report.skills},
                    {"ok", report.ok()},
                    {"seconds", report.seconds},
                    {"summary",
                     {{"passed", report.count(Status::passed)},
                      {"warning", report.count(Status::warning)},
                      {"skipped", report.count(Status::skipped)},
                      {"failed", report.count(Status::failed)},
                      {"crashed", report.count(Status::crashed)},
                      {"timeout", report.count(Status::timeout)}}},
                    {"results", results}};
   return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

} // namespace segue::conformance
