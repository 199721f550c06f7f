// segue.dmp: goal/duration adaptation, reproduction of generated demos, evaluation order, errors.
#include "skill_metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace segue::skills_test;
using segue::host::DemonstrationError;

TEST_CASE("dmp: converges to a new goal to <= 1e-3 of the range by 3 tau", "[dmp]") {
   for (const auto &shape : {"angle", "sshape", "helix"}) {
      INFO("shape " << shape);
      for (const char *scaling : {"hoffmann", "goal_offset", "none"}) {
         INFO("scaling " << scaling);
         const DmpReport r =
             measure_dmp(shape, FamilyOptions{}, {{"scaling", std::string(scaling)}});
         std::printf("dmp %s (%s): final distance to the new goal at 3 tau / range = %.2e\n", shape,
                     scaling, r.goal_convergence);
         CHECK(r.goal_convergence <= 1e-3);
         CHECK(r.start_error == 0.0);    // starts exactly at the new start
         CHECK(r.duration_error == 0.0); // tau scales time only
      }
   }
}

TEST_CASE("dmp: reproduces the generated demonstrations", "[dmp]") {
   std::vector<std::string> shapes = shapes_2d();
   shapes.insert(shapes.end(), shapes_3d().begin(), shapes_3d().end());
   for (const auto &shape : shapes) {
      INFO("shape " << shape);
      const DmpReport h = measure_dmp(shape, FamilyOptions{}); // default scaling: hoffmann
      const DmpReport n = measure_dmp(shape, FamilyOptions{}, {{"scaling", "none"}});
      const DmpReport g = measure_dmp(shape, FamilyOptions{}, {{"scaling", "goal_offset"}});
      std::printf("dmp %-9s reproduction / size (spatial, timed): hoffmann %.4f %.4f, none %.4f "
                  "%.4f, goal_offset %.4f %.4f\n",
                  shape.c_str(), h.reproduction, h.reproduction_timed, n.reproduction,
                  n.reproduction_timed, g.reproduction, g.reproduction_timed);
      // Seed 1 measured hoffmann <= 0.027 / 0.062, none <= 0.029 / 0.064; goal_offset suffers
      // from dimensions with g ~ y0 (see docs/skills.md).
      CHECK(h.reproduction <= 0.035);
      CHECK(h.reproduction_timed <= 0.075);
      CHECK(n.reproduction <= 0.035);
      CHECK(n.reproduction_timed <= 0.075);
      CHECK(g.reproduction <= 0.2);
   }
}

TEST_CASE("dmp: output depends on the phase only, in any order", "[dmp]") {
   const Fitted f = fit_skill("segue.dmp", R"({"dim": 2})", make_family("worm", FamilyOptions{}));
   auto         a = registry().create("segue.dmp", f.config.dump());
   auto         b = registry().create("segue.dmp", f.config.dump());
   std::vector<std::vector<double>> fine;
   for (int i = 0; i <= 1000; ++i)
      fine.push_back(eval(*a, {0.0, 0.0}, i / 1000.0));
   // Coarse increasing steps give bit-identical values at the shared phases.
   for (int i = 0; i <= 1000; i += 37)
      CHECK(eval(*b, {0.0, 0.0}, i / 1000.0) == fine[std::size_t(i)]);
   // Going backwards (no reset): same values again.
   for (int i : {900, 100, 0, 555, 554, 1000})
      CHECK(eval(*b, {0.0, 0.0}, i / 1000.0) == fine[std::size_t(i)]);
}

TEST_CASE("dmp: bad demonstrations and configs give clear errors", "[dmp][errors]") {
   auto demos = make_family("angle", FamilyOptions{});
   auto s = registry().create("segue.dmp", R"({"dim": 2})");
   SECTION("too few samples") {
      Demo d = demos[0];
      d.time.resize(12);
      d.values.resize(24);
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})),
                        Catch::Contains("demos[0]") && Catch::Contains("at least 60"));
   }
   SECTION("non-finite value") {
      Demo d = demos[0];
      d.values[9] = std::numeric_limits<double>::infinity();
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})),
                        Catch::Contains("demos[0] sample 4 value 1"));
   }
   SECTION("zero duration") {
      Demo d = demos[0];
      std::fill(d.time.begin(), d.time.end(), 0.5);
      CHECK_THROWS_AS(segue::host::fit(*s, to_host({d})), DemonstrationError);
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})), Catch::Contains("demos[0]"));
   }
   SECTION("a model learned for another dimension") {
      const Fitted f = fit_skill("segue.dmp", R"({"dim": 2})", demos);
      auto         c = f.config;
      c["dim"] = 3;
      CHECK_THROWS_WITH(registry().create("segue.dmp", c.dump()), Catch::Contains("model.dim"));
      c = f.config;
      c["geometry"] = "unit_quaternion";
      c.erase("dim");
      CHECK_THROWS_WITH(registry().create("segue.dmp", c.dump()),
                        Catch::Contains("model.geometry"));
   }
   SECTION("a start quaternion that is not unit") {
      CHECK_THROWS_WITH(registry().create("segue.dmp", R"({"geometry": "unit_quaternion",
                                                          "start": [1.0, 0.5, 0.0, 0.0]})"),
                        Catch::Contains("start") && Catch::Contains("unit quaternion"));
   }
   SECTION("configs") {
      CHECK_THROWS_WITH(registry().create("segue.dmp", R"({"dim": 2, "duration": 0})"),
                        Catch::Contains("duration"));
      CHECK_THROWS_WITH(registry().create("segue.dmp", R"({"dim": 2, "goal": [1]})"),
                        Catch::Contains("goal"));
      const Fitted f = fit_skill("segue.dmp", R"({"dim": 2})", demos);
      auto         c = f.config;
      c["model"]["weights"][1][3] = nullptr;
      CHECK_THROWS_WITH(registry().create("segue.dmp", c.dump()),
                        Catch::Contains("model.weights[1]"));
      c = f.config;
      c["kernels"] = 10;
      CHECK_THROWS_WITH(registry().create("segue.dmp", c.dump()), Catch::Contains("kernels"));
   }
}

