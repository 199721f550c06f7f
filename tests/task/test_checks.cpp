// Task checks on a hand-made run whose answers are known by construction, and the per-step
// displacement a skill output asks for on each geometry and level.
#include <segue/geometry/manifold.hpp>
#include <segue/task/checks.hpp>
#include <segue/task/dataset.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

using segue::Geometry;
using segue::Level;
using segue::task::CheckOutcome;
using segue::task::CsvTable;
using segue::task::Manifest;
using segue::task::RunRecord;
using json = nlohmann::json;

namespace {

constexpr double pi = std::numbers::pi;

// The check /checks/N as the manifest reader reads it.
segue::task::Check parsed(const json &check, const Manifest &m, std::size_t n = 0) {
   return segue::task::parse_check(
       segue::task::JsonNode(check, m.file, "/checks/" + std::to_string(n)), m);
}

Manifest manifest_with(const std::vector<json> &checks) {
   Manifest m;
   m.file = "task.json";
   for (const auto &[name, geometry] :
        {std::pair{"pos", Geometry::euclidean}, std::pair{"ori", Geometry::unit_vector},
         std::pair{"grip", Geometry::euclidean}}) {
      segue::task::QuantityEntry q;
      q.spec.name = name;
      q.spec.geometry = geometry;
      q.spec.dim = 2;
      q.pointer = std::string("/quantities/") + name;
      m.quantities.push_back(std::move(q));
   }
   m.skills.resize(2);
   m.skills[0].name = "reach";
   m.skills[1].name = "close";
   for (std::size_t i = 0; i < checks.size(); ++i)
      m.checks.push_back(parsed(checks[i], m, i));
   return m;
}

// Five steps. pos passes closest to (0, 0) at step 2 (distance 0.1) and ends at (3, 4); ori turns
// from 0° to 40° in 10° steps; grip closes to (1, 1) only at step 4.
RunRecord record() {
   RunRecord r;
   r.phase = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
   r.q = Eigen::MatrixXd::Zero(5, 1);
   Eigen::MatrixXd pos(5, 2), ori(5, 2), grip(5, 2);
   pos << 2, 0, 1, 0, 0.1, 0, 1, 2, 3, 4;
   for (int t = 0; t < 5; ++t) {
      const double a = 10.0 * t * pi / 180.0;
      ori.row(t) << std::cos(a), std::sin(a);
   }
   grip << 0, 0, 0.2, 0.2, 0.5, 0.5, 0.8, 0.85, 1.0, 1.02;
   r.quantities = {pos, ori, grip};
   r.skill_weights = Eigen::MatrixXd::Zero(5, 2);
   return r;
}

// A check as written in a manifest: `point` is "point" or (final_within, grasp_window) "target".
json check(std::string name, std::string type, std::string quantity, std::vector<double> point) {
   json c = {{"name", name}, {"type", type}};
   if (!quantity.empty())
      c["quantity"] = quantity;
   if (!point.empty())
      c[type == "final_within" || type == "grasp_window" ? "target" : "point"] = point;
   return c;
}

std::vector<CheckOutcome> evaluate(const Manifest &m, const RunRecord &r) {
   return segue::task::evaluate_checks(m, r, {}, {});
}

} // namespace

TEST_CASE("checks: min_distance is the closest approach, final_distance the last (or given) step") {
   auto min = check("closest", "min_distance", "pos", {0, 0});
   min["max"] = 0.1;
   auto final = check("end", "final_distance", "pos", {0, 0});
   final["max"] = 4.9; // the end is 5 away
   auto at = check("at1", "final_distance", "pos", {0, 0});
   at["step"] = 1;
   const auto out = evaluate(manifest_with({min, final, at}), record());
   REQUIRE(out.size() == 3);
   CHECK(out[0].name == "closest");
   CHECK(out[0].value == Approx(0.1));
   CHECK(out[0].pass); // value == bound passes
   CHECK(out[1].value == Approx(5.0));
   CHECK(out[1].bound == 4.9);
   CHECK_FALSE(out[1].pass);
   CHECK(out[2].value == Approx(1.0));
   CHECK_FALSE(out[2].bound.has_value());
   CHECK(out[2].pass); // reported only
}

TEST_CASE("checks: distances on a unit geometry are geodesic, in degrees on request") {
   auto rad = check("ori", "final_distance", "ori", {1, 0});
   auto deg = rad;
   deg["name"] = "ori_deg";
   deg["unit"] = "deg";
   deg["max"] = 39.0;
   auto closest = check("ori_min_deg", "min_distance", "ori", {0, 1}); // 90°: closest is 40° → 50°
   closest["unit"] = "deg";
   const auto out = evaluate(manifest_with({rad, deg, closest}), record());
   CHECK(out[0].value == Approx(40.0 * pi / 180.0));
   CHECK(out[1].value == Approx(40.0));
   CHECK_FALSE(out[1].pass);
   CHECK(out[2].value == Approx(50.0));
}

