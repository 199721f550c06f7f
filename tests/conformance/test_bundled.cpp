// Every bundled plugin (the build tree's plugin directory) passes every check.
#include "suite_helpers.hpp"

#include <filesystem>
#include <string>
#include <vector>

using namespace segue::conformance;

TEST_CASE("every bundled plugin passes every conformance check", "[bundled]") {
   std::vector<std::string> libraries;
   for (const auto &e : std::filesystem::directory_iterator(SEGUE_TEST_PLUGIN_DIR))
      if (e.path().extension() == ".so")
         libraries.push_back(e.path().string());
   REQUIRE_FALSE(libraries.empty());
   for (const auto &lib : libraries) {
      DYNAMIC_SECTION(std::filesystem::path(lib).filename().string()) {
         const Report report = test::run(lib);
         REQUIRE_FALSE(report.skills.empty());
         for (const auto &r : report.results) {
            INFO(r.skill << " " << r.check << ": " << status_name(r.status) << " -- " << r.reason);
            CHECK(r.status == Status::passed);
         }
         CHECK(report.seconds <= 10.0);
      }
   }
}
