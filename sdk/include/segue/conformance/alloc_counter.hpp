// The controls of the allocation counter shim (libsegue_alloc_counter.so, sdk/src/conformance/
// alloc_counter.c), found with dlsym when the shim is preloaded into this process: the children of
// `segue check-plugin` that run the allocation checks, and `segue bench`, which re-executes itself
// with it. Counts every malloc-family call (operator new included) on every thread while enabled.
#pragma once

namespace segue::conformance {

struct AllocCounter {
   void (*enable)(int on);
   unsigned long (*allocations)();
   unsigned long (*frees)();
};

// The shim's controls if it is preloaded, else nullptr.
const AllocCounter *alloc_counter();

} // namespace segue::conformance
