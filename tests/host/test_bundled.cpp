// The bundled plugins against independently computed values, and their realtime behaviour.
#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using segue::test::registry;

namespace {

constexpr double pi = std::numbers::pi;

std::vector<double>
run(segue::host::SkillInstance &skill, std::vector<double> state, double dt = 0.01) {
   std::vector<double> out(static_cast<std::size_t>(skill.info().output_size()), -99.0);
   const auto status = skill.evaluate(state.data(), static_cast<int>(state.size()), 0.5, 0.0, dt,
                                      out.data(), static_cast<int>(out.size()));
   INFO(skill.last_error());
   REQUIRE(status == SEGUE_OK);
   return out;
}

std::string skills_file(const std::string &name) {
   return std::string(SEGUE_TEST_SKILLS_DIR) + "/" + name;
}

} // namespace

TEST_CASE("gripper: drives the named target, optionally rate-limited") {
   const std::string targets = R"("targets": {
       "close": [1.5707963267948966, -1.5707963267948966, -1.0471975511965976,
                 -1.5707963267948966, 1.5707963267948966, 1.0471975511965976],
       "open":  [1.5707963267948966, -1.0471975511965976, 0.0,
                 -1.5707963267948966, 1.0471975511965976, 0.0]})";
   auto close = registry().create("segue.gripper", "{" + targets + R"(, "target": "close"})");
   REQUIRE(close->info().channels[0].dim == 6);
   const std::vector<double> q = {0.1, -0.2, 0.3, -0.4, 0.5, 0.6};
   const auto                out = run(*close, q);
   CHECK(out == std::vector<double>{pi / 2, -pi / 2, -pi / 3, -pi / 2, pi / 2, pi / 3});

   auto open_limited = registry().create(
       "segue.gripper", "{" + targets + R"(, "target": "open", "max_velocity": 2.0, "joints": 6})");
   // step = 2.0 * 0.01 = 0.02 rad: joints farther away move 0.02 toward the target; joints 2
   // and 3 are within 0.02 and land on it.
   const std::vector<double> q2 = {1.0, 0.0, 0.01, -pi / 2 + 0.005, 2.0, -0.05};
   const auto                o2 = run(*open_limited, q2);
   CHECK(o2[0] == Approx(1.02).margin(1e-15));
   CHECK(o2[1] == Approx(-0.02).margin(1e-15));
   CHECK(o2[2] == 0.0);
   CHECK(o2[3] == Approx(-pi / 2).margin(1e-15));
   CHECK(o2[4] == Approx(1.98).margin(1e-15));
   CHECK(o2[5] == Approx(-0.03).margin(1e-15));

   // A single target needs no "target" key; the joint count is inferred.
   auto single = registry().create("segue.gripper", R"({"targets": {"home": [0.25]}})");
   CHECK(run(*single, {3.0}) == std::vector<double>{0.25});
}

TEST_CASE("ds_linear: position and unit-quaternion orientation") {
   auto skill = registry().create("segue.ds_linear", R"({
       "attractor": [1.0, -2.0, 0.5], "gain": 0.25,
       "orientation": [0.0, 0.0, 0.0, 1.0], "orientation_gain": 0.3})");
   REQUIRE(skill->info().channels[1].geometry == SEGUE_GEOMETRY_UNIT_QUATERNION);
   std::mt19937                           rng(7);
   std::uniform_real_distribution<double> u(-1.0, 1.0);
   const std::array<double, 4>            target = {0.0, 0.0, 0.0, 1.0};
   for (int trial = 0; trial < 50; ++trial) {
      std::array<double, 4> q{u(rng), u(rng), u(rng), u(rng)};
      const double          n = std::hypot(q[0], q[1], std::hypot(q[2], q[3]));
      for (double &v : q)
         v /= n;
      const std::vector<double> x = {u(rng) * 3, u(rng) * 3, u(rng) * 3};
      const auto                out = run(*skill, {x[0], x[1], x[2], q[0], q[1], q[2], q[3]});
      // Position: x + k (x* - x).
      CHECK(out[0] == Approx(x[0] + 0.25 * (1.0 - x[0])).margin(1e-14));
      CHECK(out[1] == Approx(x[1] + 0.25 * (-2.0 - x[1])).margin(1e-14));
      CHECK(out[2] == Approx(x[2] + 0.25 * (0.5 - x[2])).margin(1e-14));
      // Orientation: slerp(q, ±q*, 0.3) by the textbook formula, shortest path.
      double dot = 0.0;
      for (int i = 0; i < 4; ++i)
         dot += q[i] * target[i];
      const double sign = dot < 0.0 ? -1.0 : 1.0;
      const double omega = std::acos(std::min(1.0, std::abs(dot)));
      for (int i = 0; i < 4; ++i) {
         const double expected =
             (std::sin(0.7 * omega) * q[i] + std::sin(0.3 * omega) * sign * target[i]) /
             std::sin(omega);
         CHECK(out[3 + i] == Approx(expected).margin(1e-12));
      }
   }
}

