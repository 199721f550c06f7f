// The one heap counter of the tests (counting_allocator.cpp): malloc, calloc, realloc, the aligned
// forms, free and every operator new/delete, on every thread, in this executable and in the
// plugins it dlopens. Counts while `counting` is true.
#pragma once

#include <atomic>

namespace segue::test {

extern std::atomic<bool> counting;
extern std::atomic<long> allocations; // heap calls (allocations and frees) while counting

// Counts from construction to count() or destruction: `CountingScope c; ...; c.count() == 0`.
class CountingScope {
 public:
   CountingScope() noexcept {
      allocations = 0;
      counting = true;
   }
   ~CountingScope() { counting = false; }
   CountingScope(const CountingScope &) = delete;
   CountingScope &operator=(const CountingScope &) = delete;
   // Stops counting; the heap calls seen.
   long count() noexcept {
      counting = false;
      return allocations.load();
   }
};

} // namespace segue::test
