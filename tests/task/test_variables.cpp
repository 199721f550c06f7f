// Task variables (docs/manifest.md, "variables"): "$name" substitution, the "$$" escape, errors
// naming the JSON pointer, overrides, and per-demonstration set-ups in build_dataset.
#include <segue/task/checks.hpp>
#include <segue/task/dataset.hpp>
#include <segue/task/errors.hpp>
#include <segue/task/manifest.hpp>
#include <segue/task/task.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using nlohmann::json;
using segue::task::InputError;
using segue::task::load_manifest;
using segue::task::Variables;

namespace {

// A fresh folder under the temp dir for one test case.
fs::path folder(const std::string &name) {
   const fs::path dir = fs::temp_directory_path() / ("segue_test_variables_" + name);
   fs::remove_all(dir);
   fs::create_directories(dir);
   return dir;
}

void write(const fs::path &path, const std::string &text) {
   std::ofstream(path) << text;
}

// Two planar joints driven by one gripper skill whose target is the variable "goal"; one check
// whose point is a variable and whose name starts with a literal "$".
json manifest() {
   return json::parse(R"({
      "format": "segue.task",
      "variables": {"goal": [0.25, -0.5], "steps": 50, "label": "$$literal"},
      "robot": {"type": "planar", "limits": 3.0, "velocity_limit": 10.0, "joints": [{"name": "j0", "length": 1.0},
                                             {"name": "j1", "length": 1.0}]},
      "quantities": {"hand": {"geometry": "euclidean", "dim": 2, "robot": {"joints": ["j0", "j1"]}}},
      "skills": [{"name": "grip", "plugin": "segue.gripper",
                  "config": {"targets": {"t": "$goal"}}, "bind": {"joints": "hand"}}],
      "execution": {"q0": [0, 0], "steps": "$steps"},
      "checks": [{"name": "$$money", "type": "final_distance", "quantity": "hand",
                  "point": "$goal", "max": 0.01}]
   })");
}

std::string write_manifest(const fs::path &dir, const json &m) {
   const fs::path path = dir / "task.json";
   write(path, m.dump(2));
   return path.string();
}

} // namespace

TEST_CASE("variables: \"$name\" is replaced everywhere, \"$$\" is a literal \"$\"") {
   const auto dir = folder("substitute");
   const auto m = load_manifest(write_manifest(dir, manifest()));
   CHECK(m.execution.steps == 50);
   REQUIRE(m.checks.size() == 1);
   CHECK(m.checks[0].parameters->points().at(0).point == std::vector<double>{0.25, -0.5});
   CHECK(m.checks[0].name == "$money");
   CHECK(m.skills[0].config["targets"]["t"] == json::parse("[0.25, -0.5]"));
   // The definitions themselves are kept as declared ("$$literal" is a value, not a reference).
   REQUIRE(m.variables.size() == 3);
   CHECK(m.variables.at("label") == "$$literal");
   CHECK(m.variables.at("steps") == 50);
}

TEST_CASE("variables: overrides replace declared values; an undeclared name is rejected") {
   const auto        dir = folder("overrides");
   const std::string path = write_manifest(dir, manifest());
   const auto m = load_manifest(path, Variables{{"steps", 7}, {"goal", json::parse("[1, 2]")}});
   CHECK(m.execution.steps == 7);
   CHECK(m.checks[0].parameters->points().at(0).point == std::vector<double>{1.0, 2.0});
   CHECK(m.variables.at("steps") == 7);

   REQUIRE_THROWS_AS(load_manifest(path, Variables{{"stepz", 7}}), InputError);
   REQUIRE_THROWS_WITH(load_manifest(path, Variables{{"stepz", 7}}),
                       path + ": /variables: no variable 'stepz' to set (did you mean 'steps'?)");

   // A variables file reads the same values.
   write(dir / "setup.json", R"({"steps": 9})");
   const Variables file = segue::task::read_variables_file((dir / "setup.json").string());
   CHECK(load_manifest(path, file).execution.steps == 9);
}

TEST_CASE("variables: an unknown name is an error at its JSON pointer, with a did-you-mean") {
   const auto dir = folder("unknown");
   json       m = manifest();
   m["checks"][0]["point"] = "$gaol";
   const std::string path = write_manifest(dir, m);
   REQUIRE_THROWS_WITH(load_manifest(path),
                       path + ": /checks/0/point: unknown variable 'gaol' (declared in /variables: "
                              "goal, label, steps); did you mean 'goal'?");

   // No /variables at all.
   m = manifest();
   m.erase("variables");
   m["execution"]["steps"] = "$steps";
   m["checks"][0]["point"] = json::parse("[0, 0]");
   m["skills"][0]["config"]["targets"]["t"] = json::parse("[0, 0]");
   const std::string bare = write_manifest(dir, m);
   REQUIRE_THROWS_WITH(load_manifest(bare), bare + ": /execution/steps: '$steps' names a variable, "
                                                   "but the manifest declares no /variables");
}

TEST_CASE("variables: each demonstration's own variables set up its skills in build_dataset") {
   const auto dir = folder("demonstrations");
   // Both demonstrations hold the joints at 0: the gripper's desired displacement per step is
   // gain * (target - 0) = 0.5 * goal, with each demonstration's own goal.
   const std::string csv = "s,a,b\n0,0,0\n0.5,0,0\n1,0,0\n";
   write(dir / "d0.csv", csv);
   write(dir / "d1.csv", csv);
   write(dir / "d2.csv", csv);
   write(dir / "setup1.json", R"({"goal": [-1.0, 3.0]})");
   json m = manifest();
   m["training"] = json::parse(R"({
      "gain": 0.5,
      "columns": {"phase": "s", "hand": ["a", "b"]},
      "demonstrations": [{"file": "d0.csv", "variables": {"goal": [2.0, 4.0]}},
                         {"file": "d1.csv", "variables": "setup1.json"},
                         "d2.csv"]
   })");
   const std::string path = write_manifest(dir, m);
   auto              task = segue::task::load_task(path);
   REQUIRE(task.manifest.training->demonstrations.size() == 3);
   CHECK(task.manifest.training->demonstrations[0].variables.at("goal") ==
         json::parse("[2.0, 4.0]"));
   CHECK(task.manifest.training->demonstrations[1].variables.at("goal") ==
         json::parse("[-1.0, 3.0]"));
   CHECK(task.manifest.training->demonstrations[2].variables.empty());

   const auto data = segue::task::build_dataset(task);
   REQUIRE(data.z_hat.rows() == 2);
   REQUIRE(data.z_hat.cols() == 6); // 2 samples per demonstration
   const double expected[3][2] = {{1.0, 2.0}, {-0.5, 1.5}, {0.125, -0.25}};
   for (int d = 0; d < 3; ++d)
      for (int i = 0; i < 2; ++i) {
         INFO("demonstration " << d << " sample " << i);
         CHECK(data.z_hat(0, 2 * d + i) == Approx(expected[d][0]).margin(1e-12));
         CHECK(data.z_hat(1, 2 * d + i) == Approx(expected[d][1]).margin(1e-12));
      }

   // A per-demonstration variable that /variables does not declare is an error at its pointer.
   m["training"]["demonstrations"][0]["variables"] = json::parse(R"({"gaol": [0, 0]})");
   const std::string bad = write_manifest(dir, m);
   REQUIRE_THROWS_WITH(load_manifest(bad),
                       bad + ": /training/demonstrations/0/variables/gaol: 'gaol' is not declared "
                             "in /variables (goal, label, steps); did you mean 'goal'?");
}
