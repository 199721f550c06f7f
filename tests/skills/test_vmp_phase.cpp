// segue.vmp's state phase (config "phase": "state", issue 19 item 5): the skill's phase is the
// measured point projected onto its path, monotone and rate-limited; it waits for a held hand,
// catches up with a hand pushed ahead, passes over a stretch where the path stands still, and
// starts afresh on reset. The default ("task") stays the point at the host's phase.
#include "skill_metrics.hpp"

#include <catch2/catch.hpp>

#include <numbers>

using namespace segue::skills_test;

namespace {

// A straight path y(s) = s * (10, 0) (linear elementary, no shape), duration 1 s: at dt = 0.01 the
// nominal step is 0.01 of phase (0.1 m), the rate limit 2 allows 0.02 (0.2 m) per call.
std::unique_ptr<segue::host::SkillInstance> line(const std::string &extra = "") {
   return registry().create("segue.vmp", R"({"dim": 2, "start": [0, 0], "goal": [10, 0],
      "elementary": "linear", "duration": 1.0, "phase": "state")" +
                                             extra + "}");
}

// The skill's output x (m) for the hand at `hand`, the host's phase `s` (ignored by the state
// phase).
double step(segue::host::SkillInstance &s, std::vector<double> hand, double phase = 0.5) {
   return eval(s, hand, phase, 0.0, 0.01)[0];
}

} // namespace

TEST_CASE("vmp state phase: waits for a held hand, off the path too", "[vmp][state_phase]") {
   auto s = line();
   // Hand held at x = 3 (phase 0.3), 0.5 m beside the path: the phase climbs at the rate limit
   // (0.2 m per call), stops at 0.3, and the output is one nominal step ahead, y(0.31).
   std::vector<double> out;
   for (int i = 0; i < 100; ++i)
      out.push_back(step(*s, {3.0, 0.5}, i / 99.0));
   for (std::size_t i = 1; i < out.size(); ++i)
      CHECK(out[i] - out[i - 1] <= 0.2 + 1e-9);
   CHECK(out[0] == Approx(0.3).margin(1e-9)); // y(0.02 + 0.01)
   for (std::size_t i = 20; i < out.size(); ++i)
      CHECK(out[i] == out.back()); // stopped: not a creep
   CHECK(out.back() == Approx(3.1).margin(1e-6));
   // The hand moved back: the phase does not go back (monotone).
   for (int i = 0; i < 20; ++i)
      CHECK(step(*s, {1.0, 0.0}) == out.back());
}

TEST_CASE("vmp state phase: catches up with a hand pushed ahead, at the rate limit",
          "[vmp][state_phase]") {
   for (const double limit : {2.0, 5.0}) {
      INFO("phase_rate_limit " << limit);
      auto         s = line(limit == 2.0 ? "" : R"(, "phase_rate_limit": 5.0)");
      const double max_step = limit * 0.01 * 10.0; // m per call
      for (int i = 0; i < 40; ++i)
         (void)step(*s, {3.0, 0.0});
      double previous = step(*s, {3.0, 0.0});
      CHECK(previous == Approx(3.1).margin(1e-6));
      // Pushed to x = 8: the phase advances by the limit per call until it is there, then waits.
      int below = 0;
      for (int i = 0; i < 40; ++i) {
         const double now = step(*s, {8.0, 0.0});
         CHECK(now - previous <= max_step + 1e-9);
         CHECK(now >= previous);
         below += now < 8.1 - 1e-6;
         previous = now;
      }
      CHECK(previous == Approx(8.1).margin(1e-6));
      CHECK(below == int(std::lround((8.0 - 3.0) / max_step)) - 1);
      // reset: back to the start of the path.
      s->reset();
      CHECK(step(*s, {8.0, 0.0}) == Approx(max_step + 0.1).margin(1e-9));
   }
}

TEST_CASE("vmp state phase: follows the hand along the path; task phase ignores it",
          "[vmp][state_phase]") {
   auto s = line();
   for (int i = 1; i <= 50; ++i) { // the hand walks at 1.5x the nominal speed (0.15 m per call)
      const double x = 0.15 * i;
      CHECK(step(*s, {x, 0.1}) == Approx(x + 0.1).margin(1e-6));
   }
   // The default, "task": the point at the host's phase, whatever the hand.
   auto task = registry().create("segue.vmp", R"({"dim": 2, "start": [0, 0], "goal": [10, 0],
      "elementary": "linear", "duration": 1.0})");
   CHECK(step(*task, {8.0, 0.0}, 0.25) == Approx(2.5).margin(1e-12));
   CHECK(step(*task, {1.0, 0.0}, 0.75) == Approx(7.5).margin(1e-12));
}

