// One loaded skill library (internal to the host). Shared by the registry and by every instance
// created from it, so the code stays mapped while any instance lives.
#pragma once

#include <segue/abi/segue.h>

#include <boost/dll/shared_library.hpp>

#include <string>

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

} // namespace segue::host
