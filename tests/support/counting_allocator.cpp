// Counting replacements of malloc & co. and operator new/delete for test executables that assert
// "no heap allocation" (docs/execution.md: a control step never allocates); glibc 2.36 has no
// malloc hooks. Link the OBJECT library segue_test_allocator into the test executable.
#include "counting_allocator.hpp"

#include <cerrno>
#include <cstdlib>
#include <new>

std::atomic<bool> segue::test::counting{false};
std::atomic<long> segue::test::allocations{0};

namespace {

void note() noexcept {
   if (segue::test::counting.load(std::memory_order_relaxed))
      segue::test::allocations.fetch_add(1, std::memory_order_relaxed);
}

} // namespace

// malloc/free interposed through the next definitions in link order (glibc's).
extern "C" {
void *__libc_malloc(std::size_t);
void *__libc_calloc(std::size_t, std::size_t);
void *__libc_realloc(void *, std::size_t);
void  __libc_free(void *);
void *__libc_memalign(std::size_t, std::size_t);

void *malloc(std::size_t size) {
   note();
   return __libc_malloc(size);
}
void *calloc(std::size_t n, std::size_t size) {
   note();
   return __libc_calloc(n, size);
}
void *realloc(void *p, std::size_t size) {
   note();
   return __libc_realloc(p, size);
}
void *aligned_alloc(std::size_t alignment, std::size_t size) {
   note();
   return __libc_memalign(alignment, size);
}
void *memalign(std::size_t alignment, std::size_t size) {
   note();
   return __libc_memalign(alignment, size);
}
int posix_memalign(void **out, std::size_t alignment, std::size_t size) {
   note();
   *out = __libc_memalign(alignment, size);
   return *out ? 0 : ENOMEM;
}
void free(void *p) {
   if (p)
      note();
   __libc_free(p);
}
}

void *operator new(std::size_t size) {
   note();
   if (void *p = __libc_malloc(size ? size : 1))
      return p;
   throw std::bad_alloc();
}
void *operator new[](std::size_t size) {
   return operator new(size);
}
void operator delete(void *p) noexcept {
   if (p)
      note();
   __libc_free(p);
}
void operator delete[](void *p) noexcept {
   operator delete(p);
}
void operator delete(void *p, std::size_t) noexcept {
   operator delete(p);
}
void operator delete[](void *p, std::size_t) noexcept {
   operator delete(p);
}