TEST_CASE("vmp state phase: passes over a stretch where the path stands still",
          "[vmp][state_phase]") {
   // The path stands at the origin for s in [0, 0.5] (a via-point there), then moves to (10, 0).
   auto s = registry().create("segue.vmp", R"({"dim": 2, "start": [0, 0], "goal": [10, 0],
      "elementary": "linear", "duration": 1.0, "phase": "state",
      "via_points": [{"phase": 0.5, "point": [0, 0]}]})");
   // The hand at rest 5 cm from the start: the phase runs through the still stretch at the limit
   // (0.02 per call, 25 calls) and waits where the path starts moving.
   double out = 0.0;
   for (int i = 0; i < 60; ++i)
      out = step(*s, {0.0, 0.05});
   CHECK(out == Approx(0.2).margin(0.03)); // y(0.5 + 0.01) = 0.2 (to a table row, 1/1024)
   CHECK(step(*s, {0.0, 0.05}) == out);
   // The hand moves along: the skill follows.
   for (int i = 0; i < 5; ++i)
      (void)step(*s, {1.0, 0.0});
   CHECK(step(*s, {1.0, 0.0}) == Approx(1.2).margin(1e-6)); // y(0.55 + 0.01)
}

TEST_CASE("vmp state phase: unit quaternions", "[vmp][state_phase]") {
   // A rotation about z from the identity to 90 degrees, slerp with the phase (linear elementary).
   const double c = std::cos(std::numbers::pi / 4), sn = std::sin(std::numbers::pi / 4);
   auto s = registry().create("segue.vmp", R"({"geometry": "unit_quaternion",
      "start": [1, 0, 0, 0], "goal": [)" + std::to_string(c) +
                                               ", 0, 0, " + std::to_string(sn) +
                                               R"(], "elementary": "linear", "duration": 1.0,
      "phase": "state"})");
   // The hand held at 45 degrees, given with the other sign: the phase stops at 0.5.
   const double              a = std::numbers::pi / 8;
   const std::vector<double> held{-std::cos(a), 0.0, 0.0, -std::sin(a)};
   std::vector<double>       q;
   for (int i = 0; i < 60; ++i)
      q = eval(*s, held, 0.0, 0.0, 0.01);
   const double angle = 2.0 * std::atan2(q[3], q[0]); // about z
   CHECK(angle == Approx(0.51 * std::numbers::pi / 2).margin(1e-4));
   CHECK(eval(*s, held, 1.0, 0.0, 0.01) == q);
}

TEST_CASE("vmp state phase: config errors name the field", "[vmp][state_phase][errors]") {
   const std::string base = R"({"dim": 2, "goal": [1, 0], )";
   CHECK_THROWS_WITH(registry().create("segue.vmp", base + R"("phase": "clock"})"),
                     Catch::Contains("phase") && Catch::Contains("clock"));
   CHECK_THROWS_WITH(registry().create("segue.vmp", base + R"("phase_rate_limit": 2})"),
                     Catch::Contains("phase_rate_limit") && Catch::Contains("state"));
   CHECK_THROWS_WITH(
       registry().create("segue.vmp", base + R"("phase": "state", "phase_rate_limit": 0})"),
       Catch::Contains("phase_rate_limit"));
   CHECK_THROWS_WITH(
       registry().create("segue.vmp", base + R"("phase": "state", "phase_still": 1.5})"),
       Catch::Contains("phase_still"));
}

TEST_CASE("vmp state phase: does not run ahead of a hand coming the other way",
          "[vmp][state_phase]") {
   // The path runs from x = 5 back to 0 (5 m per phase unit); the hand comes from 0 towards 5, the
   // way the path goes back (as the next skill's path retraces the current one's): the nearest
   // point lies ahead on the path, but the hand moves against it, so the phase waits at the start.
   auto   s = registry().create("segue.vmp", R"({"dim": 2, "start": [5, 0], "goal": [0, 0],
      "elementary": "linear", "duration": 1.0, "phase": "state"})");
   double out = 0.0;
   for (int i = 0; i <= 50; ++i)
      out = step(*s, {0.1 * i, 0.0});
   CHECK(out >= 4.8); // the first call's step (no motion known yet), no further
   // Then the hand goes back along the path: the skill follows, one nominal step (0.05 m) ahead.
   for (int i = 1; i <= 30; ++i)
      out = step(*s, {5.0 - 0.1 * i, 0.0});
   CHECK(out == Approx(2.0 - 0.05).margin(1e-6));
}
