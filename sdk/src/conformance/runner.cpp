// Parent side of the suite: one child process per check, with a time limit.
#include <segue/conformance/runner.hpp>
#include <segue/host/child_process.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

namespace segue::conformance {
namespace {

namespace fs = std::filesystem;
using host::ChildOutcome;
using host::signal_text;

Result
to_result(const CheckInfo &check, const std::string &skill, const ChildOutcome &o, double timeout) {
   Result r;
   r.check = check.id;
   r.skill = skill;
   r.seconds = o.seconds;
   r.hint = check.hint;
   const std::string output = o.last_output.empty() ? "" : "; last output: " + o.last_output;
   if (o.timed_out) {
      r.status = Status::timeout;
      r.reason = "did not finish within " + std::to_string(static_cast<int>(timeout)) +
                 " s and was killed";
      if (o.memory_grew()) {
         r.reason += fmt::format(" while its memory grew ({:.0f} MiB at most, {:.0f} MiB more in "
                                 "the second half: an allocation without bound?)",
                                 static_cast<double>(o.peak_rss_bytes) / (1 << 20),
                                 static_cast<double>(o.late_growth_bytes) / (1 << 20));
         r.hint = "allocate in create() with a bounded size, never per call; run it under "
                  "`ulimit -v` to make it fail fast";
      } else if (check.scope == Scope::library) {
         r.reason += " (an endless loop or a wait in a static constructor, init() or deinit()?)";
         r.hint = "static constructors, init() and deinit() must return at once: defer work to "
                  "create()";
      } else {
         r.reason += " (an endless loop or a deadlock in the plugin?)";
         r.hint = "every call must run in bounded time; never block on a lock or I/O";
      }
      r.reason += output;
      return r;
   }
   const bool have_verdict = o.verdict.is_object() && o.verdict.contains("status");
   if (have_verdict) {
      parse_status(o.verdict.value("status", "FAILED"), r.status);
      r.reason = o.verdict.value("reason", "");
      if (auto h = o.verdict.value("hint", ""); !h.empty())
         r.hint = h;
   }
   if (o.signal != 0) {
      r.status = Status::crashed;
      r.reason = (have_verdict ? "after the check finished (" + r.reason + "), " : std::string()) +
                 "the child was killed by " + signal_text(o.signal) + output;
      if (o.signal == SIGABRT && o.last_output.find("terminate called") != std::string::npos)
         r.hint = "an exception escaped into a noexcept frame: catch everything at the boundary";
      else
         r.hint = "debug it: gdb --args segue-check-child --library LIB --check " + r.check +
                  (skill.empty() ? "" : " --skill " + skill);
      return r;
   }
   if (!have_verdict) {
      r.status = Status::crashed;
      r.reason = o.exit_code == 127
                     ? std::string("could not execute the checker child")
                     : "the child exited with status " + std::to_string(o.exit_code) +
                           " without a verdict (the plugin called exit()?)" + output;
      return r;
   }
   if (r.status == Status::passed)
      r.hint.clear();
   return r;
}

bool good(Status s) {
   return s == Status::passed || s == Status::warning;
}

} // namespace

bool Report::ok() const noexcept {
   return std::none_of(results.begin(), results.end(),
                       [](const Result &r) { return is_failure(r.status); });
}

int Report::count(Status status) const noexcept {
   return static_cast<int>(std::count_if(results.begin(), results.end(),
                                         [&](const Result &r) { return r.status == status; }));
}

std::string find_check_child() {
   std::error_code ec;
   if (const char *env = std::getenv("SEGUE_CHECK_CHILD"); env != nullptr && *env != '\0')
      return fs::is_regular_file(env, ec) ? fs::absolute(env).string() : "";
   std::vector<fs::path> candidates;
   const fs::path        self = fs::read_symlink("/proc/self/exe", ec);
   if (!ec) {
      candidates.push_back(self.parent_path() / ".." / SEGUE_CONFORMANCE_INSTALL_LIBEXECDIR /
                           "segue" / "segue-check-child");
      candidates.push_back(self.parent_path() / "segue-check-child");
   }
   candidates.emplace_back(SEGUE_CHECK_CHILD_BUILD_PATH);
   for (const auto &c : candidates)
      if (fs::is_regular_file(c, ec))
         return fs::weakly_canonical(c, ec).string();
   return "";
}

std::string find_alloc_counter(const std::string &child_executable) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
   (void)child_executable;
   return ""; // the sanitizer runtime must come first and owns malloc
#else
   std::error_code ec;
   if (const char *env = std::getenv("SEGUE_ALLOC_COUNTER"); env != nullptr)
      return (*env != '\0' && fs::is_regular_file(env, ec)) ? fs::absolute(env).string() : "";
   if (child_executable.empty())
      return "";
   const fs::path c = fs::path(child_executable).parent_path() / "libsegue_alloc_counter.so";
   return fs::is_regular_file(c, ec) ? c.string() : "";
#endif
}

