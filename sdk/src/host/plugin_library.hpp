// One loaded skill library (internal to the host). Shared by the registry and by every instance
// created from it, so the code stays mapped while any instance lives.
#pragma once

#include <segue/abi/segue.h>
#include <segue/host/plugin_call.hpp>
#include <segue/host/plugin_scan.hpp>
#include <segue/host/skill_info.hpp>

#include <boost/dll/shared_library.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace segue::host {

class PluginLibrary {
 public:
   // Loads `path` (absolute) with RTLD_NOW | RTLD_LOCAL and runs the checks that need no plugin
   // code (ELF pre-screen, entry symbol, ABI major), then init() and the factory lookup.
   // Throws LoadRejected with the reason.
   explicit PluginLibrary(const std::string &path);
   PluginLibrary(const PluginLibrary &) = delete;
   PluginLibrary &operator=(const PluginLibrary &) = delete;
   ~PluginLibrary(); // deinit(), then unload

   const std::string           &path() const noexcept { return path_; }
   const segue_entry_t         &entry() const noexcept { return *entry_; }
   const segue_skill_factory_t &factory() const noexcept { return *factory_; }

 private:
   std::string                  path_;
   boost::dll::shared_library   library_;
   const segue_entry_t         *entry_ = nullptr;
   const segue_skill_factory_t *factory_ = nullptr;
   bool                         initialised_ = false;
};

// Why a library cannot be used (becomes a Rejection).
struct LoadRejected {
   std::string reason;
};

// Records the plugin call in progress (plugin_call.hpp) for its lifetime; nests. [realtime]: two
// atomic stores and a clock read, no allocation. `skill_id` must outlive the scope.
class PluginCallScope {
 public:
   PluginCallScope(const char *skill_id, const char *function) noexcept;
   ~PluginCallScope();
   PluginCallScope(const PluginCallScope &) = delete;
   PluginCallScope &operator=(const PluginCallScope &) = delete;

 private:
   PluginCall previous_;
};

// What a scan of one library found: its skills, or why the whole library is refused (a bad skill
// count or descriptor, an id it repeats, a failed load; `ids` then holds the ids the scan saw).
struct ScanResult {
   std::vector<SkillInfo>   skills;
   std::string              rejection; // "" when usable
   std::vector<std::string> ids;       // of a rejected library, when known
};

// The bundled plugins' folder of the running host code's install prefix (the program's, or the
// file set_code_location() named): where an installed prefix keeps them, wherever it was moved.
std::filesystem::path installed_plugin_dir();

// A skill's descriptor as JSON (the scan's report and cache, an isolated skill's report), and
// back; skill_from_json throws nlohmann::json::exception on a malformed one (a corrupt cache, a
// child that lied) and sets library_path to `path`.
nlohmann::json skill_to_json(const SkillInfo &s);
SkillInfo      skill_from_json(const nlohmann::json &j, const std::string &path);

// Loads `path` in this process and reads its descriptors; `keep` receives the loaded library when
// the scan succeeds (nullptr to unload it at once).
ScanResult scan_in_process(const std::string &path, std::shared_ptr<const PluginLibrary> *keep);

// Scans `path` in a child process (options.scanner), or takes the result from the cache.
class ScanCache {
 public:
   explicit ScanCache(std::string file); // reads it; a missing or corrupt file is an empty cache
   ScanResult scan(const std::string &path, const ScanOptions &options);
   void       save(); // writes the file (atomically) if something changed; errors are ignored

 private:
   std::string    file_;
   nlohmann::json entries_; // path -> {identity..., "result"}
   bool           changed_ = false;
};

} // namespace segue::host