TEST_CASE(
    "checks: final_within takes the worst coordinate and defaults its bound to the tolerance") {
   auto within = check("release", "final_within", "grip", {1, 1});
   within["tolerance"] = 0.03;
   auto tight = within;
   tight["name"] = "tight";
   tight["tolerance"] = 0.01;
   auto earlier = within;
   earlier["name"] = "earlier";
   earlier["step"] = 3; // (0.8, 0.85): worst is 0.2
   const auto out = evaluate(manifest_with({within, tight, earlier}), record());
   CHECK(out[0].value == Approx(0.02));
   CHECK(out[0].bound == 0.03);
   CHECK(out[0].pass);
   CHECK_FALSE(out[1].pass);
   CHECK(out[2].value == Approx(0.2));
   CHECK_FALSE(out[2].pass);
}

TEST_CASE("checks: grasp_window looks only within ± window steps of the closest approach") {
   auto grasp = check("grasp", "grasp_window", "grip", {1, 1});
   grasp["near"]["quantity"] = "pos";
   grasp["near"]["point"] = {0, 0}; // closest at step 2
   grasp["tolerance"] = 0.05;
   grasp["window"] = 1; // steps 1..3: best is step 3 (worst coordinate 0.2)
   auto wide = grasp;
   wide["name"] = "wide";
   wide["window"] = 2; // steps 0..4: step 4 (0.02)
   auto elsewhere = grasp;
   elsewhere["name"] = "elsewhere";
   elsewhere["near"]["point"] = {3,
                                 4}; // closest at the last step: the window is clipped at the end
   const auto out = evaluate(manifest_with({grasp, wide, elsewhere}), record());
   CHECK(out[0].value == Approx(0.2));
   CHECK(out[0].bound == 0.05);
   CHECK_FALSE(out[0].pass);
   CHECK(out[1].value == Approx(0.02));
   CHECK(out[1].pass);
   CHECK(out[2].value == Approx(0.02));
   CHECK(out[2].pass);
}

TEST_CASE("checks: a step the run never reached gives no value and fails") {
   auto late = check("late", "final_distance", "pos", {0, 0});
   late["step"] = 5; // steps are 0..4
   auto within = check("within", "final_within", "grip", {1, 1});
   within["step"] = 7;
   const auto out = evaluate(manifest_with({late, within}), record());
   CHECK(std::isnan(out[0].value));
   CHECK_FALSE(out[0].pass); // even without a bound
   CHECK(std::isnan(out[1].value));
   CHECK_FALSE(out[1].pass);

   RunRecord empty = record();
   empty.phase.resize(0);
   const auto none = evaluate(manifest_with({check("any", "min_distance", "pos", {0, 0})}), empty);
   CHECK(std::isnan(none[0].value));
   CHECK_FALSE(none[0].pass);
}

TEST_CASE("checks: weight_rmse and path_rmse compare with the demonstration row by row") {
   Manifest                        m = manifest_with({});
   segue::task::TrainingEntry      training;
   segue::task::DemonstrationEntry demo;
   demo.columns["pos"] = {"px", "py"};
   training.demonstrations.push_back(demo);
   m.training = training;

   CsvTable table;
   table.file = "demo.csv";
   table.columns = {"s", "px", "py", "w_reach", "w_close"};
   table.rows.resize(5, 5);
   const RunRecord r = record();
   table.rows.col(0) = r.phase;
   table.rows.middleCols(1, 2) = r.quantities[0];
   table.rows(4, 1) += 3.0; // the demonstration's last point is 3 away: rmse sqrt(9 / 5)
   table.rows.col(3).setConstant(1.0);
   table.rows.col(4).setConstant(0.0);

   Eigen::MatrixXd learned(5, 2);
   learned.col(0).setConstant(1.0);
   learned.col(1) << 0, 0, 0, 0, 0.4; // one of ten entries off by 0.4: rmse sqrt(0.16 / 10)

   auto weights = check("w", "weight_rmse", "", {});
   weights["columns"] = {{"reach", "w_reach"}, {"close", "w_close"}};
   weights["max"] = 0.2;
   auto path = check("path", "path_rmse", "pos", {});
   path["max"] = 1.0;
   m.checks = {parsed(weights, m, 0), parsed(path, m, 1)};
   const auto out = segue::task::evaluate_checks(m, r, {table}, {learned});
   CHECK(out[0].value == Approx(std::sqrt(0.16 / 10.0)));
   CHECK(out[0].pass);
   CHECK(out[1].value == Approx(std::sqrt(9.0 / 5.0)));
   CHECK_FALSE(out[1].pass);

   // only the reach column compared: all equal
   weights["columns"] = {{"reach", "w_reach"}};
   m.checks[0] = parsed(weights, m, 0);
   CHECK(segue::task::evaluate_checks(m, r, {table}, {learned})[0].value == 0.0);
}