namespace {
double angle(const std::vector<double> &a, const std::vector<double> &b) {
   const double c = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
   return 2.0 * std::acos(std::min(1.0, c));
}
} // namespace

TEST_CASE("dmp: quaternion variant reproduces and converges to a new goal", "[dmp]") {
   const std::array<double, 4> goal{std::cos(0.3), 0.0, std::sin(0.3), 0.0};
   for (const char *scaling : {"hoffmann", "none", "goal_offset"}) {
      INFO("scaling " << scaling);
      const auto   demos = make_quaternion_family("arc3d", FamilyOptions{}, goal);
      const Fitted f = fit_skill(
          "segue.dmp",
          std::string(R"({"geometry": "unit_quaternion", "scaling": ")") + scaling + "\"}", demos);
      // Reproduction: the demo's own start, goal and duration, error at the same time.
      double      sum = 0.0, range = 0.0;
      std::size_t count = 0;
      for (const auto &d : demos) {
         auto                      c = f.config;
         const std::vector<double> q0(d.values.begin(), d.values.begin() + 4),
             q1(d.values.end() - 4, d.values.end());
         c["start"] = q0;
         c["goal"] = q1;
         c["duration"] = d.time.back() - d.time.front();
         range = std::max(range, angle(q0, q1));
         auto s = registry().create("segue.dmp", c.dump());
         for (std::size_t i = 0; i < d.size(); ++i) {
            const std::vector<double> qi(d.values.begin() + long(4 * i),
                                         d.values.begin() + long(4 * i + 4));
            sum += angle(eval(*s, {1, 0, 0, 0}, d.time[i] / d.time.back()), qi);
            ++count;
         }
      }
      const double reproduction = sum / double(count) / range;
      // New start and goal, horizon 3 tau.
      auto                      c = f.config;
      const std::vector<double> start{0.0, 1.0, 0.0, 0.0}, end{0.5, 0.5, 0.5, 0.5};
      c["start"] = start;
      c["goal"] = end;
      c["horizon"] = 3.0;
      auto s = registry().create("segue.dmp", c.dump());
      CHECK(angle(eval(*s, {1, 0, 0, 0}, 0.0), start) == 0.0);
      std::vector<double> q;
      for (int i = 0; i <= 1000; ++i)
         q = eval(*s, {1, 0, 0, 0}, i / 1000.0);
      const double final_error = angle(q, end) / angle(start, end);
      std::printf("dmp quaternion (%s): reproduction / angle range %.4f, final error at 3 tau / "
                  "range %.2e\n",
                  scaling, reproduction, final_error);
      CHECK(final_error <= 1e-3);
      CHECK(reproduction <= (std::string(scaling) == "goal_offset" ? 0.3 : 0.07)); // timed: warps
   }
   SECTION("not unit quaternions are rejected") {
      auto q = make_quaternion_family("arc3d", FamilyOptions{}, goal);
      q[1].values[40] *= 1.5;
      auto s = registry().create("segue.dmp", R"({"geometry": "unit_quaternion"})");
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host(q)), Catch::Contains("demos[1] sample 10") &&
                                                              Catch::Contains("unit quaternion"));
   }
}

TEST_CASE("dmp: demonstrations that do not start or end at rest get a warning", "[dmp][warnings]") {
   const auto   demos = make_family("angle", FamilyOptions{});
   const Fitted ok = fit_skill("segue.dmp", R"({"dim": 2})", demos);
   CHECK_FALSE(ok.config["model"].contains("fit_warnings"));
   auto cut = demos;
   // demo 1 starts mid-motion: its first 30 % cut off
   const std::size_t skip = cut[1].size() * 3 / 10;
   cut[1].time.erase(cut[1].time.begin(), cut[1].time.begin() + long(skip));
   cut[1].values.erase(cut[1].values.begin(), cut[1].values.begin() + long(2 * skip));
   const Fitted f = fit_skill("segue.dmp", R"({"dim": 2})", cut);
   REQUIRE(f.config["model"].contains("fit_warnings"));
   REQUIRE(f.config["model"]["fit_warnings"].size() == 1);
   CHECK_THAT(f.config["model"]["fit_warnings"][0].get<std::string>(),
              Catch::Contains("demos[1]") && Catch::Contains("does not start at rest"));
   // the model with its warnings is a valid config
   CHECK_NOTHROW(registry().create("segue.dmp", f.config.dump()));
}

