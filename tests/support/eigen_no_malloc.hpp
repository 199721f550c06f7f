// Force-included first into every real-time test (segue_realtime_test in tests/CMakeLists.txt),
// with EIGEN_RUNTIME_NO_MALLOC defined: Eigen then checks each of its heap allocations against
// Eigen::internal::set_is_malloc_allowed(). The check is an eigen_assert, which NDEBUG (Release)
// turns off: this keeps it on, and names the expression, file and line when it fires.
#pragma once

#if !defined(EIGEN_RUNTIME_NO_MALLOC)
#error "eigen_no_malloc.hpp is for targets that define EIGEN_RUNTIME_NO_MALLOC"
#endif

#include <cstdio>
#include <cstdlib>

namespace segue::test {
[[noreturn]] inline void eigen_assert_failed(const char *what, const char *file, int line) {
   std::fprintf(stderr, "%s:%d: Eigen assertion failed: %s\n", file, line, what);
   std::abort();
}
} // namespace segue::test

#define eigen_assert(x) ((x) ? (void)0 : ::segue::test::eigen_assert_failed(#x, __FILE__, __LINE__))