// ---- desired_displacement -----------------------------------------------------------------------

namespace {

segue::BlendLayout::Channel channel(Level level) {
   segue::BlendLayout::Channel c{};
   c.level = level;
   return c;
}

Eigen::VectorXd displacement(Geometry        g,
                             Level           level,
                             Eigen::VectorXd current,
                             Eigen::VectorXd output,
                             int             tangent,
                             double          gain = 0.1,
                             double          dt = 0.01) {
   Eigen::VectorXd out = Eigen::VectorXd::Constant(tangent, 99.0);
   segue::task::desired_displacement(channel(level), g, current, output, gain, dt, out);
   return out;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
   Eigen::VectorXd out(long(v.size()));
   long            i = 0;
   for (double x : v)
      out[i++] = x;
   return out;
}

} // namespace

TEST_CASE("desired_displacement: target level is gain · Log_current(target) on every geometry") {
   const double gain = 0.1;
   SECTION("euclidean") {
      const auto d =
          displacement(Geometry::euclidean, Level::target, vec({1, 2, 3}), vec({2, 0, 3}), 3);
      CHECK(d.isApprox(gain * vec({1, -2, 0})));
   }
   SECTION("unit vector in the plane: the signed angle") {
      const double a = 0.7;
      const auto   ccw = displacement(Geometry::unit_vector, Level::target, vec({1, 0}),
                                      vec({std::cos(a), std::sin(a)}), 1);
      CHECK(ccw[0] == Approx(gain * a));
      const auto cw =
          displacement(Geometry::unit_vector, Level::target, vec({0, 1}), vec({1, 0}), 1);
      CHECK(cw[0] == Approx(-gain * pi / 2));
   }
   SECTION("unit vector in space: the rotation vector") {
      const auto d =
          displacement(Geometry::unit_vector, Level::target, vec({1, 0, 0}), vec({0, 1, 0}), 3);
      CHECK(d.isApprox(gain * vec({0, 0, pi / 2})));
   }
   SECTION("unit quaternion: the rotation vector, on the shortest path") {
      const double          a = 0.5;
      const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 2) / 3.0;
      Eigen::VectorXd       q(4);
      q << std::cos(a / 2), std::sin(a / 2) * n;
      const auto identity = vec({1, 0, 0, 0});
      const auto d = displacement(Geometry::unit_quaternion, Level::target, identity, q, 3);
      CHECK(d.isApprox(gain * a * Eigen::VectorXd(n)));
      const auto antipodal =
          displacement(Geometry::unit_quaternion, Level::target, identity, -q, 3);
      CHECK(antipodal.isApprox(d));
   }
   SECTION("already there: zero") {
      const auto d =
          displacement(Geometry::unit_vector, Level::target, vec({0, 1}), vec({0, 1}), 1);
      CHECK(std::abs(d[0]) < 1e-15);
   }
}

TEST_CASE("desired_displacement: velocity level is dt · v, whatever the state, on every geometry") {
   const double dt = 0.01;
   CHECK(displacement(Geometry::euclidean, Level::velocity, vec({5, 5}), vec({1, -3}), 2)
             .isApprox(dt * vec({1, -3})));
   CHECK(displacement(Geometry::unit_vector, Level::velocity, vec({0, 1}), vec({2}), 1)
             .isApprox(dt * vec({2})));
   CHECK(displacement(Geometry::unit_vector, Level::velocity, vec({0, 0, 1}), vec({1, 2, 0}), 3)
             .isApprox(dt * vec({1, 2, 0})));
   CHECK(displacement(Geometry::unit_quaternion, Level::velocity, vec({0, 1, 0, 0}),
                      vec({0.5, 0, -1}), 3)
             .isApprox(dt * vec({0.5, 0, -1})));
}

TEST_CASE("geodesic distance of long euclidean vectors (e.g. 16 joints) and of unit geometries") {
   Eigen::VectorXd a = Eigen::VectorXd::Zero(16), b = Eigen::VectorXd::Constant(16, 0.5);
   CHECK(segue::distance(segue::Geometry::euclidean, a, b) == Approx(2.0));
   Eigen::VectorXd u(2), v(2);
   u << 1.0, 0.0;
   v << 0.0, -1.0;
   CHECK(segue::distance(segue::Geometry::unit_vector, u, v) == Approx(std::acos(-1.0) / 2));
   Eigen::VectorXd p(4), q(4);
   p << 1.0, 0.0, 0.0, 0.0;
   q << std::cos(0.3), std::sin(0.3), 0.0, 0.0; // a rotation of 0.6 rad about x
   CHECK(segue::distance(segue::Geometry::unit_quaternion, p, q) == Approx(0.6));
}
