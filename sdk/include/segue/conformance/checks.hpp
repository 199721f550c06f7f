// The conformance check list: what `segue check-plugin` verifies on a skill plugin, one entry per
// check, in the order the suite runs them. Specification of each rule: docs/abi.md; the checks
// themselves: docs/conformance.md.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace segue::conformance {

// Outcome of one check (clap-validator's statuses plus TIMEOUT).
enum class Status {
   passed,  // the rule holds
   failed,  // the rule is broken
   warning, // legal but worth fixing (performance, dependencies)
   skipped, // preconditions not met (an earlier check failed, or a tool is missing)
   crashed, // the child process running the check died (signal or abnormal exit)
   timeout  // the child did not finish within the time limit and was killed
};

// "PASSED", "FAILED", ...
const char *status_name(Status status) noexcept;
// Inverse of status_name; false if `name` is unknown.
bool parse_status(std::string_view name, Status &status) noexcept;
// True for the statuses that make `segue check-plugin` exit non-zero.
constexpr bool is_failure(Status s) noexcept {
   return s == Status::failed || s == Status::crashed || s == Status::timeout;
}

// A library check runs once per plugin file; a skill check once per skill in it.
enum class Scope { library, skill };

struct CheckInfo {
   const char *id; // kebab-case, stable: scripts and docs refer to it
   Scope       scope;
   const char *description; // one line: the rule
   const char *hint;        // one line: what to do when it fails
   // Check that must have PASSED (or WARNED) for this one to run, or nullptr. A library check
   // may name only library checks; a skill check names a skill check or "load-rtld-now".
   const char *requires_check;
   // Needs the allocation counter (LD_PRELOAD shim) in the child.
   bool needs_alloc_counter;
};

// Every check, in run order.
std::span<const CheckInfo> all_checks() noexcept;
// The check `id`, or nullptr.
const CheckInfo *find_check(std::string_view id) noexcept;

// One check's verdict (for a skill check, on one skill).
struct Result {
   std::string check; // CheckInfo::id
   std::string skill; // "" for a library check
   Status      status = Status::skipped;
   std::string reason; // one line: what was found
   std::string hint;   // one line: what to do ("" when PASSED)
   double      seconds = 0.0;
};

} // namespace segue::conformance
