// Config errors: malformed or schema-violating configs make create fail with a message naming
// the key; random input never crashes.
#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <random>
#include <string>
#include <vector>

using segue::test::registry;

namespace {

struct BadConfig {
   const char *skill;
   std::string config;
   std::string key; // must appear in the message
};

std::string network_file() {
   return std::string(SEGUE_TEST_SKILLS_DIR) + "/pick_ds_mlp.json";
}

} // namespace

TEST_CASE("a bad config fails create with a message naming the key") {
   const std::string            net = R"("network_file": ")" + network_file() + R"(")";
   const std::vector<BadConfig> cases = {
       {"segue.gripper", "not json", "not valid JSON"},
       {"segue.gripper", "[]", "expected a JSON object"},
       {"segue.gripper", "{}", "'targets'"},
       {"segue.gripper", R"({"targets": []})", "'targets'"},
       {"segue.gripper", R"({"targets": {}})", "'targets'"},
       {"segue.gripper", R"({"targets": {"open": [0, 1]}, "target": "close"})", "'target'"},
       {"segue.gripper", R"({"targets": {"open": [0, 1], "close": [0]}})", "'target'"},
       {"segue.gripper", R"({"targets": {"open": [0, 1], "close": [0]}, "target": "open"})",
        "'targets.open'"}, // keys are read in sorted order: close (1 joint) sets the count
       {"segue.gripper", R"({"targets": {"open": [0, "a"]}})", "'targets.open[1]'"},
       {"segue.gripper", R"({"targets": {"open": [0]}, "max_velocity": -1})", "'max_velocity'"},
       {"segue.gripper", R"({"targets": {"open": [0]}, "max_velocity": "fast"})", "'max_velocity'"},
       {"segue.gripper", R"({"targets": {"open": [0]}, "maxvelocity": 1})", "'maxvelocity'"},
       {"segue.gripper", R"({"joints": 3, "targets": {"open": [0, 1]}})", "'targets.open'"},
       {"segue.gripper", R"({"joints": 0, "targets": {"open": [0]}})", "'joints'"},
       {"segue.ds_mlp", R"({"goal": [0, 0], "orientation": [1, 0]})", "'network'"},
       {"segue.ds_mlp", R"({"network_file": "/no/such/file.json", "goal": [0, 0],
                            "orientation": [1, 0]})",
        "'network_file'"},
       {"segue.ds_mlp", "{" + net + R"(, "goal": [0, 0, 0], "orientation": [1, 0]})", "'goal'"},
       {"segue.ds_mlp", "{" + net + R"(, "orientation": [1, 0]})", "'goal'"},
       {"segue.ds_mlp", "{" + net + R"(, "goal": [0, 0], "orientation": [1, 1]})", "'orientation'"},
       {"segue.ds_mlp", "{" + net + R"(, "goal": [0, 0], "orientation": [1, 0], "speed": -1})",
        "'speed'"},
       {"segue.ds_mlp", "{" + net + R"(, "goal": [0, 0], "orientation": [1, 0], "extra": 1})",
        "'extra'"},
       {"segue.ds_mlp",
        R"({"network": {"activation": "gelu", "layers": [{"weight": [[1, 0], [0, 1]],
            "bias": [0, 0]}]}, "goal": [0, 0], "orientation": [1, 0], "speed": 1})",
        "'network.activation'"},
       {"segue.ds_mlp",
        R"({"network": {"activation": "relu", "layers": [{"weight": [[1, 0], [0, 1]],
            "bias": [0, 0]}, {"weight": [[1, 0], [0]], "bias": [0, 0]}]},
            "goal": [0, 0], "orientation": [1, 0], "speed": 1})",
        "'network.layers[1].weight[1]'"},
       {"segue.ds_mlp",
        R"({"network": {"activation": "relu", "layers": [{"weight": [[1, 0], [0, 1]],
            "bias": [0]}]}, "goal": [0, 0], "orientation": [1, 0], "speed": 1})",
        "'network.layers[0].bias'"},
       {"segue.ds_mlp",
        R"({"network": {"activation": "relu", "layers": [{"weight": [[1, 0], [0, 1]],
            "bias": [0, 0]}]}, "goal": [0, 0], "orientation": [1, 0]})",
        "'speed'"},
       {"segue.ds_linear", R"({"orientation": [1, 0, 0, 0]})", "'attractor'"},
       {"segue.ds_linear", R"({"attractor": [0], "orientation": [1, 0, 0, 0], "gain": 2})",
        "'gain'"},
       {"segue.ds_linear",
        R"({"attractor": [0], "orientation": [1, 0], "geometry": "unit_quaternion"})",
        "'orientation'"},
       {"segue.ds_linear", R"({"attractor": [0], "orientation": [1, 0], "geometry": "euler"})",
        "'geometry'"},
       {"segue.ds_linear", R"({"attractor": [0], "orientation": [1, 0], "orientation_gain": -1})",
        "'orientation_gain'"},
       {"segue.ds_linear", R"({"attractor": [0], "orientation": [2, 0]})", "'orientation'"},
       {"segue.ds_linear_orientation", R"({})", "'orientation'"},
       {"segue.ds_linear_orientation", R"({"orientation": [0, 1], "attractor": [0, 0]})",
        "'attractor'"},
       {"segue.ds_linear_orientation", R"({"orientation": [0, 1], "orientation_gain": 1.5})",
        "'orientation_gain'"},
       {"segue.ds_linear_orientation", R"({"orientation": [0, 1], "max_angle": -1})",
        "'max_angle'"},
       {"segue.ds_linear_orientation", R"({"orientation": [0, 2]})", "'orientation'"},
   };
   for (const auto &c : cases) {
      INFO(c.skill << " with " << c.config);
      try {
         (void)registry().create(c.skill, c.config);
         FAIL("create succeeded");
      } catch (const segue::host::ConfigError &e) {
         INFO("message: " << e.what());
         CHECK(std::string(e.what()).find(c.key) != std::string::npos);
         CHECK(std::string(e.what()).rfind(c.skill, 0) == 0); // prefixed with the skill id
      }
   }
}

TEST_CASE("random and truncated configs never crash") {
   std::mt19937                       rng(11);
   std::uniform_int_distribution<int> byte(1, 255), length(0, 60);
   const std::vector<std::string>     seeds = {
           R"({"targets": {"open": [0, 1]}, "target": "open", "max_velocity": 1})",
           R"({"attractor": [1, 2], "gain": 0.5, "orientation": [0, 1, 0, 0]})",
           R"({"network_file": ")" + network_file() + R"(", "goal": [0, 0], "orientation": [1, 0]})"};
   for (const char *skill : {"segue.gripper", "segue.ds_linear", "segue.ds_mlp"}) {
      for (int i = 0; i < 100; ++i) {
         std::string text;
         if (i % 2 == 0) {
            for (int n = length(rng); n > 0; --n)
               text.push_back(static_cast<char>(byte(rng)));
         } else {
            const auto &seed = seeds[static_cast<std::size_t>(i / 2) % seeds.size()];
            text = seed.substr(0, static_cast<std::size_t>(length(rng)) % seed.size());
         }
         try {
            (void)registry().create(skill, text);
         } catch (const segue::host::ConfigError &) {
         }
      }
   }
   SUCCEED("no crash, only ConfigError");
}
