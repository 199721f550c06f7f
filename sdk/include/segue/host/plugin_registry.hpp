// Plugin discovery and loading: finds skill libraries on the search path, scans them (in a child
// process when DiscoverOptions::scan names a scanner, else in this process), checks them against
// the ABI, and creates skill instances by id; a library is loaded into this process (Boost.DLL,
// RTLD_NOW | RTLD_LOCAL, absolute paths) only when one of its skills is created. A library that
// cannot be used is rejected with its reason; discovery never throws for a bad library.
#pragma once

#include <segue/host/errors.hpp>
#include <segue/host/isolation.hpp>
#include <segue/host/plugin_scan.hpp>
#include <segue/host/skill_info.hpp>
#include <segue/host/skill_instance.hpp>

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace segue::host {

struct Rejection {
   std::string              library_path;
   std::string              reason;
   std::vector<std::string> skill_ids = {}; // the ids the scan saw, when it got that far
};

// Where discover() looks, in this order (first found wins for a skill id).
struct DiscoverOptions {
   std::vector<std::string> paths;          // explicit files or directories, searched first
   bool                     use_env = true; // SEGUE_PLUGIN_PATH (colon-separated)
   // The install folder of the bundled plugins: for an installed program, <its prefix>/lib/segue/
   // plugins found from the program's own path (/proc/self/exe), so a moved prefix still works;
   // then the folder configured at build time (CMAKE_INSTALL_PREFIX/lib/segue/plugins).
   bool use_install_dir = true;
   // The build tree's plugins folder, only for programs inside that build tree (tests, the
   // build's own `segue`): an installed copy never reads the build tree.
   bool use_build_dir = true;
   // Libraries (or folders above them) that others could have written — world-writable without the
   // sticky bit, or owned by a user other than root and the current one — are refused, as ssh and
   // sudo refuse unsafe paths, unless this is true or SEGUE_ALLOW_UNSAFE_PLUGINS=1.
   bool allow_unsafe = false;
   // How libraries are scanned for their skills (plugin_scan.hpp).
   ScanOptions scan = default_scan_options();
};

// Where the running host code is installed, for search_path()'s install and build-tree folders.
// By default the program (/proc/self/exe), its prefix's plugins at ../lib/segue/plugins from its
// folder. A host that is a library loaded by another program (the Python package, whose program is
// python3) names its own file and its prefix's plugin folder relative to that file's folder. Not
// thread-safe: set it once, before discovering.
struct CodeLocation {
   std::string file;                   // absolute; empty: the program
   std::string plugin_dir_from_folder; // e.g. "../../../segue/plugins"
};
void set_code_location(CodeLocation location);

class PluginRegistry {
 public:
   // Searches `extra_paths` (files or directories), then SEGUE_PLUGIN_PATH, then the install
   // folders, then (for a build-tree program) the build tree; see DiscoverOptions.
   static PluginRegistry discover(const std::vector<std::string> &extra_paths = {});
   static PluginRegistry discover(const DiscoverOptions &options);

   // The ordered list of files/directories discover() would search.
   static std::vector<std::string> search_path(const DiscoverOptions &options);

   PluginRegistry(PluginRegistry &&) noexcept;
   PluginRegistry &operator=(PluginRegistry &&) noexcept;
   ~PluginRegistry();

   // Every skill found, in discovery order.
   const std::vector<SkillInfo> &skills() const noexcept { return skills_; }
   // Every library rejected, in discovery order.
   const std::vector<Rejection> &rejected() const noexcept { return rejected_; }
   // `segue plugins --json`: {"search_path", "skills" (id, name, version, vendor, description,
   // library, channels), "rejected" (library, reason)}.
   nlohmann::json to_json() const;
   // What was searched.
   const std::vector<std::string> &searched() const noexcept { return searched_; }

   // The skill `id`, or nullptr.
   const SkillInfo *find(std::string_view id) const noexcept;

   // [thread-safe] Creates an instance of skill `id` configured by `config_json` (a JSON object).
   // Throws SkillNotFoundError (unknown id, with a suggestion), ConfigError (the plugin's message,
   // naming the key) or PluginError (the plugin failed otherwise or broke the ABI).
   std::unique_ptr<SkillInstance> create(std::string_view id, const std::string &config_json) const;
   // The same skill created in a child process of its own (isolation.hpp): the library is never
   // loaded into this process. Throws as create() does; a child that dies, hangs or lies while
   // creating the skill is a PluginError naming how it ended.
   std::unique_ptr<SkillInstance> create_isolated(std::string_view        id,
                                                  const std::string      &config_json,
                                                  const IsolationOptions &options = {}) const;

 private:
   PluginRegistry();

   std::string not_found_message(std::string_view id) const;

   struct Loaded; // the libraries loaded into this process, by path (guarded by a mutex)

   std::vector<SkillInfo>   skills_;
   std::vector<Rejection>   rejected_;
   std::vector<std::string> searched_;
   std::unique_ptr<Loaded>  loaded_;
};

} // namespace segue::host
