// The motion checks (tilt_duration, mean_squared_jerk, velocity_dips, transitions), lower bounds
// (`min`) and grasp_window's side / arrival options, on hand-made runs whose answers are known by
// construction.
#include <segue/task/checks.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

using segue::Geometry;
using segue::task::CheckOutcome;
using segue::task::Manifest;
using segue::task::RunRecord;
using json = nlohmann::json;

namespace {

constexpr double pi = std::numbers::pi;

// Quantities: "pos" (euclidean 1-D), "ori" (unit quaternion), "grip" (euclidean 1-D); skills a, b,
// c.
Manifest manifest_with(const std::vector<json> &checks) {
   Manifest m;
   m.file = "task.json";
   for (const auto &[name, geometry, dim] :
        {std::tuple{"pos", Geometry::euclidean, 1}, std::tuple{"ori", Geometry::unit_quaternion, 4},
         std::tuple{"grip", Geometry::euclidean, 1}}) {
      segue::task::QuantityEntry q;
      q.spec.name = name;
      q.spec.geometry = geometry;
      q.spec.dim = dim;
      q.pointer = std::string("/quantities/") + name;
      m.quantities.push_back(std::move(q));
   }
   m.skills.resize(3);
   m.skills[0].name = "a";
   m.skills[1].name = "b";
   m.skills[2].name = "c";
   for (std::size_t i = 0; i < checks.size(); ++i)
      m.checks.push_back(segue::task::parse_check(
          segue::task::JsonNode(checks[i], m.file, "/checks/" + std::to_string(i)), m));
   return m;
}

// A run of the given positions (1-D); orientation identity, grip 0, all skill weights 0.
RunRecord run_of(const std::vector<double> &pos, double dt = 0.01) {
   const int n = int(pos.size());
   RunRecord r;
   r.dt = dt;
   r.phase = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
   r.q = Eigen::MatrixXd::Zero(n, 1);
   Eigen::MatrixXd x(n, 1), ori(n, 4);
   for (int t = 0; t < n; ++t) {
      x(t, 0) = pos[std::size_t(t)];
      ori.row(t) << 1, 0, 0, 0;
   }
   r.quantities = {x, ori, Eigen::MatrixXd::Zero(n, 1)};
   r.skill_weights = Eigen::MatrixXd::Zero(n, 3);
   return r;
}

// A check as written in a manifest.
json check(std::string name, std::string type, std::string quantity) {
   json c = {{"name", name}, {"type", type}};
   if (!quantity.empty())
      c["quantity"] = quantity;
   return c;
}

std::vector<CheckOutcome> evaluate(const Manifest &m, const RunRecord &r) {
   return segue::task::evaluate_checks(m, r, {}, {});
}

// Rotation by `deg` about the world y axis, as (w, x, y, z).
Eigen::RowVector4d about_y(double deg) {
   const double h = deg * pi / 360.0;
   return {std::cos(h), 0.0, std::sin(h), 0.0};
}

} // namespace

TEST_CASE("checks: tilt_duration is the longest contiguous time at or above the threshold") {
   // Tilt of the frame's z axis from the world z axis: 0, 30, 70, 80, 20, 65, 70, 75, 90, 10 deg.
   // Runs at >= 60 deg: steps 2-3 (2 steps) and 5-8 (4 steps): 4 steps of dt = 0.5 s.
   const std::vector<double> tilt{0, 30, 70, 80, 20, 65, 70, 75, 90, 10};
   RunRecord                 r = run_of(std::vector<double>(tilt.size(), 0.0), 0.5);
   for (std::size_t t = 0; t < tilt.size(); ++t)
      r.quantities[1].row(Eigen::Index(t)) = about_y(tilt[t]);
   auto c = check("tilt", "tilt_duration", "ori");
   c["axis"] = {0, 0, 1};
   c["reference"] = {0, 0, 1};
   c["threshold"] = 60.0;
   c["min"] = 1.5;
   c["max"] = 2.5;
   auto out = evaluate(manifest_with({c}), r);
   REQUIRE(out.size() == 1);
   CHECK(out[0].value == Approx(2.0).margin(1e-12));
   CHECK(out[0].pass);
   REQUIRE(out[0].min_bound);
   CHECK(*out[0].min_bound == 1.5);

   // The lower bound fails the check: a longer pour is required.
   c["min"] = 2.5;
   c.erase("max");
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(2.0).margin(1e-12));
   CHECK_FALSE(out[0].pass);

   // Another axis: the frame's x axis starts horizontal (90 deg from world z) and tilts towards
   // -z (rotation about +y by a takes x to (cos a, 0, -sin a)): angle from z = 90 + a >= 60 always.
   c["axis"] = {1, 0, 0};
   c.erase("min");
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(5.0).margin(1e-12));
   // ... measured from -x instead: angle = a, the same runs as the z axis from z.
   c["reference"] = {-1, 0, 0};
   c["axis"] = {-1, 0, 0};
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(2.0).margin(1e-12));
   // Threshold exactly met (>= counts): 90 deg at step 8 only.
   c["axis"] = {0, 0, 1};
   c["reference"] = {0, 0, 1};
   c["threshold"] = 90.0 - 1e-9;
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(0.5).margin(1e-12));
}

