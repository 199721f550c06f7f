// Runs the conformance suite on one plugin library: every check in its own child process (the
// helper program segue-check-child, see child.hpp) under a time limit, so a plugin that crashes,
// hangs or aborts costs one check, never the checker.
#pragma once

#include <segue/conformance/checks.hpp>

#include <string>
#include <vector>

namespace segue::conformance {

struct SuiteOptions {
   std::string library;          // path of the plugin library (made absolute)
   std::string skill;            // only this skill's checks ("" = every skill)
   std::string config;           // use this config instead of the schemas' examples ("" = not)
   std::string child_executable; // segue-check-child ("" = find_check_child())
   // LD_PRELOAD shim that counts allocations (libsegue_alloc_counter.so); "" = look it up with
   // find_alloc_counter(); if none is found the allocation checks are SKIPPED.
   std::string alloc_counter;
   double      timeout_seconds = 5.0;      // per check
   double      evaluate_budget_us = 100.0; // evaluate-time: p99 above this is a WARNING
   unsigned    seed = 1;                   // for every random input
};

struct Report {
   std::string              library;     // absolute path
   std::string              abi_version; // the plugin's, "1.0.0", or "" if unknown
   std::vector<std::string> skills;      // the skills checked
   std::vector<Result>      results;     // in run order
   double                   seconds = 0.0;

   // No check FAILED, CRASHED or TIMED OUT.
   bool ok() const noexcept;
   int  count(Status status) const noexcept;
};

// Runs the suite. Throws std::runtime_error for bad input (no such file, unknown skill) and when
// no child helper can be found.
Report run_suite(const SuiteOptions &options);

// segue-check-child: named by SEGUE_CHECK_CHILD, else <dir of this program>/../libexec/segue/,
// else the build tree's; "" if none exists.
std::string find_check_child();
// The allocation counter shim: named by SEGUE_ALLOC_COUNTER (empty = disabled), else next to
// `child_executable`; "" if none, and always "" in a sanitizer build (ASan owns malloc).
std::string find_alloc_counter(const std::string &child_executable);

// Human-readable report: `Library <path>`, then `  <check-id>: STATUS -- reason (hint: ...)`
// lines grouped by skill, then a summary line.
std::string format_text(const Report &report, bool only_failed);
// One JSON object (schema in docs/conformance.md).
std::string format_json(const Report &report, bool only_failed);

} // namespace segue::conformance
