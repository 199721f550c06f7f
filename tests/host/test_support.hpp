// Shared by the host tests: the heap counter (tests/support) and a registry that searches only the
// build tree and the test library directories.
#pragma once

#include <segue/host/host.hpp>

#include "counting_allocator.hpp"

#include <string>

namespace segue::test {

inline host::DiscoverOptions isolated(std::vector<std::string> paths) {
   host::DiscoverOptions options;
   options.paths = std::move(paths);
   options.use_env = false;
   options.use_install_dir = false;
   options.use_build_dir = true;
   return options;
}

// Build-tree plugins plus the good test plugins and the rogue libraries.
inline const host::PluginRegistry &registry() {
   static const host::PluginRegistry r =
       host::PluginRegistry::discover(isolated({SEGUE_TEST_ROGUE_DIR, SEGUE_TEST_PLUGIN_DIR}));
   return r;
}

} // namespace segue::test
