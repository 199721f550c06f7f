// The skill library against the issue's targets, on generated families (seed 1), plus bad input.
#include "skill_metrics.hpp"

#include <segue/abi/ext/fit.h>

#include <catch2/catch.hpp>

using namespace segue::skills_test;
using segue::host::DemonstrationError;

namespace {
std::vector<std::string> all_shapes() {
   auto s = shapes_2d();
   s.insert(s.end(), shapes_3d().begin(), shapes_3d().end());
   return s;
}
} // namespace

TEST_CASE("ds_lpv: converges, V decreases on a grid, reproduces the shapes", "[ds_lpv]") {
   FamilyOptions o;
   for (const auto &shape : all_shapes()) {
      INFO("shape " << shape);
      const DsReport r = measure_ds(shape, o);
      CHECK(r.final_demo_starts <= 1e-3);
      CHECK(r.final_random_starts <= 1e-3);
      CHECK(r.lyapunov_violations == 0);
      CHECK(r.reproduction <= 0.05);
   }
}

TEST_CASE("ds_lpv: moved and rotated attractor frame, speed saturation", "[ds_lpv]") {
   const auto   demos = make_family("sshape", FamilyOptions{});
   const Fitted f = fit_skill("segue.ds_lpv", R"({"dim": 2})", demos);
   auto         c = f.config;
   c["attractor"] = {2.0, -1.0};
   c["rotation"] = {std::cos(0.4), 0.0, 0.0, std::sin(0.4)};
   c["max_speed"] = 0.3;
   auto       s = registry().create("segue.ds_lpv", c.dump());
   const auto path = rollout(*s, {0.0, 0.0}, 30.0);
   CHECK(std::hypot(path.back()[0] - 2.0, path.back()[1] + 1.0) < 1e-4);
   const auto v = eval(*s, {-5.0, 4.0}, 0.0);
   CHECK(std::hypot(v[0], v[1]) <= 0.3 + 1e-12);
}

TEST_CASE("ds_lpv: orientation variant converges to the attractor quaternion", "[ds_lpv]") {
   const std::array<double, 4> goal{std::cos(0.3), 0.0, std::sin(0.3), 0.0};
   const auto                  demos = make_quaternion_family("arc3d", FamilyOptions{}, goal);
   const Fitted        f = fit_skill("segue.ds_lpv", R"({"geometry": "unit_quaternion"})", demos);
   std::vector<double> q(demos[0].values.begin(), demos[0].values.begin() + 4);
   for (int i = 0; i < 2000; ++i) { // q <- Exp(w dt) q, 10 s
      const auto            w = eval(*f.skill, q, 0.0);
      const double          dt = 0.005, a = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * dt;
      std::array<double, 4> e{1, 0, 0, 0};
      if (a > 0)
         e = {std::cos(a / 2), std::sin(a / 2) * w[0] * dt / a, std::sin(a / 2) * w[1] * dt / a,
              std::sin(a / 2) * w[2] * dt / a};
      const std::array<double, 4> p{q[0], q[1], q[2], q[3]};
      q = {e[0] * p[0] - e[1] * p[1] - e[2] * p[2] - e[3] * p[3],
           e[0] * p[1] + e[1] * p[0] + e[2] * p[3] - e[3] * p[2],
           e[0] * p[2] - e[1] * p[3] + e[2] * p[0] + e[3] * p[1],
           e[0] * p[3] + e[1] * p[2] - e[2] * p[1] + e[3] * p[0]};
   }
   const auto   target = f.config["model"]["attractor"].get<std::vector<double>>();
   const double c =
       std::abs(q[0] * target[0] + q[1] * target[1] + q[2] * target[2] + q[3] * target[3]);
   CHECK(2.0 * std::acos(std::min(1.0, c)) < 1e-3);
}

TEST_CASE("vmp: reproduction <= 2 % of the range, exact adaptation", "[vmp]") {
   for (const auto &shape : all_shapes()) {
      INFO("shape " << shape);
      const VmpReport r = measure_vmp(shape, FamilyOptions{});
      CHECK(r.reproduction <= 0.02);
      CHECK(r.adaptation <= 1e-9);
   }
}

TEST_CASE("vmp: quaternion variant passes through start, goal and via-point", "[vmp]") {
   const std::array<double, 4> goal{std::cos(0.3), 0.0, std::sin(0.3), 0.0};
   const auto                  demos = make_quaternion_family("helix", FamilyOptions{}, goal);
   const Fitted f = fit_skill("segue.vmp", R"({"geometry": "unit_quaternion"})", demos);
   auto         c = f.config;
   const std::vector<double> start{0.0, 1.0, 0.0, 0.0}, end{0.5, 0.5, 0.5, 0.5},
       via{std::cos(1.0), std::sin(1.0), 0.0, 0.0};
   c["start"] = start;
   c["goal"] = end;
   c["via_points"] = {{{"phase", 0.3}, {"point", via}}};
   auto       s = registry().create("segue.vmp", c.dump());
   const auto close = [](const std::vector<double> &a, const std::vector<double> &b) {
      const double d = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
      return 1.0 - d;
   };
   CHECK(close(eval(*s, {1, 0, 0, 0}, 0.0), start) < 1e-12);
   CHECK(close(eval(*s, {1, 0, 0, 0}, 1.0), end) < 1e-12);
   CHECK(close(eval(*s, {1, 0, 0, 0}, 0.3), via) < 1e-12);
}

