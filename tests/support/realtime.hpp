// A real-time region of a test: no heap call at all (the counting allocator, which sees Eigen's
// malloc calls too) and, inside, Eigen's own switch off (EIGEN_RUNTIME_NO_MALLOC is defined for the
// whole build): where assertions are compiled in, as in the ASan job, an Eigen allocation aborts at
// the allocating expression, in the libraries as well as in the test. For the targets made with
// segue_realtime_test (tests/CMakeLists.txt).
#pragma once

#include "counting_allocator.hpp"

#include <Eigen/Core>

#if !defined(EIGEN_RUNTIME_NO_MALLOC)
#error "the build defines EIGEN_RUNTIME_NO_MALLOC for every target (CMakeLists.txt)"
#endif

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
