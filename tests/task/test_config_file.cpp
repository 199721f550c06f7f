// A skill's config from a file (docs/manifest.md, skills: config_file): the file's object is the
// config, its *_file keys are relative to the file itself, inline config keys replace the file's,
// and a missing or non-object file is an input error naming it.
#include "temp_dir.hpp"

#include <segue/task/errors.hpp>
#include <segue/task/manifest.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

using Catch::Matchers::Contains;
using nlohmann::json;
using segue::task::InputError;
using segue::task::load_manifest;
using segue::task::test::TempDir;

namespace {

// One gripper skill whose config comes from `skill` (a JSON object value of the skill entry's
// keys other than name/plugin/bind).
std::string manifest_with(const TempDir &dir, const json &skill) {
   json m = json::parse(R"({
      "format": "segue.task",
      "robot": {"type": "planar", "joints": [{"name": "j0", "length": 1.0}]},
      "quantities": {"hand": {"geometry": "euclidean", "dim": 1, "robot": {"joints": ["j0"]}}},
      "skills": [{"name": "grip", "plugin": "segue.gripper", "bind": {"joints": "hand"}}],
      "execution": {"q0": [0], "steps": 5}
   })");
   m["skills"][0].update(skill);
   return dir.write("task.json", m.dump(2));
}

} // namespace

TEST_CASE("config_file: the file is the config, inline keys replace its keys") {
   TempDir dir;
   std::filesystem::create_directories(dir.path() / "skills");
   dir.write("skills/grip.json",
             R"({"targets": {"t": [0.5]}, "speed": 2.0, "table_file": "table.csv"})");
   const auto  only_file = load_manifest(manifest_with(dir, {{"config_file", "skills/grip.json"}}));
   const auto &c = only_file.skills[0].config;
   CHECK(c["targets"]["t"] == json::parse("[0.5]"));
   CHECK(c["speed"] == 2.0);
   // *_file keys inside the file are relative to the file's own folder.
   CHECK(c["table_file"] == (dir.path() / "skills" / "table.csv").lexically_normal().string());

   const auto both = load_manifest(
       manifest_with(dir, {{"config_file", "skills/grip.json"}, {"config", {{"speed", 3.0}}}}));
   CHECK(both.skills[0].config["speed"] == 3.0);
   CHECK(both.skills[0].config["targets"]["t"] == json::parse("[0.5]"));
}

TEST_CASE("config_file: a missing file or one that is not an object is an input error") {
   TempDir    dir;
   const auto missing = manifest_with(dir, {{"config_file", "skills/none.json"}});
   REQUIRE_THROWS_AS(load_manifest(missing), InputError);
   REQUIRE_THROWS_WITH(load_manifest(missing), Contains("skills/none.json: cannot open the file"));

   const auto array_file = dir.write("array.json", "[1, 2]");
   const auto not_object = manifest_with(dir, {{"config_file", "array.json"}});
   REQUIRE_THROWS_WITH(load_manifest(not_object), Contains(array_file));
   REQUIRE_THROWS_WITH(load_manifest(not_object), Contains("expected an object"));

   const auto not_string = manifest_with(dir, {{"config_file", 3}});
   REQUIRE_THROWS_WITH(load_manifest(not_string), Contains("/skills/0/config_file"));
}