TEST_CASE("checks: mean_squared_jerk of x = t^3 is 6^2 = 36") {
   const double        dt = 0.1;
   std::vector<double> x;
   for (int t = 0; t < 8; ++t)
      x.push_back(std::pow(t * dt, 3));
   auto c = check("jerk", "mean_squared_jerk", "pos");
   c["max"] = 36.0 + 1e-6;
   c["min"] = 36.0 - 1e-6;
   const auto out = evaluate(manifest_with({c}), run_of(x, dt));
   REQUIRE(out.size() == 1);
   CHECK(out[0].value == Approx(36.0).epsilon(1e-9));
   CHECK(out[0].pass);

   // A quadratic has no jerk; the lower bound then fails.
   std::vector<double> q;
   for (int t = 0; t < 8; ++t)
      q.push_back(std::pow(t * dt, 2));
   const auto flat = evaluate(manifest_with({c}), run_of(q, dt));
   CHECK(flat[0].value == Approx(0.0).margin(1e-6));
   CHECK_FALSE(flat[0].pass);

   // Fewer than 4 steps: no third difference, NaN, fails.
   const auto short_run = evaluate(manifest_with({c}), run_of({0, 1, 2}, dt));
   CHECK(std::isnan(short_run[0].value));
   CHECK_FALSE(short_run[0].pass);
}

TEST_CASE("checks: velocity_dips counts pauses inside the motion") {
   // Speeds (per-step displacements): 0 0 | 1 1 | 0 0 | 1 | 0.02 | 1 1 | 0 0 (peak 1, fraction
   // 0.05: below 0.05). Leading stillness (not started) and trailing stillness (motion ended) do
   // not count; the pause at steps 4-5 and the dip to 0.02 at step 7 do: 2.
   const std::vector<double> v{0, 0, 1, 1, 0, 0, 1, 0.02, 1, 1, 0, 0};
   std::vector<double>       x{0.0};
   for (double s : v)
      x.push_back(x.back() + s);
   RunRecord r = run_of(x);
   auto      c = check("dips", "velocity_dips", "pos");
   c["fraction"] = 0.05;
   c["max"] = 1.0;
   auto out = evaluate(manifest_with({c}), r);
   REQUIRE(out.size() == 1);
   CHECK(out[0].value == 2.0);
   CHECK_FALSE(out[0].pass);

   // A larger fraction: 0.5 still makes the same two pauses.
   c["fraction"] = 0.5;
   CHECK(evaluate(manifest_with({c}), r)[0].value == 2.0);
   // A smaller one: 0.01 leaves only the full stop.
   c["fraction"] = 0.01;
   CHECK(evaluate(manifest_with({c}), r)[0].value == 1.0);

   // With skills: a pause counts only when the dominant listed skill changes across it. Speed[t]
   // is the motion of step t + 1 (weights row t + 1). Skill a dominates rows 0-6, b from row 7 on:
   // the first pause (speeds 4-5, rows 5-6, then moving at speed 6 = row 7) hands a → b and counts;
   // the dip at speed 7 (row 8, b) → speed 8 (row 9, b) does not.
   c["fraction"] = 0.05;
   c["skills"] = {"a", "b"};
   for (int t = 0; t < r.steps(); ++t) {
      r.skill_weights(t, 0) = t <= 6 ? 1.0 : 0.0;
      r.skill_weights(t, 1) = t <= 6 ? 0.0 : 1.0;
   }
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == 1.0);
   CHECK(out[0].pass);
   // Skill c is not listed: its weight does not make it dominant.
   r.skill_weights.col(2).setConstant(5.0);
   CHECK(evaluate(manifest_with({c}), r)[0].value == 1.0);

   // No motion at all: 0 dips.
   const auto still = evaluate(manifest_with({c}), run_of(std::vector<double>(6, 1.0)));
   CHECK(still[0].value == 0.0);
}

