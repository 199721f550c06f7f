// A small, bounds-checked ELF64 reader for what the dynamic loader sees: the symbols a shared
// library exports (.dynsym) and the libraries it needs (DT_NEEDED). Needed because Boost 1.74's
// library_info reads .symtab only, which a stripped plugin does not have. Runs no plugin code.
#pragma once

#include <string>
#include <vector>

namespace segue::conformance {

struct DynamicInfo {
   std::vector<std::string> exported; // defined global/weak symbols with default visibility
   std::vector<std::string> needed;   // DT_NEEDED entries, in order
};

// Throws std::runtime_error naming the file and the problem for anything that is not a
// well-formed little-endian ELF64 shared object with a .dynsym section.
DynamicInfo read_dynamic_info(const std::string &path);

} // namespace segue::conformance
