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

TEST_CASE("a group-writable folder or library is refused unless the group is root's") {
   ::unsetenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   const auto dir = folder_with_plugin("group");
   const auto lib = dir / "libsegue_gripper.so";
   // A group other than root's: as root, nogroup (65534); otherwise our own primary group.
   const gid_t other = ::geteuid() == 0 ? 65534 : ::getegid();
   if (other == 0) {
      WARN("our primary group is root's; skipped");
      return;
   }
   fs::path writable;
   SECTION("folder") {
      writable = dir;
   }
   SECTION("library") {
      writable = lib;
   }
   REQUIRE(::chown(writable.c_str(), static_cast<uid_t>(-1), other) == 0);
   fs::permissions(writable, fs::perms::group_write, fs::perm_options::add);
   const auto refused = discover_only(dir, false);
   REQUIRE(refused.rejected().size() == 1);
   CHECK(refused.rejected()[0].reason.find("writable by group") != std::string::npos);
   CHECK(refused.find("segue.gripper") == nullptr);
   if (::geteuid() == 0) { // root's group may write: allowed
      REQUIRE(::chown(writable.c_str(), static_cast<uid_t>(-1), 0) == 0);
      CHECK(discover_only(dir, false).find("segue.gripper") != nullptr);
   }
   fs::remove_all(dir);
}

TEST_CASE("a symbolic link in a world-writable folder is refused, wherever it points") {
   ::unsetenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   const auto safe = folder_with_plugin("link_target");
   const auto open_dir = folder_with_plugin("link_folder");
   fs::remove(open_dir / "libsegue_gripper.so");
   fs::create_symlink(safe / "libsegue_gripper.so", open_dir / "libsegue_gripper.so");
   fs::permissions(open_dir, fs::perms::all); // 0777, no sticky bit
   const auto refused = discover_only(open_dir, false);
   REQUIRE(refused.rejected().size() == 1);
   CHECK(refused.rejected()[0].reason.find(open_dir.string() + " is writable by every user") !=
         std::string::npos);
   CHECK(refused.find("segue.gripper") == nullptr);
   fs::remove_all(open_dir);
   fs::remove_all(safe);
}

TEST_CASE("relative search path entries are resolved against the working directory") {
   const std::string old = std::getenv("SEGUE_PLUGIN_PATH") ? std::getenv("SEGUE_PLUGIN_PATH") : "";
   ::setenv("SEGUE_PLUGIN_PATH", "relative/plugins:./other", 1);
   DiscoverOptions options;
   options.paths = {"given"};
   options.use_install_dir = false;
   options.use_build_dir = false;
   const auto path = PluginRegistry::search_path(options);
   ::setenv("SEGUE_PLUGIN_PATH", old.c_str(), 1);
   const fs::path cwd = fs::current_path();
   REQUIRE(path.size() == 3);
   CHECK(path[0] == (cwd / "given").string());
   CHECK(path[1] == (cwd / "relative/plugins").string());
   CHECK(path[2] == (cwd / "other").string());
}
