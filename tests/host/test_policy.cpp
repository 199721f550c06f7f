// The loading policy: plugins others could have written are refused unless explicitly allowed.
#include <segue/host/plugin_registry.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using segue::host::DiscoverOptions;
using segue::host::PluginRegistry;

namespace {

// A fresh folder holding a copy of the bundled gripper plugin.
fs::path folder_with_plugin(const std::string &name) {
   const fs::path dir =
       fs::temp_directory_path() / ("segue_policy_" + name + "_" + std::to_string(::getpid()));
   fs::remove_all(dir);
   fs::create_directories(dir);
   fs::copy_file(fs::path(SEGUE_BUILD_PLUGIN_DIR) / "libsegue_gripper.so",
                 dir / "libsegue_gripper.so");
   return dir;
}

PluginRegistry discover_only(const fs::path &dir, bool allow) {
   DiscoverOptions options;
   options.paths = {dir.string()};
   options.use_env = false;
   options.use_install_dir = false;
   options.use_build_dir = false;
   options.allow_unsafe = allow;
   return PluginRegistry::discover(options);
}

} // namespace

TEST_CASE("a plugin in a private folder loads") {
   ::unsetenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   const auto dir = folder_with_plugin("private");
   fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
   const auto registry = discover_only(dir, false);
   CHECK(registry.rejected().empty());
   CHECK(registry.find("segue.gripper") != nullptr);
   fs::remove_all(dir);
}

TEST_CASE("a world-writable folder or library is refused unless allowed") {
   ::unsetenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   const auto dir = folder_with_plugin("writable");
   SECTION("folder") {
      fs::permissions(dir, fs::perms::all);
   } // 0777, no sticky bit
   SECTION("library") {
      fs::permissions(dir / "libsegue_gripper.so", fs::perms::all);
   }
   const auto refused = discover_only(dir, false);
   REQUIRE(refused.rejected().size() == 1);
   CHECK(refused.rejected()[0].reason.find("writable by every user") != std::string::npos);
   CHECK(refused.rejected()[0].reason.find("--allow-unsafe-plugins") != std::string::npos);
   CHECK(refused.find("segue.gripper") == nullptr);

   CHECK(discover_only(dir, true).find("segue.gripper") != nullptr);
   ::setenv("SEGUE_ALLOW_UNSAFE_PLUGINS", "1", 1);
   CHECK(discover_only(dir, false).find("segue.gripper") != nullptr);
   ::unsetenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   fs::remove_all(dir);
}

TEST_CASE("a library owned by another non-root user is refused") {
   if (::geteuid() != 0) {
      WARN("needs root to give a file away; skipped");
      return;
   }
   ::unsetenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   const auto dir = folder_with_plugin("owner");
   REQUIRE(::chown((dir / "libsegue_gripper.so").c_str(), 65534, 65534) == 0); // nobody
   const auto refused = discover_only(dir, false);
   REQUIRE(refused.rejected().size() == 1);
   CHECK(refused.rejected()[0].reason.find("owned by uid 65534") != std::string::npos);
   fs::remove_all(dir);
}
