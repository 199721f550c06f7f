// The check bodies (child side). Each runs in a fresh child process, returns its Verdict or
// throws one; a crash or hang is observed by the parent (runner.cpp).
#pragma once

#include "plugin_session.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace segue::conformance::detail {

struct Context {
   std::string    library; // absolute path
   std::string    skill;   // skill checks only
   double         budget_us = 100.0;
   std::uint64_t  seed = 1;
   nlohmann::json extra; // extra fields for the parent (e.g. "abi_version")
};

// Library checks (library_checks.cpp) and skill checks (skill_checks.cpp), by check id.
// Returns false if `id` is not implemented there.
bool run_library_check(const std::string &id, Context &context, Verdict &verdict);
bool run_skill_check(const std::string &id, Context &context, Verdict &verdict);

} // namespace segue::conformance::detail
