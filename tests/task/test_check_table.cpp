// The table of check types is the one list of their names: docs/manifest.schema.json,
// docs/manifest.md's checks table and the unknown-type error list the same names in the same order,
// no source outside the types' units (the report included) names a type itself, and every type's
// parser rejects unknown keys. Reads the source tree (SEGUE_SOURCE_DIR).
#include <segue/task/checks.hpp>
#include <segue/task/errors.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path source_dir = SEGUE_SOURCE_DIR;

std::string text_of(const fs::path &path) {
   std::ifstream in(path);
   REQUIRE(in.good());
   std::stringstream s;
   s << in.rdbuf();
   return s.str();
}

std::vector<std::string> table_names() {
   std::vector<std::string> names;
   for (const auto &type : segue::task::check_types())
      names.emplace_back(type.name);
   return names;
}

// The "type" enum of a check, and every type named by the "if" of a per-type branch.
std::pair<std::vector<std::string>, std::set<std::string>> schema_names() {
   const json  schema = json::parse(text_of(source_dir / "docs" / "manifest.schema.json"));
   const auto &check = schema.at("definitions").at("check");
   std::vector<std::string> listed = check.at("properties").at("type").at("enum");
   std::set<std::string>    branches;
   for (const auto &branch : check.at("allOf")) {
      const auto &type = branch.at("if").at("properties").at("type");
      if (type.contains("const"))
         branches.insert(type.at("const").get<std::string>());
      for (const auto &name : type.value("enum", json::array()))
         branches.insert(name.get<std::string>());
   }
   return {listed, branches};
}

// The first column of the table under "## `checks`": "| `name` | ...".
std::vector<std::string> manifest_md_names() {
   std::istringstream       md(text_of(source_dir / "docs" / "manifest.md"));
   std::vector<std::string> names;
   bool                     in_checks = false;
   for (std::string line; std::getline(md, line);) {
      if (line.starts_with("## "))
         in_checks = line == "## `checks`";
      else if (in_checks && line.starts_with("| `")) {
         const auto end = line.find('`', 3);
         REQUIRE(end != std::string::npos);
         names.push_back(line.substr(3, end - 3));
      }
   }
   return names;
}

} // namespace

TEST_CASE("check table: the schema and docs/manifest.md list the table's types, in its order") {
   const auto names = table_names();
   REQUIRE(names.size() == 12);
   const auto [listed, branches] = schema_names();
   CHECK(listed == names);
   CHECK(branches == std::set<std::string>(names.begin(), names.end()));
   CHECK(manifest_md_names() == names);
}

TEST_CASE("check table: no source outside the types' units names a type (the report asks the "
          "table)") {
   const auto         names = table_names();
   const fs::path     units = source_dir / "sdk" / "src" / "task" / "checks";
   std::set<fs::path> files;
   for (const auto *dir : {"sdk", "hosts"})
      for (const auto &entry : fs::recursive_directory_iterator(source_dir / dir)) {
         const auto ext = entry.path().extension();
         if (entry.is_regular_file() && (ext == ".cpp" || ext == ".hpp") &&
             entry.path().parent_path() != units)
            files.insert(entry.path());
      }
   REQUIRE(files.count(source_dir / "sdk" / "src" / "report" / "report.cpp") == 1);
   for (const auto &file : files) {
      const std::string text = text_of(file);
      for (const auto &name : names) {
         INFO(file.string() << " names \"" << name << "\"");
         CHECK(text.find('"' + name + '"') == std::string::npos);
      }
   }
}

TEST_CASE("check table: an unknown type is rejected with the table's names") {
   segue::task::Manifest m;
   const json            check = {{"name", "c"}, {"type", "max_distance"}};
   REQUIRE_THROWS_WITH(
       segue::task::parse_check(segue::task::JsonNode(check, "task.json", "/checks/0"), m),
       "task.json: /checks/0/type: unknown check type 'max_distance' (expected min_distance, "
       "final_distance, final_within, grasp_window, weight_rmse, path_rmse, tilt_duration, "
       "mean_squared_jerk, velocity_dips, transitions, joint_limit_margin or self_distance)");
}

TEST_CASE("check table: every type rejects a key it does not know") {
   segue::task::Manifest m;
   for (const auto &name : table_names()) {
      const json check = {{"name", "c"}, {"type", name}, {"colour", "red"}};
      INFO(name);
      REQUIRE_THROWS_WITH(
          segue::task::parse_check(segue::task::JsonNode(check, "task.json", "/checks/0"), m),
          Catch::Matchers::StartsWith("task.json: /checks/0/colour: unknown key 'colour'"));
   }
}