TEST_CASE("checks: transitions is the largest error of the hand-over phases") {
   // 11 steps, phase 0, 0.1, ..., 1. a → b at row 3 (b reaches a), b → c at row 7.
   RunRecord r = run_of(std::vector<double>(11, 0.0));
   for (int t = 0; t < 11; ++t) {
      r.skill_weights(t, 0) = t < 3 ? 1.0 : 0.0;
      r.skill_weights(t, 1) = t < 3 ? 0.0 : (t < 7 ? 1.0 : 0.2);
      r.skill_weights(t, 2) = t < 7 ? 0.0 : 0.8;
   }
   auto c = check("handovers", "transitions", "");
   c["skills"] = {"a", "b", "c"};
   c["expected"] = {0.25, 0.7};
   c["max"] = 0.06;
   c["min"] = 0.01;
   auto out = evaluate(manifest_with({c}), r);
   REQUIRE(out.size() == 1);
   CHECK(out[0].value == Approx(0.05).margin(1e-12)); // |0.3 - 0.25| vs |0.7 - 0.7|
   CHECK(out[0].pass);

   c["expected"] = {0.3, 0.5};
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(0.2).margin(1e-12));
   CHECK_FALSE(out[0].pass);

   // The exact match is below the lower bound: fails.
   c["expected"] = {0.3, 0.7};
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(0.0).margin(1e-12));
   CHECK_FALSE(out[0].pass);

   // A hand-over that never happens: NaN, fails.
   c["skills"] = {"a", "b", "c"};
   r.skill_weights.col(2).setZero();
   out = evaluate(manifest_with({c}), r);
   CHECK(std::isnan(out[0].value));
   CHECK_FALSE(out[0].pass);
}

TEST_CASE("checks: grasp_window sides and arrivals within a radius") {
   // pos visits 0 twice: arrivals within radius 0.5 of 0 at steps 2-3 and 7-9. grip is 1 only at
   // step 3 and 0 elsewhere, except 2 at step 5 (between the arrivals).
   RunRecord r = run_of({3, 1, 0.4, 0.2, 1, 2, 1, 0.3, 0.0, 0.1, 2});
   r.quantities[2].setZero();
   r.quantities[2](3, 0) = 1.0;
   r.quantities[2](5, 0) = 2.0;
   json c = check("grip", "grasp_window", "grip");
   c["target"] = json::array({1.0});
   c["tolerance"] = 0.1;
   c["near"]["quantity"] = "pos";
   c["near"]["point"] = json::array({0.0});
   c["near"]["radius"] = 0.5;

   // within the first arrival (steps 2-3): grip hits 1 at step 3 → 0.
   c["near"]["when"] = "first";
   c["side"] = "within";
   auto out = evaluate(manifest_with({c}), r);
   REQUIRE(out.size() == 1);
   CHECK(out[0].value == Approx(0.0).margin(1e-12));
   CHECK(out[0].pass);
   CHECK(*out[0].bound == 0.1);

   // within the last arrival (steps 7-9): grip 0 there → 1.
   c["near"]["when"] = "last";
   out = evaluate(manifest_with({c}), r);
   CHECK(out[0].value == Approx(1.0).margin(1e-12));
   CHECK_FALSE(out[0].pass);

   // before the first arrival (step 2), window 2: steps 0-2 → 1; after it: steps 2-4 → 0.
   c["near"]["when"] = "first";
   c["window"] = 2;
   c["side"] = "before";
   CHECK(evaluate(manifest_with({c}), r)[0].value == Approx(1.0).margin(1e-12));
   c["side"] = "after";
   CHECK(evaluate(manifest_with({c}), r)[0].value == Approx(0.0).margin(1e-12));
   // after the last arrival (step 7), window 2: steps 7-9, grip 0 → 1; around it: 5-9, grip 2 at 5
   // → min(|2 - 1|, |0 - 1|) = 1.
   c["near"]["when"] = "last";
   c["side"] = "after";
   CHECK(evaluate(manifest_with({c}), r)[0].value == Approx(1.0).margin(1e-12));
   c["side"] = "around";
   c["window"] = 3; // steps 4-10: grip 0 or 2 → 1
   CHECK(evaluate(manifest_with({c}), r)[0].value == Approx(1.0).margin(1e-12));
   c["window"] = 4; // steps 3-11: includes step 3 → 0
   CHECK(evaluate(manifest_with({c}), r)[0].value == Approx(0.0).margin(1e-12));

   // closest approach (step 8, pos 0) around ±1: steps 7-9 → 1.
   c["near"]["when"] = "closest";
   c["window"] = 1;
   CHECK(evaluate(manifest_with({c}), r)[0].value == Approx(1.0).margin(1e-12));

   // Never within the radius: NaN, fails.
   c["near"]["when"] = "first";
   c["side"] = "within";
   c["near"]["point"] = json::array({10.0});
   out = evaluate(manifest_with({c}), r);
   CHECK(std::isnan(out[0].value));
   CHECK_FALSE(out[0].pass);
}
