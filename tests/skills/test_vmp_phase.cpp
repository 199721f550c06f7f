// segue.vmp's state phase (config "phase": "state", issue 19 item 5): the skill's phase is the
// measured point projected onto its path, monotone and rate-limited; it waits for a held hand,
// catches up with a hand pushed ahead, passes over a stretch where the path stands still, and
// starts afresh on reset. The default ("task") stays the point at the host's phase.
#include "skill_metrics.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <numbers>

using namespace segue::skills_test;

namespace {

// A straight path y(s) = s * (10, 0) (linear elementary, no shape), duration 1 s: at dt = 0.01 the
// nominal step is 0.01 of phase (0.1 m), the rate limit 2 allows 0.02 (0.2 m) per call. The tests
// of the projection itself give "phase_lead": 0 (the output one step ahead of the skill's phase);
// the lead's tests are at the end.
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
   auto s = line(R"(, "phase_lead": 0)");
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
      auto         s = line(limit == 2.0 ? R"(, "phase_lead": 0)"
                                         : R"(, "phase_lead": 0, "phase_rate_limit": 5.0)");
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
      "elementary": "linear", "duration": 1.0, "phase": "state", "phase_lead": 0,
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
      "phase": "state", "phase_lead": 0})");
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
   CHECK_THROWS_WITH(registry().create("segue.vmp", base + R"("phase_lead": 0.1})"),
                     Catch::Contains("phase_lead") && Catch::Contains("state"));
   CHECK_THROWS_WITH(
       registry().create("segue.vmp", base + R"("phase": "state", "phase_lead": -0.1})"),
       Catch::Contains("phase_lead"));
}

TEST_CASE("vmp state phase: does not run ahead of a hand coming the other way",
          "[vmp][state_phase]") {
   // The path runs from x = 5 back to 0 (5 m per phase unit); the hand comes from 0 towards 5, the
   // way the path goes back (as the next skill's path retraces the current one's): the nearest
   // point lies ahead on the path, but the hand moves against it, so the phase waits at the start.
   auto   s = registry().create("segue.vmp", R"({"dim": 2, "start": [5, 0], "goal": [0, 0],
      "elementary": "linear", "duration": 1.0, "phase": "state", "phase_lead": 0})");
   double out = 0.0;
   for (int i = 0; i <= 50; ++i)
      out = step(*s, {0.1 * i, 0.0});
   CHECK(out >= 4.8); // the first call's step (no motion known yet), no further
   // Then the hand goes back along the path: the skill follows, one nominal step (0.05 m) ahead.
   for (int i = 1; i <= 30; ++i)
      out = step(*s, {5.0 - 0.1 * i, 0.0});
   CHECK(out == Approx(2.0 - 0.05).margin(1e-6));
}

namespace {

// A closed loop as the executor runs it with gain 1 (the hand reaches the blended target in one
// step, docs/method.md): a state-phase skill on a 25 cm line (duration 1 s, dt 0.01: a nominal
// step of 2.5 mm) with weight 1 - w, and another skill holding a fixed target 30 cm behind the
// line's start with a leftover weight w (the sweeping sample's stall, docs/results.md). Returns the
// skill's outputs (x) and the hand's positions (x), one per step.
struct Loop {
   std::vector<double> target, hand;
};
Loop leftover_pull(segue::host::SkillInstance &s, double w, int steps) {
   Loop                      loop;
   std::vector<double>       x{0.0, 0.0};
   const std::vector<double> far{-0.3, 0.05};
   for (int i = 0; i < steps; ++i) {
      const std::vector<double> y = eval(s, x, 0.5, 0.01 * i, 0.01);
      for (std::size_t c = 0; c < 2; ++c)
         x[c] = (1.0 - w) * y[c] + w * far[c];
      loop.target.push_back(y[0]);
      loop.hand.push_back(x[0]);
   }
   return loop;
}

std::unique_ptr<segue::host::SkillInstance> short_line(const std::string &extra = "") {
   return registry().create("segue.vmp", R"({"dim": 2, "start": [0, 0], "goal": [0.25, 0],
      "elementary": "linear", "duration": 1.0, "phase": "state")" +
                                             extra + "}");
}

} // namespace

