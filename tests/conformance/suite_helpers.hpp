// Shared by the conformance tests: run the suite on a library with the build tree's helper.
#pragma once

#include <segue/conformance/runner.hpp>

#include <catch2/catch.hpp>

#include <string>

namespace segue::conformance::test {

inline Report run(const std::string &library, double timeout = 5.0) {
   SuiteOptions options;
   options.library = library;
   options.child_executable = SEGUE_TEST_CHECK_CHILD;
   options.timeout_seconds = timeout;
   return run_suite(options);
}

inline const Result *find(const Report &report, const std::string &check) {
   for (const auto &r : report.results)
      if (r.check == check)
         return &r;
   return nullptr;
}

} // namespace segue::conformance::test