TEST_CASE("bad demonstrations and configs give errors naming the field", "[errors]") {
   auto demos = make_family("angle", FamilyOptions{});
   SECTION("too few samples") {
      auto s = registry().create("segue.vmp", R"({"dim": 2})");
      Demo d = demos[0];
      d.time.resize(5);
      d.values.resize(10);
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})),
                        Catch::Contains("demos[0]") && Catch::Contains("at least 20"));
   }
   SECTION("too few samples for the DS") {
      Demo d = demos[0];
      d.time.resize(5);
      d.values.resize(10);
      auto s = registry().create("segue.ds_lpv", R"({"dim": 2})");
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})),
                        Catch::Contains("demos[0]") && Catch::Contains("at least 6"));
      auto five = registry().create("segue.ds_lpv", R"({"dim": 2, "components": 5})");
      d = demos[0];
      d.time.resize(20);
      d.values.resize(40);
      CHECK_THROWS_WITH(segue::host::fit(*five, to_host({d})),
                        Catch::Contains("demos[0]") && Catch::Contains("at least 30"));
   }
   SECTION("non-finite value") {
      auto s = registry().create("segue.ds_lpv", R"({"dim": 2})");
      Demo d = demos[0];
      d.values[7] = std::nan("");
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})),
                        Catch::Contains("demos[0] sample 3 value 1"));
   }
   SECTION("zero duration") {
      auto s = registry().create("segue.ds_lpv", R"({"dim": 2})");
      Demo d = demos[0];
      std::fill(d.time.begin(), d.time.end(), 1.0);
      CHECK_THROWS_AS(segue::host::fit(*s, to_host({d})), DemonstrationError);
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host({d})), Catch::Contains("demos[0]"));
   }
   SECTION("quaternions that are not unit") {
      auto q = make_quaternion_family("arc3d", FamilyOptions{}, {1, 0, 0, 0});
      q[1].values[40] *= 1.5;
      for (const char *id : {"segue.vmp", "segue.ds_lpv"}) {
         auto s = registry().create(id, R"({"geometry": "unit_quaternion"})");
         CHECK_THROWS_WITH(segue::host::fit(*s, to_host(q)),
                           Catch::Contains("demos[1] sample 10") &&
                               Catch::Contains("unit quaternion"));
      }
   }
   SECTION("a model learned for another dimension") {
      const Fitted f = fit_skill("segue.ds_lpv", R"({"dim": 2})", demos);
      auto         c = f.config;
      c["dim"] = 3;
      CHECK_THROWS_WITH(registry().create("segue.ds_lpv", c.dump()), Catch::Contains("model.dim"));
      c = f.config;
      c["attractor"] = {0.0, 0.0, 0.0};
      CHECK_THROWS_WITH(registry().create("segue.ds_lpv", c.dump()), Catch::Contains("attractor"));
      c = f.config;
      c["model"]["A"][0] = {-1.0, 0.0, 0.0};
      CHECK_THROWS_WITH(registry().create("segue.ds_lpv", c.dump()), Catch::Contains("model.A[0]"));
      const Fitted v = fit_skill("segue.vmp", R"({"dim": 2})", demos);
      c = v.config;
      c["dim"] = 3;
      CHECK_THROWS_WITH(registry().create("segue.vmp", c.dump()), Catch::Contains("model.dim"));
   }
   SECTION("an unstable DS model is rejected") {
      const Fitted f = fit_skill("segue.ds_lpv", R"({"dim": 2})", demos);
      auto         c = f.config;
      c["model"]["A"][0] = {1.0, 0.0, 0.0, 1.0};
      CHECK_THROWS_WITH(registry().create("segue.ds_lpv", c.dump()),
                        Catch::Contains("model.A[0]") && Catch::Contains("not stable"));
   }
}

TEST_CASE("fit extension contract: get_model before fit, size query", "[abi]") {
   auto        s = registry().create("segue.vmp", R"({"dim": 2})");
   const auto *ext =
       static_cast<const segue_fit_extension_t *>(s->extension(SEGUE_FIT_EXTENSION_ID));
   REQUIRE(ext != nullptr);
   std::size_t   size = 0;
   segue_error_t err{};
   CHECK(ext->get_model(s->raw(), nullptr, 0, &size, &err) == SEGUE_ERR_BAD_STATE);
   CHECK(ext->fit(s->raw(), nullptr, 0, &err) == SEGUE_ERR_INVALID_ARGUMENT);
   (void)segue::host::fit(*s, to_host(make_family("angle", FamilyOptions{})));
   CHECK(ext->get_model(s->raw(), nullptr, 0, &size, &err) == SEGUE_ERR_INVALID_ARGUMENT);
   CHECK(size > 10);
}

TEST_CASE("model tags: each plugin writes its key and reads the tag under either", "[abi][tags]") {
   const auto demos = make_family("sshape", FamilyOptions{});
   struct Case {
      const char *id, *config, *written, *other;
   };
   for (const Case &c : {Case{"segue.ds_lpv", R"({"dim": 2})", "type", "format"},
                         Case{"segue.vmp", R"({"dim": 2})", "type", "format"},
                         Case{"segue.dmp", R"({"dim": 2})", "format", "type"}}) {
      INFO(c.id);
      const Fitted f = fit_skill(c.id, c.config, demos);
      REQUIRE(f.config["model"].contains(c.written)); // writers are unchanged
      CHECK_FALSE(f.config["model"].contains(c.other));
      auto moved = f.config;
      moved["model"][c.other] = moved["model"][c.written];
      moved["model"].erase(c.written);
      auto s = registry().create(c.id, moved.dump());
      for (const double phase : {0.0, 0.4, 1.0})
         CHECK(eval(*s, {0.1, -0.2}, phase) == eval(*f.skill, {0.1, -0.2}, phase));
      auto both = f.config;
      both["model"][c.other] = "segue.other/1";
      CHECK_THROWS_WITH(registry().create(c.id, both.dump()),
                        Catch::Contains(std::string("model.") + c.other) &&
                            Catch::Contains("a model of another skill?"));
   }
}