Report run_suite(const SuiteOptions &options) {
   const auto t0 = std::chrono::steady_clock::now();
   Report     report;
   {
      std::error_code ec;
      if (!fs::exists(options.library, ec))
         throw std::runtime_error(options.library + ": no such file");
      if (!fs::is_regular_file(options.library, ec))
         throw std::runtime_error(options.library + ": not a regular file");
      report.library = fs::absolute(options.library).lexically_normal().string();
   }
   const std::string exe =
       options.child_executable.empty() ? find_check_child() : options.child_executable;
   if (exe.empty())
      throw std::runtime_error("cannot find the helper segue-check-child (install it with the SDK, "
                               "or set SEGUE_CHECK_CHILD to its path)");
   const std::string counter =
       options.alloc_counter.empty() ? find_alloc_counter(exe) : options.alloc_counter;

   // A fuzzed config may ask for a lot of memory: the children run under 4 GiB of address space.
   auto limits = [&](const std::string &preload) {
      return host::ChildLimits{options.timeout_seconds, preload, 4ul << 30};
   };
   auto child_args = [&](const std::string &check, const std::string &skill) {
      std::vector<std::string> a = {exe,
                                    "--library",
                                    report.library,
                                    "--result-fd",
                                    "3",
                                    "--seed",
                                    std::to_string(options.seed),
                                    "--budget-us",
                                    std::to_string(options.evaluate_budget_us)};
      if (check.empty())
         a.push_back("--enumerate");
      else
         a.insert(a.end(), {"--check", check});
      if (!skill.empty())
         a.insert(a.end(), {"--skill", skill});
      if (!options.config.empty())
         a.insert(a.end(), {"--config", options.config});
      return a;
   };

   // Enumerate first (in a child too: init may crash), so a bad --skill fails before the run.
   std::string  enumerate_error;
   ChildOutcome listing = run_child(child_args("", ""), limits(""));
   if (listing.verdict.is_object() && listing.verdict.contains("skills")) {
      std::set<std::string> seen;
      for (const auto &id : listing.verdict["skills"])
         if (id.is_string() && seen.insert(id.get<std::string>()).second)
            report.skills.push_back(id.get<std::string>());
   } else if (listing.verdict.is_object() && listing.verdict.contains("error"))
      enumerate_error = listing.verdict["error"].get<std::string>();
   else
      enumerate_error = listing.timed_out ? std::string("timed out")
                        : listing.signal  ? "killed by " + signal_text(listing.signal)
                                          : std::string("no answer");
   if (!options.skill.empty()) {
      if (std::find(report.skills.begin(), report.skills.end(), options.skill) ==
              report.skills.end() &&
          enumerate_error.empty()) {
         std::string list;
         for (const auto &s : report.skills)
            list += (list.empty() ? "" : ", ") + s;
         throw std::runtime_error("no skill '" + options.skill + "' in " + report.library +
                                  " (skills: " + list + ")");
      }
      report.skills = {options.skill};
   }

   std::map<std::pair<std::string, std::string>, Status> done; // (check, skill) -> status
   auto run_one = [&](const CheckInfo &check, const std::string &skill) {
      Result r;
      r.check = check.id;
      r.skill = skill;
      r.hint = check.hint;
      if (check.requires_check != nullptr) {
         auto it = done.find({check.requires_check, skill});
         if (it == done.end())
            it = done.find({check.requires_check, ""});
         if (it == done.end() || !good(it->second)) {
            r.status = Status::skipped;
            r.reason = std::string("requires ") + check.requires_check + ", which " +
                       (it == done.end() ? std::string("did not run")
                                         : std::string("is ") + status_name(it->second));
            r.hint.clear();
            done[{check.id, skill}] = r.status;
            report.results.push_back(r);
            return;
         }
      }
      const std::string  preload = check.needs_alloc_counter ? counter : "";
      const ChildOutcome o = run_child(child_args(check.id, skill), limits(preload));
      r = to_result(check, skill, o, options.timeout_seconds);
      if (o.verdict.is_object() && o.verdict.contains("extra") &&
          o.verdict["extra"].contains("abi_version"))
         report.abi_version = o.verdict["extra"]["abi_version"].get<std::string>();
      if (check.needs_alloc_counter && counter.empty() && r.status == Status::skipped)
         r.reason += " (no libsegue_alloc_counter.so found)";
      done[{check.id, skill}] = r.status;
      report.results.push_back(std::move(r));
   };

   for (const auto &check : all_checks())
      if (check.scope == Scope::library)
         run_one(check, "");
   if (report.skills.empty()) {
      Result r;
      r.check = "config-example";
      r.status = Status::skipped;
      r.reason = "no skill checks: the skills could not be enumerated" +
                 (enumerate_error.empty() ? std::string() : " (" + enumerate_error + ")");
      report.results.push_back(r);
   }
   for (const auto &skill : report.skills)
      for (const auto &check : all_checks())
         if (check.scope == Scope::skill)
            run_one(check, skill);

   report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
   return report;
}

} // namespace segue::conformance