TEST_CASE("ds_linear: unit vector orientations in 2-D and 3-D") {
   auto planar = registry().create(
       "segue.ds_linear",
       R"({"attractor": [0, 0], "gain": 1, "orientation": [-1, 0], "orientation_gain": 0.5})");
   for (double theta : {0.3, 2.0, -2.5, 3.0}) {
      const auto out = run(*planar, {5.0, 6.0, std::cos(theta), std::sin(theta)});
      CHECK(out[0] == 0.0);
      CHECK(out[1] == 0.0);
      // Halfway along the shorter arc from theta to pi.
      double delta = pi - theta;
      delta = std::remainder(delta, 2 * pi);
      CHECK(out[2] == Approx(std::cos(theta + 0.5 * delta)).margin(1e-12));
      CHECK(out[3] == Approx(std::sin(theta + 0.5 * delta)).margin(1e-12));
   }

   auto sphere = registry().create(
       "segue.ds_linear", R"({"attractor": [0], "orientation": [0, 0, 1], "orientation_gain": 0.4,
                             "geometry": "unit_vector"})");
   REQUIRE(sphere->info().channels[1].dim == 3);
   const std::array<double, 3> v = {0.6, 0.0, -0.8}, t = {0.0, 0.0, 1.0};
   const auto                  out = run(*sphere, {2.0, v[0], v[1], v[2]});
   const double                omega = std::acos(v[0] * t[0] + v[1] * t[1] + v[2] * t[2]);
   for (int i = 0; i < 3; ++i)
      CHECK(out[1 + i] ==
            Approx((std::sin(0.6 * omega) * v[i] + std::sin(0.4 * omega) * t[i]) / std::sin(omega))
                .margin(1e-12));
   // Antipodal: still a unit vector, 0.4 pi away from the start.
   const auto anti = run(*sphere, {2.0, 0.0, 0.0, -1.0});
   CHECK(std::hypot(anti[1], anti[2], anti[3]) == Approx(1.0).margin(1e-12));
   CHECK(-anti[3] == Approx(std::cos(0.4 * pi)).margin(1e-12));
}

TEST_CASE("ds_linear: max_step and max_angle saturate the speed, not the convergence") {
   auto skill = registry().create(
       "segue.ds_linear",
       R"({"attractor": [1, 0, 0], "orientation": [0.7071067811865476, 0.7071067811865476, 0, 0],
           "max_step": 0.1, "max_angle": 0.2})");
   // Far away: the desired point is 0.1 toward the attractor, the orientation turns 0.2 rad about
   // x.
   auto out = run(*skill, {-1, 0, 0, 1, 0, 0, 0});
   CHECK(out[0] == Approx(-0.9).margin(1e-15));
   CHECK(out[1] == 0.0);
   CHECK(out[3] == Approx(std::cos(0.1)).margin(1e-15));
   CHECK(out[4] == Approx(std::sin(0.1)).margin(1e-15));
   // Near: within the caps, the linear DS as without them (gain 1: the attractor itself).
   out = run(*skill, {0.95, 0.01, 0, std::cos(pi / 4 - 0.05), std::sin(pi / 4 - 0.05), 0, 0});
   CHECK(out[0] == Approx(1.0).margin(1e-15));
   CHECK(out[1] == Approx(0.0).margin(1e-15));
   CHECK(out[3] == Approx(0.7071067811865476).margin(1e-12));
   CHECK(out[4] == Approx(0.7071067811865476).margin(1e-12));
   for (const char *bad : {R"("max_step": -1)", R"("max_angle": -0.1)"}) {
      INFO(bad);
      CHECK_THROWS_AS(registry().create(
                          "segue.ds_linear",
                          std::string(R"({"attractor": [0], "orientation": [1, 0], )") + bad + "}"),
                      segue::host::ConfigError);
   }
}

