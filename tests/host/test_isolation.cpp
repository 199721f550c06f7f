// Isolated skills (host::PluginRegistry::create_isolated, segue/host/isolation.hpp): the same
// outputs as in the host's process, the same errors, and a child that ends or hangs costing only
// the skill. The crashing rogues run through the real `segue` in tests/rogue.
#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <segue/host/errors.hpp>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include <dirent.h>
#include <signal.h>
#include <unistd.h>

using segue::test::CountingScope;
using segue::test::registry;

namespace {

const char *ds_linear =
    R"({"attractor": [0.5, 0.2, 0.1], "gain": 0.5, "orientation": [1, 0, 0, 0]})";

// The pids of this process's children (from /proc/self/task/*/children).
std::vector<pid_t> children() {
   std::vector<pid_t> pids;
   FILE              *f =
       std::fopen(("/proc/self/task/" + std::to_string(::gettid()) + "/children").c_str(), "r");
   int pid = 0;
   while (f != nullptr && std::fscanf(f, "%d", &pid) == 1)
      pids.push_back(pid);
   if (f != nullptr)
      std::fclose(f);
   return pids;
}

} // namespace

TEST_CASE("an isolated skill computes what the same skill computes in the host's process") {
   auto here = registry().create("segue.ds_linear", ds_linear);
   auto there = registry().create_isolated("segue.ds_linear", ds_linear);
   CHECK(there->info().id == "segue.ds_linear");
   CHECK(there->info().library_path == here->info().library_path);
   REQUIRE(there->info().state_size() == here->info().state_size());
   REQUIRE(there->info().output_size() == here->info().output_size());
   const int           n = here->info().state_size(), m = here->info().output_size();
   std::vector<double> x(static_cast<std::size_t>(n), 0.0), a(static_cast<std::size_t>(m)),
       b(static_cast<std::size_t>(m));
   x[3] = 1.0;
   for (int i = 0; i < 200; ++i) {
      x[0] = 0.01 * i;
      REQUIRE(here->evaluate(x.data(), n, i / 199.0, 0.01 * i, 0.01, a.data(), m) == SEGUE_OK);
      REQUIRE(there->evaluate(x.data(), n, i / 199.0, 0.01 * i, 0.01, b.data(), m) == SEGUE_OK);
      REQUIRE(a == b);
   }
   CHECK(there->reset() == SEGUE_OK);
   // The host side of a call allocates nothing.
   int  failed = 0;
   long heap_calls = 0;
   {
      CountingScope counting;
      for (int i = 0; i < 100; ++i)
         failed += there->evaluate(x.data(), n, 0.5, 0.0, 0.01, b.data(), m) != SEGUE_OK;
      heap_calls = counting.count();
   }
   CHECK(failed == 0);
   CHECK(heap_calls == 0);
   // A wrong size is the host's own error, as in process.
   CHECK(there->evaluate(x.data(), n - 1, 0.5, 0.0, 0.01, b.data(), m) ==
         SEGUE_ERR_INVALID_ARGUMENT);
   CHECK(there->extension("segue.lyapunov/1") == nullptr);
}

TEST_CASE("an isolated skill's creation errors are the in-process ones") {
   CHECK_THROWS_AS(registry().create_isolated("segue.ds_linear", R"({"attractor": "x"})"),
                   segue::host::ConfigError);
   CHECK_THROWS_AS(registry().create_isolated("segue.no_such_skill", "{}"),
                   segue::host::SkillNotFoundError);
   segue::host::IsolationOptions missing;
   missing.skill_host = "/nonexistent/segue-skill-host";
   CHECK_THROWS_WITH(registry().create_isolated("segue.ds_linear", ds_linear, missing),
                     Catch::Contains("could not execute the skill host"));
   CHECK(children().empty()); // nothing left running
}

TEST_CASE("a killed skill process fails the skill's calls, and only those") {
   auto       skill = registry().create_isolated("segue.ds_linear", ds_linear);
   auto       other = registry().create_isolated("segue.ds_linear", ds_linear);
   const auto pids = children();
   REQUIRE(pids.size() == 2);
   ::kill(pids.front(), SIGKILL);
   const int           n = skill->info().state_size(), m = skill->info().output_size();
   std::vector<double> x(static_cast<std::size_t>(n), 0.0), out(static_cast<std::size_t>(m));
   x[3] = 1.0;
   const auto t0 = std::chrono::steady_clock::now();
   CHECK(skill->evaluate(x.data(), n, 0.5, 0.0, 0.01, out.data(), m) == SEGUE_ERR_INTERNAL);
   CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(500));
   CHECK_THAT(skill->last_error(), Catch::Contains("killed by SIGKILL"));
   CHECK(skill->evaluate(x.data(), n, 0.5, 0.0, 0.01, out.data(), m) != SEGUE_OK);
   CHECK(other->evaluate(x.data(), n, 0.5, 0.0, 0.01, out.data(), m) == SEGUE_OK);
   skill.reset();
   other.reset();
   CHECK(children().empty()); // both reaped
}

TEST_CASE("an isolated skill made on a thread that has ended still works") {
   std::unique_ptr<segue::host::SkillInstance> skill;
   std::thread([&] { skill = registry().create_isolated("segue.ds_linear", ds_linear); }).join();
   REQUIRE(skill != nullptr);
   const int           n = skill->info().state_size(), m = skill->info().output_size();
   std::vector<double> x(static_cast<std::size_t>(n), 0.0), out(static_cast<std::size_t>(m));
   x[3] = 1.0;
   CHECK(skill->evaluate(x.data(), n, 0.5, 0.0, 0.01, out.data(), m) == SEGUE_OK);
}
