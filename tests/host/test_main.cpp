// Catch2 main, plus a counting replacement of the global operator new. The executable exports it
// (ENABLE_EXPORTS), so allocations made inside dlopen'ed plugins are counted too.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <cstdlib>
#include <new>

std::atomic<long> segue::test::allocation_count{0};

namespace {
void *counted_allocation(std::size_t size) {
   segue::test::allocation_count.fetch_add(1, std::memory_order_relaxed);
   if (void *p = std::malloc(size == 0 ? 1 : size))
      return p;
   throw std::bad_alloc();
}
} // namespace

void *operator new(std::size_t size) {
   return counted_allocation(size);
}
void *operator new[](std::size_t size) {
   return counted_allocation(size);
}
void *operator new(std::size_t size, const std::nothrow_t &) noexcept {
   try {
      return counted_allocation(size);
   } catch (...) {
      return nullptr;
   }
}
void *operator new[](std::size_t size, const std::nothrow_t &) noexcept {
   try {
      return counted_allocation(size);
   } catch (...) {
      return nullptr;
   }
}
void operator delete(void *p) noexcept {
   std::free(p);
}
void operator delete[](void *p) noexcept {
   std::free(p);
}
void operator delete(void *p, std::size_t) noexcept {
   std::free(p);
}
void operator delete[](void *p, std::size_t) noexcept {
   std::free(p);
}
