// The rogues' gallery: each rogue breaks one rule; the suite must flag it with the right check
// and status, report every other check (the checker never crashes), and rogue_none (the same
// source with no rule broken) must pass everything.
#include "suite_helpers.hpp"

#include <segue/conformance/checks.hpp>

#include <string>

using namespace segue::conformance;

namespace {

struct Expectation {
   const char *rogue;
   const char *check;
   Status      status;
   const char *reason_contains;    // "" = anything
   const char *also = "";          // earlier checks that may legitimately trip too ("a,b")
   const char *hint_contains = ""; // "" = anything
   const char *hint_lacks = "";    // "" = nothing
};

const Expectation gallery[] = {
    {"segfault", "evaluate-phase-sweep", Status::crashed, "SIGSEGV"},
    {"throw", "evaluate-phase-sweep", Status::failed, "exception crossed the C ABI"},
    {"nan", "evaluate-phase-sweep", Status::failed, "is nan"},
    {"write_past_buffer", "evaluate-output-bounds", Status::failed, "wrote out[3]"},
    {"allocate", "realtime-allocation", Status::failed, "heap allocation"},
    {"wrong_abi_major", "entry-version", Status::failed, "major versions differ"},
    {"duplicate_ids", "descriptor-fields", Status::failed, "duplicate id"},
    {"hang", "evaluate-phase-sweep", Status::timeout, "did not finish", "", "bounded time",
     "allocate"},
    {"grow_memory", "evaluate-phase-sweep", Status::timeout, "memory grew", "", "allocate",
     "bounded time"},
    {"missing_dependency", "load-rtld-now", Status::failed,
     "libsegue_test_gone.so: cannot open shared object file", "linked-libraries",
     "on no loader path", "no-undefined"},
    {"modify_input", "evaluate-output-bounds", Status::failed, "modified the input"},
    {"global_state", "determinism", Status::failed, "differ"},
    {"extra_export", "exports-only-entry", Status::failed, "rogue_helper_function"},
    {"undefined_symbol", "load-rtld-now", Status::failed, "rogue_function_that_exists_nowhere"},
    {"any_factory", "query-nonexistent-factory", Status::failed, "non-NULL"},
    {"null_deinit", "entry-null-pointers", Status::failed, "segue_entry.deinit"},
    {"ignore_arguments", "evaluate-invalid-arguments", Status::failed, "out_size"},
    {"broken_reset", "reset-reproducibility", Status::failed, "after reset()"},
    {"abort_in_create", "config-example", Status::crashed, "SIGABRT", "reload"},
    {"accept_bad_config", "config-invalid", Status::failed, "accepted"},
    {"leak", "lifecycle-stress", Status::failed, "never freed"},
    {"slow", "evaluate-time", Status::warning, "p99"},
};

std::string library(const std::string &rogue) {
   return std::string(SEGUE_ROGUE_DIR) + "/librogue_" + rogue + ".so";
}

std::size_t expected_results(const Report &report) {
   std::size_t library_checks = 0, skill_checks = 0;
   for (const auto &c : all_checks())
      (c.scope == Scope::library ? library_checks : skill_checks)++;
   return library_checks + (report.skills.empty() ? 1 : skill_checks * report.skills.size());
}

} // namespace

TEST_CASE("rogue_none, the gallery's well-behaved base, passes every check", "[rogues]") {
   const Report report = test::run(library("none"));
   for (const auto &r : report.results) {
      INFO(r.check << ": " << status_name(r.status) << " -- " << r.reason);
      CHECK(r.status == Status::passed);
   }
   CHECK(report.ok());
   CHECK(report.results.size() == expected_results(report));
}

TEST_CASE("every rogue is caught by its check and never crashes the checker", "[rogues]") {
   for (const auto &e : gallery) {
      DYNAMIC_SECTION("rogue_" << e.rogue << " -> " << e.check) {
         const Report report = test::run(library(e.rogue), e.status == Status::timeout ? 1.0 : 5.0);
         const Result *r = test::find(report, e.check);
         REQUIRE(r != nullptr);
         INFO(r->check << ": " << status_name(r->status) << " -- " << r->reason);
         CHECK(r->status == e.status);
         CHECK(r->reason.find(e.reason_contains) != std::string::npos);
         INFO("hint: " << r->hint);
         CHECK(r->hint.find(e.hint_contains) != std::string::npos);
         if (*e.hint_lacks != '\0')
            CHECK(r->hint.find(e.hint_lacks) == std::string::npos);
         if (e.status != Status::warning)
            CHECK_FALSE(report.ok());
         CHECK(report.results.size() == expected_results(report));
         // Nothing else broke: every check before the culprit passed (or was not applicable).
         for (const auto &other : report.results) {
            if (other.check == e.check)
               break;
            if (std::string(",").append(e.also).append(",").find("," + other.check + ",") !=
                std::string::npos)
               continue;
            INFO("earlier check " << other.check << ": " << status_name(other.status) << " -- "
                                  << other.reason);
            CHECK((other.status == Status::passed || other.status == Status::skipped));
         }
      }
   }
}
