// The exit codes of the `segue` command (hosts/segue/exit_codes.cpp): every fault of a run and
// every error a command throws maps to the code the help texts promise.
#define CATCH_CONFIG_MAIN
#include "exit_codes.hpp"

#include <segue/host/errors.hpp>
#include <segue/host/fit.hpp>
#include <segue/task/errors.hpp>

#include <catch2/catch.hpp>

#include <stdexcept>

using segue::cli::exit_code;
using segue::exec::Fault;

namespace {

template <typename E> int code_of(const char *message) {
   try {
      throw E(message);
   } catch (const std::exception &) {
      return segue::cli::report_error("test");
   }
}

} // namespace

TEST_CASE("a skill's fault exits 3, the task's own faults exit 1") {
   CHECK(exit_code(Fault::none) == 0);
   for (Fault f :
        {Fault::skill_error, Fault::skill_non_finite, Fault::skill_overrun, Fault::no_skill_left})
      CHECK(exit_code(f) == 3);
   for (Fault f : {Fault::not_prepared, Fault::bad_input, Fault::joint_limit,
                   Fault::non_finite_state, Fault::non_finite_weights, Fault::qp_failed})
      CHECK(exit_code(f) == 1);
}

TEST_CASE("bad input exits 2, a plugin's failure 3, anything else 1") {
   CHECK(code_of<segue::task::InputError>("bad manifest") == 2);
   CHECK(code_of<segue::host::ConfigError>("bad config") == 2);
   CHECK(code_of<segue::host::SkillNotFoundError>("no such skill") == 2);
   CHECK(code_of<segue::host::DemonstrationError>("bad demonstration") == 2);
   CHECK(code_of<segue::task::PluginFailure>("plugin failed") == 3);
   CHECK(code_of<segue::host::PluginError>("plugin broke the ABI") == 3);
   CHECK(code_of<std::runtime_error>("a bug") == 1);
}
