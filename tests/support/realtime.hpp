// A real-time region of a test: no heap call at all (the counting allocator) and, inside, none by
// Eigen's own check (EIGEN_RUNTIME_NO_MALLOC aborts at the allocating expression). For the targets
// made with segue_realtime_test (tests/CMakeLists.txt).
#pragma once

#include "counting_allocator.hpp"

#include <Eigen/Core>

namespace segue::test {

// `{ RealtimeScope rt; step(); CHECK(rt.count() == 0); }`
class RealtimeScope {
 public:
   RealtimeScope() noexcept { Eigen::internal::set_is_malloc_allowed(false); }
   ~RealtimeScope() { Eigen::internal::set_is_malloc_allowed(true); }
   RealtimeScope(const RealtimeScope &) = delete;
   RealtimeScope &operator=(const RealtimeScope &) = delete;
   // Ends the region; the heap calls seen in it.
   long count() noexcept {
      Eigen::internal::set_is_malloc_allowed(true);
      return counter_.count();
   }

 private:
   CountingScope counter_;
};

} // namespace segue::test
