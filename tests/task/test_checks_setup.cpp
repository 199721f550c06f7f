// joint_limit_margin (the closest any joint comes to a limit during the run), self_distance (the
// closest two links of a planar robot come) and checks in another
// set-up than their demonstration's: a path_rmse against a demonstration made with other variables
// is skipped, with the reason reported, instead of failing.
#include "temp_dir.hpp"

#include <segue/task/checks.hpp>
#include <segue/task/errors.hpp>
#include <segue/task/manifest.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

using Catch::Matchers::Contains;
using json = nlohmann::json;
using namespace segue::task;

namespace {

// Three planar joints with limits [−1, 1], [−2, 0.5] and ±1.5; the hand quantity is their values;
// one demonstration of the hand in the default set-up (goal [0.5, 0.5]); `checks` as given.
json manifest(const json &checks) {
   return {
       {"format", "segue.task"},
       {"variables", {{"goal", {0.5, 0.5}}}},
       {"robot",
        {{"type", "planar"},
         {"limits", 1.5},
         {"velocity_limit", 10.0},
         {"joints",
          {{{"name", "a"}, {"length", 1.0}, {"limits", {-1.0, 1.0}}},
           {{"name", "b"}, {"length", 1.0}, {"limits", {-2.0, 0.5}}},
           {{"name", "c"}, {"length", 1.0}}}}}},
       {"quantities",
        {{"hand",
          {{"geometry", "euclidean"}, {"dim", 3}, {"robot", {{"joints", {"a", "b", "c"}}}}}}}},
       {"skills",
        {{{"name", "grip"},
          {"plugin", "segue.gripper"},
          {"config", {{"targets", {{"t", "$goal"}}}}},
          {"bind", {{"joints", "hand"}}}}}},
       {"training",
        {{"demonstrations", {{{"file", "demo.csv"}, {"columns", {{"hand", {"x", "y", "z"}}}}}}}}},
       {"execution", {{"q0", {0, 0, 0}}, {"steps", 3}}},
       {"checks", checks}};
}

std::string write_task(const test::TempDir &dir, const json &checks) {
   std::ofstream(dir.path() / "demo.csv") << "s,x,y,z\n0,0,0,0\n0.5,0.1,0.4,0.3\n1,0.2,-0.4,0.6\n";
   const auto path = (dir.path() / "task.json").string();
   std::ofstream(path) << manifest(checks).dump(2);
   return path;
}

// Three steps of the demonstration's joints: `b` comes within 0.1 of its upper limit 0.5 at step 1.
RunRecord run() {
   RunRecord r;
   r.phase = Eigen::Vector3d(0.0, 0.5, 1.0);
   r.q.resize(3, 3);
   r.q << 0.0, 0.0, 0.0, 0.1, 0.4, 0.3, 0.2, -0.4, 0.6;
   r.quantities = {r.q};
   r.skill_weights = Eigen::MatrixXd::Ones(3, 1);
   return r;
}

// The checks on run(), its hand moved by `offset` on every joint (another set-up's path).
std::vector<CheckOutcome> evaluate(const Manifest &m, double offset = 0.0) {
   const std::vector<CsvTable> demos{read_csv(m.training->demonstrations[0].file)};
   RunRecord                   r = run();
   r.quantities[0].array() += offset;
   return evaluate_checks(m, r, demos, {});
}

} // namespace

TEST_CASE("joint_limit_margin: the closest any joint comes to its limits", "[checks]") {
   test::TempDir dir;
   const auto    m = load_manifest(
          write_task(dir, {{{"name", "all"}, {"type", "joint_limit_margin"}, {"min", 0.05}},
                           {{"name", "strict"}, {"type", "joint_limit_margin"}, {"min", 0.2}},
                           {{"name", "a and c"},
                            {"type", "joint_limit_margin"},
                            {"joints", {"a", "c"}},
                            {"unit", "deg"}}}));
   const auto out = evaluate(m);
   REQUIRE(out.size() == 3);
   CHECK(out[0].value == Approx(0.1)); // b: 0.5 − 0.4
   CHECK(out[0].pass);
   CHECK(out[0].min_bound == 0.05);
   CHECK_FALSE(out[1].pass);
   CHECK(out[2].value == Approx(0.8 * 180.0 / std::numbers::pi)); // a: 1 − 0.2 (c: 1.5 − 0.6)
   CHECK(out[2].pass);                                            // reported only
}

