// Heap allocations counted while `counting` is true, on every thread
// (tests/support/counting_allocator.cpp).
#pragma once

#include <atomic>

namespace segue::test {

extern std::atomic<bool> counting;
extern std::atomic<long> allocations;

} // namespace segue::test