TEST_CASE("ds_linear_orientation: ds_linear's orientation channel alone") {
   // For every geometry, gain and speed cap, the one channel equals ds_linear's orientation output
   // (whose formulas the cases above check), and gain 1 gives the target itself.
   struct Case {
      const char         *orientation;
      std::vector<double> target;
   };
   const std::vector<Case>                cases = {{R"("orientation": [-1, 0])", {-1.0, 0.0}},
                                                   {R"("orientation": [0, 0, 1])", {0.0, 0.0, 1.0}},
                                                   {R"("orientation": [0, 0, 0, 1])", {0.0, 0.0, 0.0, 1.0}}};
   std::mt19937                           rng(3);
   std::uniform_real_distribution<double> u(-1.0, 1.0);
   for (const auto &c : cases) {
      for (const char *extra :
           {"", R"(, "orientation_gain": 0.3)", R"(, "orientation_gain": 0.5, "max_angle": 0.1)"}) {
         const std::string rest = std::string("{") + c.orientation + extra + "}";
         INFO(rest);
         auto alone = registry().create("segue.ds_linear_orientation", rest);
         auto both = registry().create("segue.ds_linear",
                                       std::string(R"({"attractor": [0], )") + (rest.c_str() + 1));
         REQUIRE(alone->info().channels.size() == 1);
         CHECK(alone->info().channels[0].name == "orientation");
         CHECK(static_cast<std::size_t>(alone->info().channels[0].dim) == c.target.size());
         CHECK(alone->info().channels[0].level == SEGUE_LEVEL_TARGET);
         for (int trial = 0; trial < 20; ++trial) {
            std::vector<double> q(c.target.size());
            double              n = 0.0;
            for (double &v : q) {
               v = u(rng);
               n += v * v;
            }
            for (double &v : q)
               v /= std::sqrt(n);
            std::vector<double> state = {0.5};
            state.insert(state.end(), q.begin(), q.end());
            const auto expected = run(*both, state);
            const auto out = run(*alone, q);
            // A quaternion target is reached on the shorter path: q* or -q* (the same rotation).
            double dot = 0.0;
            for (std::size_t i = 0; i < q.size(); ++i)
               dot += out[i] * c.target[i];
            const double sign = q.size() == 4 && dot < 0.0 ? -1.0 : 1.0;
            for (std::size_t i = 0; i < q.size(); ++i) {
               CHECK(out[i] == expected[1 + i]);
               if (*extra == '\0')
                  CHECK(out[i] == Approx(sign * c.target[i]).margin(1e-12));
            }
         }
      }
   }
   auto skill = registry().create("segue.ds_linear_orientation", R"({"orientation": [0, 1]})");
   std::vector<double>       out(2);
   const std::vector<double> zero = {0.0, 0.0};
   CHECK(skill->evaluate(zero.data(), 2, 0.5, 0.0, 0.01, out.data(), 2) ==
         SEGUE_ERR_INVALID_ARGUMENT);
   CHECK(std::string(skill->last_error())
             .find("segue.ds_linear_orientation: the orientation state has zero "
                   "norm") != std::string::npos);
}

