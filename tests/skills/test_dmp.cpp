// segue.dmp: goal/duration adaptation, reproduction of generated demos, evaluation order, errors.
#include "skill_metrics.hpp"

#include <catch2/catch.hpp>

#include <cstdio>

using namespace segue::skills_test;
using segue::host::DemonstrationError;

namespace {

// Mean over the demo samples of the distance to the DMP (the demo's own start, goal and
// duration) at the same time, / workspace size; and the same spatially (to the nearest point).
struct Reproduction {
   double timed = 0, spatial = 0;
};
Reproduction reproduce(const nlohmann::json &learned, const std::vector<Demo> &demos) {
   Reproduction r;
   std::size_t  count = 0;
   const double size = workspace_size(demos);
   for (const auto &d : demos) {
      auto              c = learned;
      const std::size_t n = d.size(), D = d.dim;
      c["start"] = std::vector<double>(d.values.begin(), d.values.begin() + long(D));
      c["goal"] = std::vector<double>(d.values.end() - long(D), d.values.end());
      c["duration"] = d.time.back() - d.time.front();
      auto                             s = registry().create("segue.dmp", c.dump());
      std::vector<std::vector<double>> path;
      for (std::size_t i = 0; i < 1001; ++i)
         path.push_back(eval(*s, std::vector<double>(D, 0.0), double(i) / 1000.0));
      for (std::size_t i = 0; i < n; ++i) {
         const double phase = (d.time[i] - d.time.front()) / (d.time.back() - d.time.front());
         const auto   y = eval(*s, std::vector<double>(D, 0.0), phase);
         r.timed += distance(y, &d.values[i * D]);
         double best = 1e300;
         for (const auto &p : path)
            best = std::min(best, distance(p, &d.values[i * D]));
         r.spatial += best;
         ++count;
      }
   }
   r.timed /= double(count) * size;
   r.spatial /= double(count) * size;
   return r;
}

} // namespace

TEST_CASE("dmp: converges to a new goal to <= 1e-3 of the range by 3 tau", "[dmp]") {
   for (const auto &shape : {"angle", "sshape", "helix"}) {
      INFO("shape " << shape);
      const auto   demos = make_family(shape, FamilyOptions{});
      const Fitted f =
          fit_skill("segue.dmp", shape_dim(shape) == 2 ? R"({"dim": 2})" : R"({"dim": 3})", demos);
      auto                c = f.config;
      const std::size_t   D = demos[0].dim;
      std::vector<double> goal(D), start(D, 0.0);
      for (std::size_t k = 0; k < D; ++k)
         goal[k] = 0.3 + 0.2 * double(k);
      start[0] = -1.0;
      c["start"] = start;
      c["goal"] = goal;
      c["duration"] = 1.5;
      c["horizon"] = 3.0;
      auto   s = registry().create("segue.dmp", c.dump());
      double range = 0.0;
      for (std::size_t k = 0; k < D; ++k)
         range += (goal[k] - start[k]) * (goal[k] - start[k]);
      range = std::sqrt(range);
      std::vector<double> y;
      for (int i = 0; i <= 3000; ++i) // a 1 kHz loop over 3 tau
         y = eval(*s, std::vector<double>(D, 0.0), i / 3000.0, i * 0.0015, 0.0015);
      const double err = distance(goal, y.data()) / range;
      std::printf("dmp %s: final distance to the new goal at 3 tau / range = %.2e\n", shape, err);
      CHECK(err <= 1e-3);
      // Starts exactly at the new start.
      s->reset();
      CHECK(distance(start, eval(*s, std::vector<double>(D, 0.0), 0.0).data()) == 0.0);
   }
}

TEST_CASE("dmp: reproduces the generated demonstrations", "[dmp]") {
   std::vector<std::string> shapes = shapes_2d();
   shapes.insert(shapes.end(), shapes_3d().begin(), shapes_3d().end());
   for (const auto &shape : shapes) {
      INFO("shape " << shape);
      const auto        demos = make_family(shape, FamilyOptions{});
      const std::string dim = shape_dim(shape) == 2 ? "2" : "3";
      const Fitted f = fit_skill("segue.dmp", R"({"scaling": "none", "dim": )" + dim + "}", demos);
      const Reproduction r = reproduce(f.config, demos);
      const Fitted       o = fit_skill("segue.dmp", R"({"dim": )" + dim + "}", demos);
      const Reproduction ro = reproduce(o.config, demos);
      std::printf("dmp %-9s reproduction / size: scaling none: spatial %.4f, timed %.4f; "
                  "goal_offset: spatial %.4f, timed %.4f\n",
                  shape.c_str(), r.spatial, r.timed, ro.spatial, ro.timed);
      // Seed 1 measured <= 0.029 / 0.064; goal_offset suffers from g ~ y0 dimensions (see docs).
      CHECK(r.spatial <= 0.035);
      CHECK(r.timed <= 0.075);
      CHECK(ro.spatial <= 0.2);
   }
}

TEST_CASE("dmp: output depends on the phase only; backwards phases re-integrate", "[dmp]") {
   const Fitted f = fit_skill("segue.dmp", R"({"dim": 2})", make_family("worm", FamilyOptions{}));
   auto         a = registry().create("segue.dmp", f.config.dump());
   auto         b = registry().create("segue.dmp", f.config.dump());
   std::vector<std::vector<double>> fine;
   for (int i = 0; i <= 1000; ++i)
      fine.push_back(eval(*a, {0.0, 0.0}, i / 1000.0));
   // Coarse increasing steps give bit-identical values at the shared phases.
   for (int i = 0; i <= 1000; i += 37)
      CHECK(eval(*b, {0.0, 0.0}, i / 1000.0) == fine[std::size_t(i)]);
   // Going backwards (no reset) re-integrates from 0: same values again.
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
   for (const char *scaling : {"none", "goal_offset"}) {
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
      CHECK(reproduction <= (std::string(scaling) == "none" ? 0.07 : 0.3)); // timed: includes warps
   }
   SECTION("not unit quaternions are rejected") {
      auto q = make_quaternion_family("arc3d", FamilyOptions{}, goal);
      q[1].values[40] *= 1.5;
      auto s = registry().create("segue.dmp", R"({"geometry": "unit_quaternion"})");
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host(q)), Catch::Contains("demos[1] sample 10") &&
                                                              Catch::Contains("unit quaternion"));
   }
}
