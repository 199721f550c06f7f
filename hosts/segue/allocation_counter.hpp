// Heap allocations made by this process, counted by interposing malloc & co. and operator new in
// the `segue` executable (glibc 2.36 has no malloc hooks). Plugins loaded into the process resolve
// these symbols to the executable's definitions, so their allocations are counted too. Used by
// `segue bench` (allocations per control step) and the conformance checks.
#pragma once

#include <cstdint>

namespace segue::cli {

// Number of allocation calls (malloc, calloc, realloc, aligned forms, operator new) so far, on
// every thread.
std::uint64_t allocation_count() noexcept;

} // namespace segue::cli
