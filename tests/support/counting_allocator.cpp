// The tests' heap counter (counting_allocator.hpp), for the test executables that assert "no heap
// allocation" on a real-time path (segue_realtime_test in tests/CMakeLists.txt). Eigen allocates
// with malloc (aligned_malloc), so counting malloc, not only operator new, is what sees Eigen.
// Two implementations of the same count:
// - normally, counting replacements of malloc & co. and operator new/delete (glibc 2.36 has no
//   malloc hooks), each forwarding to glibc's own allocator (__libc_*), so the operator new family
//   and the malloc family stay one allocator, as with glibc's defaults;
// - under AddressSanitizer, which owns malloc and operator new, the sanitizer's own allocation
//   hooks: nothing is replaced, so ASan still checks every heap access of the test.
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

#if defined(__SANITIZE_ADDRESS__)

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void *,
                                                                  std::size_t),
                                                         void (*)(const volatile void *));

namespace {
void on_malloc(const volatile void *, std::size_t) {
   note();
}
void on_free(const volatile void *) {
   note();
}
[[maybe_unused]] const int hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
} // namespace

#else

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

namespace {

void *counted_new(std::size_t size) {
   note();
   if (void *p = __libc_malloc(size ? size : 1))
      return p;
   throw std::bad_alloc();
}
void *counted_new(std::size_t size, std::align_val_t alignment) {
   note();
   if (void *p = __libc_memalign(static_cast<std::size_t>(alignment), size ? size : 1))
      return p;
   throw std::bad_alloc();
}
void counted_delete(void *p) noexcept {
   if (p)
      note();
   __libc_free(p);
}

} // namespace

void *operator new(std::size_t size) {
   return counted_new(size);
}
void *operator new[](std::size_t size) {
   return counted_new(size);
}
void *operator new(std::size_t size, const std::nothrow_t &) noexcept {
   note();
   return __libc_malloc(size ? size : 1);
}
void *operator new[](std::size_t size, const std::nothrow_t &) noexcept {
   note();
   return __libc_malloc(size ? size : 1);
}
void *operator new(std::size_t size, std::align_val_t alignment) {
   return counted_new(size, alignment);
}
void *operator new[](std::size_t size, std::align_val_t alignment) {
   return counted_new(size, alignment);
}
void operator delete(void *p) noexcept {
   counted_delete(p);
}
void operator delete[](void *p) noexcept {
   counted_delete(p);
}
void operator delete(void *p, std::size_t) noexcept {
   counted_delete(p);
}
void operator delete[](void *p, std::size_t) noexcept {
   counted_delete(p);
}
void operator delete(void *p, std::align_val_t) noexcept {
   counted_delete(p);
}
void operator delete[](void *p, std::align_val_t) noexcept {
   counted_delete(p);
}
void operator delete(void *p, std::size_t, std::align_val_t) noexcept {
   counted_delete(p);
}
void operator delete[](void *p, std::size_t, std::align_val_t) noexcept {
   counted_delete(p);
}

#endif // __SANITIZE_ADDRESS__