TEST_CASE("vmp state phase: a hand held back by a leftover weight does not stall the skill",
          "[vmp][state_phase]") {
   // A 3 % weight 30 cm away pulls the hand back by 9.2 mm per step, more than the skill's one
   // step (2.4 mm after its weight): with the output one step ahead of the hand's projection the
   // hand backs off, the phase never moves, and the skill waits for good. With the lead (default
   // phase_lead 0.1, 2.5 cm here) the output runs on at the nominal rate until its pull wins:
   // the hand follows the line a few cm behind, and the output reaches the goal.
   auto       s = short_line();
   const Loop loop = leftover_pull(*s, 0.03, 300);
   CHECK(loop.target.back() == Approx(0.25).margin(1e-12));                  // the goal
   CHECK(loop.hand.back() == Approx(0.97 * 0.25 - 0.03 * 0.3).margin(1e-9)); // the blend's rest
   // It got there on about the nominal clock (the goal at t = 1 s, plus the lead's build-up).
   const auto at_goal = std::find_if(loop.target.begin(), loop.target.end(),
                                     [](double y) { return y >= 0.25 - 1e-12; });
   CHECK(at_goal - loop.target.begin() <= 110);
   // The output never leads the hand's nearest point by more than phase_lead (plus the hand's
   // own offset from the line's end it is compared with) and never goes back.
   for (std::size_t i = 1; i < loop.target.size(); ++i) {
      CHECK(loop.target[i] >= loop.target[i - 1]);
      CHECK(loop.target[i] - std::max(0.0, loop.hand[i - 1]) <= 0.1 * 0.25 + 0.0025 + 1e-9);
   }

   // "phase_lead": 0 is the one-step output: that stalls (the hand pinned near the start).
   auto       one_step = short_line(R"(, "phase_lead": 0)");
   const Loop stalled = leftover_pull(*one_step, 0.03, 300);
   CHECK(stalled.target.back() < 0.01);
   CHECK(stalled.hand.back() < 0.0);

   // A pull beyond the lead's (a 15 % weight: 4.6 cm) is waited for; phase_lead 1 lets the output
   // run on to the goal whatever holds the hand (it never waits for good).
   CHECK(leftover_pull(*short_line(), 0.15, 300).target.back() < 0.1);
   auto       unbounded = short_line(R"(, "phase_lead": 1)");
   const Loop pulled = leftover_pull(*unbounded, 0.15, 300);
   CHECK(pulled.target.back() == Approx(0.25).margin(1e-12));
   CHECK(pulled.hand.back() == Approx(0.85 * 0.25 - 0.15 * 0.3).margin(1e-9));
}

TEST_CASE("vmp state phase: a held hand is waited for, the output at most phase_lead ahead",
          "[vmp][state_phase]") {
   for (const double lead : {0.1, 0.3}) {
      INFO("phase_lead " << lead);
      auto s = line(lead == 0.1 ? "" : R"(, "phase_lead": 0.3)");
      // Hand held at x = 3 (phase 0.3): the phase climbs there at the rate limit, then the output
      // runs on one nominal step (0.1 m) per call until it is phase_lead ahead, and stops.
      std::vector<double> out;
      for (int i = 0; i < 100; ++i)
         out.push_back(step(*s, {3.0, 0.5}));
      for (std::size_t i = 1; i < out.size(); ++i) {
         CHECK(out[i] >= out[i - 1]);
         CHECK(out[i] - out[i - 1] <= 0.2 + 1e-9);
      }
      CHECK(out.back() == Approx(3.0 + 10.0 * lead).margin(1e-6));
      CHECK(out[60] == out.back()); // stopped: not a creep
      // The hand catches up at 1.5x the nominal speed: the lead shrinks by half a step per call,
      // back to one step (phase_lead 0.1) or to 0.1 after 40 calls (0.3; the goal, y(1)).
      double y = 0.0;
      for (int i = 1; i <= 40; ++i)
         y = step(*s, {3.0 + 0.15 * i, 0.0});
      CHECK(y ==
            Approx(std::min(10.0, 9.0 + 10.0 * std::max(0.01, lead - 40 * 0.005))).margin(1e-6));
   }
}
