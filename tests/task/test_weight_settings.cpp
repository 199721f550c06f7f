// The manifest's learning settings (/weights type, activation, coupling; /training loss, schedule,
// solver): read once into the libraries' enums, old spellings accepted, unknown names refused with
// the message naming the pointer; and the fingerprint still naming phase_table "baseline".
#include <segue/task/errors.hpp>
#include <segue/task/manifest.hpp>
#include <segue/task/model_file.hpp>
#include <segue/task/task.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;
using segue::task::InputError;
using segue::task::load_manifest;
using namespace segue;

namespace {

// Two planar joints driven by one gripper skill, a demonstration file (not read by the manifest
// reader) and the given /weights and /training settings.
std::string write_manifest(const std::string &name, const json &weights, const json &training) {
   json m = json::parse(R"({
      "format": "segue.task",
      "robot": {"type": "planar", "limits": 3.0, "velocity_limit": 10.0,
                "joints": [{"name": "j0", "length": 1.0}, {"name": "j1", "length": 1.0}]},
      "quantities": {"hand": {"geometry": "euclidean", "dim": 2, "robot": {"joints": ["j0", "j1"]}}},
      "skills": [{"name": "grip", "plugin": "segue.gripper",
                  "config": {"targets": {"t": [0.25, -0.5]}}, "bind": {"joints": "hand"}}],
      "training": {"demonstrations": ["demo.csv"], "columns": {"hand": ["x", "y"]}},
      "execution": {"q0": [0, 0], "steps": 10}
   })");
   m["weights"] = weights;
   m["training"].update(training);
   const fs::path dir = fs::temp_directory_path() / ("segue_test_weight_settings_" + name);
   fs::remove_all(dir);
   fs::create_directories(dir);
   const fs::path path = dir / "task.json";
   std::ofstream(path) << m.dump(2);
   return path.string();
}

std::string error_of(const json &weights, const json &training = json::object()) {
   const auto path = write_manifest("error", weights, training);
   try {
      load_manifest(path);
   } catch (const InputError &e) {
      const std::string what = e.what();
      return what.substr(path.size() + 2); // without "FILE: "
   }
   return "no error";
}

} // namespace

TEST_CASE("manifest: the learning settings are read into the libraries' enums") {
   const auto m = load_manifest(
       write_manifest("all", {{"type", "full"}, {"activation", "tanh"}, {"coupling", "groups"}},
                      {{"loss", "reference"}, {"schedule", "step"}, {"solver", "qp"}}));
   CHECK(m.weights.type == weights::WeightType::full);
   CHECK(m.weights.activation == weights::Activation::tanh);
   CHECK(m.weights.coupling == weights::Coupling::groups);
   CHECK(m.training->loss == train::Loss::reference);
   CHECK(m.training->schedule == train::Decay::step);
   CHECK(m.training->solver == train::SolverPath::qp);

   const auto defaults = load_manifest(write_manifest("defaults", json::object(), json::object()));
   CHECK(defaults.weights.type == weights::WeightType::diagonal);
   CHECK(defaults.weights.activation == weights::Activation::silu);
   CHECK(defaults.weights.coupling == weights::Coupling::all);
   CHECK(defaults.training->loss == train::Loss::solution);
   CHECK(defaults.training->schedule == train::Decay::cosine);
   CHECK(defaults.training->solver == train::SolverPath::automatic);
}

TEST_CASE("manifest: phase_table, and baseline its older name, are one weight type") {
   for (const char *name : {"phase_table", "baseline"}) {
      const auto path = write_manifest(name, {{"type", name}}, json::object());
      CHECK(load_manifest(path).weights.type == weights::WeightType::phase_table);
      // Model files trained from either spelling fit both: the fingerprint says "baseline".
      const auto task = task::load_task(path);
      CHECK(task::fingerprint(task)["weights"]["type"] == "baseline");
   }
}

TEST_CASE("manifest: unknown setting names are refused at their pointer") {
   CHECK(error_of({{"type", "neural"}}) ==
         "/weights/type: expected 'diagonal', 'full' or 'phase_table'");
   CHECK(error_of({{"activation", "identity"}}) ==
         "/weights/activation: expected 'silu' or 'tanh'");
   CHECK(error_of({{"activation", "relu"}}) == "/weights/activation: expected 'silu' or 'tanh'");
   CHECK(error_of({{"coupling", "none"}}) == "/weights/coupling: expected 'all' or 'groups'");
   CHECK(error_of(json::object(), {{"loss", "mse"}}) ==
         "/training/loss: expected 'solution', 'paper' or 'reference'");
   CHECK(error_of(json::object(), {{"schedule", "linear"}}) ==
         "/training/schedule: expected 'constant', 'cosine' or 'step'");
   CHECK(error_of(json::object(), {{"solver", "automatic"}}) ==
         "/training/solver: expected 'auto', 'closed_form' or 'qp'");
   CHECK(error_of({{"type", 3}}) == "/weights/type: expected a string, found a number");
}