TEST_CASE("joint_limit_margin: an unknown joint is named with the robot's joints", "[checks]") {
   test::TempDir dir;
   CHECK_THROWS_WITH(
       load_manifest(write_task(
           dir, {{{"name", "m"}, {"type", "joint_limit_margin"}, {"joints", {"a", "d"}}}})),
       Contains("task.json: /checks/0/joints/1: no joint 'd'") && Contains("a, b, c"));
   CHECK_THROWS_WITH(load_manifest(write_task(
                         dir, {{{"name", "m"}, {"type", "joint_limit_margin"}, {"joints", {}}}})),
                     Contains("/checks/0/joints: "));
}

TEST_CASE("path_rmse in another set-up than its demonstration's is skipped, with the reason",
          "[checks]") {
   test::TempDir dir;
   const json    checks = {
          {{"name", "path"}, {"type", "path_rmse"}, {"quantity", "hand"}, {"max", 1e-9}},
          {{"name", "margin"}, {"type", "joint_limit_margin"}, {"min", 0.05}}};
   const auto path = write_task(dir, checks);

   // The demonstration's own set-up (the declared values): the check applies and passes.
   auto same = evaluate(load_manifest(path));
   CHECK(same[0].pass);
   CHECK(same[0].skipped.empty());
   same = evaluate(load_manifest(path, {{"goal", json{0.5, 0.5}}}));
   CHECK(same[0].skipped.empty());

   // Another set-up: the run cannot follow the demonstration; skipped, not failed, and why.
   const auto other = evaluate(load_manifest(path, {{"goal", json{0.9, -0.1}}}), 0.3);
   CHECK(other[0].pass);
   CHECK_THAT(other[0].skipped,
              Contains("demonstration 0") && Contains("'goal'") && Contains("[0.9,-0.1]"));
   CHECK(other[0].value == Approx(0.3 * std::sqrt(3.0))); // still reported
   CHECK(other[1].skipped.empty()); // a check on the run alone applies everywhere

   // A demonstration made in that set-up (its own variables): the check applies again.
   json m = manifest(checks);
   m["training"]["demonstrations"][0]["variables"] = {{"goal", {0.9, -0.1}}};
   std::ofstream(path) << m.dump(2);
   const auto own = evaluate(load_manifest(path, {{"goal", json{0.9, -0.1}}}), 0.3);
   CHECK(own[0].skipped.empty());
   CHECK_FALSE(own[0].pass); // it applies, and this run does not follow it
   const auto defaults = evaluate(load_manifest(path));
   CHECK_THAT(defaults[0].skipped, Contains("[0.5,0.5]"));
}

TEST_CASE("self_distance: the closest two links that share no joint come", "[checks]") {
   test::TempDir dir;
   const json    checks = {{{"name", "folds"}, {"type", "self_distance"}, {"min", 0.3}}};
   // A chain a → b → c of unit links: a and c are the only pair. A folded square (a–c: 1), then
   // c turned a further π/4 toward the base: its end at (1 − √½, 1 − √½), 1 − √½ from a.
   json m = manifest(checks);
   m["robot"]["joints"][1]["parent"] = "a";
   m["robot"]["joints"][2]["parent"] = "b";
   write_task(dir, checks);
   std::ofstream((dir.path() / "task.json").string()) << m.dump(2);
   const auto   manifest_read = load_manifest((dir.path() / "task.json").string());
   RunRecord    r;
   const double pi = std::numbers::pi;
   r.phase = Eigen::Vector2d(0.0, 1.0);
   r.q.resize(2, 3);
   r.q << 0.0, pi / 2, pi / 2, 0.0, pi / 2, 3 * pi / 4;
   r.quantities = {r.q};
   r.skill_weights = Eigen::MatrixXd::Ones(2, 1);
   const std::vector<CsvTable> demos{read_csv(manifest_read.training->demonstrations[0].file)};
   const auto                  out = evaluate_checks(manifest_read, r, demos, {});
   CHECK(out[0].value == Approx(1.0 - std::sqrt(0.5)));
   CHECK_FALSE(out[0].pass); // 0.29 < 0.3
   r.q.row(1) << 0.0, pi / 2, pi / 2;
   CHECK(evaluate_checks(manifest_read, r, demos, {})[0].value == Approx(1.0));
}