namespace {

std::unique_ptr<segue::host::SkillInstance> dmp_line(const std::string &extra) {
   return registry().create("segue.dmp", R"({"dim": 2, "start": [0, 0], "goal": [1, 0.5],
      "duration": 2.0, "horizon": 3)" + extra +
                                             "}");
}

} // namespace

TEST_CASE("dmp phase stopping: the clock slows with the tracking error", "[dmp][phase_stopping]") {
   // tau 2 s, horizon 3, dt 0.01: a nominal step of 0.005 in u (t / tau), 1/600 of the host phase.
   const double alpha = 400.0; // half speed at 5 cm of tracking error
   auto         stopping = dmp_line(R"(, "phase_stopping": 400)");
   auto         clock = dmp_line(""); // the task-phase DMP: the same rollout at the host's phase
   // A hand that follows the output exactly: no error, the nominal clock (the host's phase, here
   // deliberately wrong, is ignored).
   std::vector<double> y = eval(*stopping, {0.0, 0.0}, 0.9, 0.0, 0.01);
   for (int i = 2; i <= 40; ++i) {
      const std::vector<double> hand = y;
      y = eval(*stopping, hand, 0.9, 0.0, 0.01);
      const std::vector<double> expected = eval(*clock, {0.0, 0.0}, i * 0.005 / 3.0, 0.0, 0.01);
      CHECK(y[0] == Approx(expected[0]).margin(1e-12));
      CHECK(y[1] == Approx(expected[1]).margin(1e-12));
   }
   // The hand held where it is: the error grows as the output moves on, and each step is the
   // nominal one over 1 + alpha e^2 (the output at that accumulated time, to 1e-12).
   const std::vector<double> held = y;
   double                    u = 40 * 0.005;
   for (int i = 0; i < 300; ++i) {
      const double e2 = (y[0] - held[0]) * (y[0] - held[0]) + (y[1] - held[1]) * (y[1] - held[1]);
      u += 0.005 / (1.0 + alpha * e2);
      y = eval(*stopping, held, 0.1, 0.0, 0.01);
      const std::vector<double> expected = eval(*clock, {0.0, 0.0}, u / 3.0, 0.0, 0.01);
      CHECK(y[0] == Approx(expected[0]).margin(1e-12));
      CHECK(y[1] == Approx(expected[1]).margin(1e-12));
   }
   // Held from u = 0.2, mid-motion: it slowed down (300 nominal steps would have reached u = 1.7;
   // 0.31 here) but did not stop: it waits for the hand without waiting for good.
   std::printf("dmp phase stopping: held for 300 steps from u = 0.2: u = %.3f (nominal 1.7)\n", u);
   CHECK(u < 40 * 0.005 + 0.5 * 300 * 0.005);
   CHECK(u > 40 * 0.005 + 0.05 * 300 * 0.005);
   // reset(): back to the start, the first call has no error.
   stopping->reset();
   y = eval(*stopping, {5.0, 5.0}, 0.5, 0.0, 0.01);
   const std::vector<double> first = eval(*clock, {0.0, 0.0}, 0.005 / 3.0, 0.0, 0.01);
   CHECK(y[0] == Approx(first[0]).margin(1e-12));
}

TEST_CASE("dmp phase stopping: unit quaternions and config errors", "[dmp][phase_stopping]") {
   auto q = registry().create("segue.dmp", R"({"geometry": "unit_quaternion", "duration": 1.0,
      "start": [1, 0, 0, 0], "goal": [0.7071067811865476, 0, 0, 0.7071067811865476],
      "phase_stopping": 100})");
   // Held at the start (the identity, given with the other sign): the output moves, slower and
   // slower, but stays a unit quaternion and keeps turning towards the goal.
   double previous = 0.0;
   for (int i = 0; i < 100; ++i) {
      const std::vector<double> out = eval(*q, {-1.0, 0.0, 0.0, 0.0}, 0.0, 0.0, 0.01);
      CHECK(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3] ==
            Approx(1.0).margin(1e-9));
      const double angle = 2.0 * std::atan2(out[3], out[0]);
      CHECK(angle >= previous - 1e-12);
      previous = angle;
   }
   std::printf("dmp phase stopping, quaternion held at the start for 1 s = tau: %.3f rad of %.3f\n",
               previous, std::numbers::pi / 2);
   CHECK(previous > 0.0);
   CHECK(previous < 0.5 * std::numbers::pi / 2);
   for (const char *bad :
        {R"("phase_stopping": 0)", R"("phase_stopping": -1)", R"("phase_stopping": "yes")"})
      CHECK_THROWS_WITH(registry().create("segue.dmp", std::string(R"({"dim": 1, )") + bad + "}"),
                        Catch::Contains("phase_stopping"));
}