TEST_CASE("ds_mlp: the pick and place networks reproduce the reference outputs to 1e-12") {
   const std::array<std::string, 2> networks = {"pick_ds_mlp.json", "place_ds_mlp.json"};
   const std::array<double, 4>      goals = {-8.5, 2.5, 0.0, -9.5};
   const std::array<double, 4>      orientations = {-1.0, 0.0, 0.0, -1.0};
   std::array<std::unique_ptr<segue::host::SkillInstance>, 2> skill, raw;
   for (int k = 0; k < 2; ++k) {
      const std::string common = R"("network_file": ")" + skills_file(networks[k]) +
                                 R"(", "goal": [)" + std::to_string(goals[2 * k]) + ", " +
                                 std::to_string(goals[2 * k + 1]) + R"(], "orientation": [)" +
                                 std::to_string(orientations[2 * k]) + ", " +
                                 std::to_string(orientations[2 * k + 1]) + "]";
      skill[k] = registry().create("segue.ds_mlp", "{" + common + "}");
      // speed 1: desired - x is the raw MLP output.
      raw[k] = registry().create("segue.ds_mlp", "{" + common + R"(, "speed": 1.0})");
   }
   REQUIRE(skill[0]->info().channels[1].geometry == SEGUE_GEOMETRY_UNIT_VECTOR);

   std::ifstream csv(std::string(SEGUE_TEST_DATA_DIR) + "/ds_mlp_reference_outputs.csv");
   REQUIRE(csv);
   std::string line;
   std::getline(csv, line);
   REQUIRE(line == "skill,step,x,y,mlp_out_x,mlp_out_y,desired_x,desired_y");
   int    rows = 0;
   double worst = 0.0;
   while (std::getline(csv, line)) {
      std::stringstream   ss(line);
      std::vector<double> v;
      for (std::string cell; std::getline(ss, cell, ',');)
         v.push_back(std::stod(cell));
      REQUIRE(v.size() == 8);
      const int  k = static_cast<int>(v[0]);
      const auto out = run(*skill[k], {v[2], v[3], 1.0, 0.0});
      const auto mlp = run(*raw[k], {v[2], v[3], 1.0, 0.0});
      worst = std::max({worst, std::abs(out[0] - v[6]), std::abs(out[1] - v[7])});
      CHECK(std::abs(out[0] - v[6]) <= 1e-12);
      CHECK(std::abs(out[1] - v[7]) <= 1e-12);
      CHECK(std::abs((mlp[0] - v[2]) - v[4]) <= 1e-12);
      CHECK(std::abs((mlp[1] - v[3]) - v[5]) <= 1e-12);
      CHECK(out[2] == orientations[2 * k]);
      CHECK(out[3] == orientations[2 * k + 1]);
      ++rows;
   }
   CHECK(rows == 800);
   INFO("largest deviation " << worst);
}

TEST_CASE("ds_mlp: an inline network equals the same network from a file") {
   std::ifstream  file(skills_file("pick_ds_mlp.json"));
   nlohmann::json network = nlohmann::json::parse(file);
   nlohmann::json config = {{"goal", {-8.5, 2.5}}, {"orientation", {0.0, 0.0, 0.0, 1.0}}};
   config["network"] = network;
   auto inline_net = registry().create("segue.ds_mlp", config.dump());
   config.erase("network");
   config["network_file"] = skills_file("pick_ds_mlp.json");
   auto from_file = registry().create("segue.ds_mlp", config.dump());
   REQUIRE(inline_net->info().channels[1].geometry == SEGUE_GEOMETRY_UNIT_QUATERNION);
   const std::vector<double> state = {-3.0, 4.0, 1.0, 0.0, 0.0, 0.0};
   CHECK(run(*inline_net, state) == run(*from_file, state));
}

TEST_CASE("bundled plugins do not allocate in evaluate") {
   segue::test::CountingScope creating;
   auto                       gripper =
       registry().create("segue.gripper", R"({"targets": {"a": [1, 2, 3]}, "max_velocity": 1})");
   auto linear = registry().create("segue.ds_linear",
                                   R"({"attractor": [1, 2], "orientation": [1, 0, 0, 0]})");
   auto mlp = registry().create("segue.ds_mlp",
                                R"({"network_file": ")" + skills_file("place_ds_mlp.json") +
                                    R"(", "goal": [0, -9.5], "orientation": [0, -1]})");
   // The counter sees allocations made inside the plugins (they parse JSON in create).
   REQUIRE(creating.count() > 10);

   std::array<double, 8>      out{};
   const double               g_state[3] = {0.0, 0.0, 0.0};
   const double               l_state[6] = {0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
   const double               m_state[4] = {1.0, 2.0, 0.0, 1.0};
   segue::test::CountingScope evaluating;
   for (int i = 0; i < 100; ++i) {
      const double phase = i / 99.0;
      REQUIRE(gripper->evaluate(g_state, 3, phase, i * 0.01, 0.01, out.data(), 3) == SEGUE_OK);
      REQUIRE(linear->evaluate(l_state, 6, phase, i * 0.01, 0.01, out.data(), 6) == SEGUE_OK);
      REQUIRE(mlp->evaluate(m_state, 4, phase, i * 0.01, 0.01, out.data(), 4) == SEGUE_OK);
   }
   CHECK(evaluating.count() == 0);
}
