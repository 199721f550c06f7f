#include "allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" {
void *__libc_malloc(std::size_t size);
void *__libc_calloc(std::size_t n, std::size_t size);
void *__libc_realloc(void *p, std::size_t size);
void *__libc_memalign(std::size_t alignment, std::size_t size);
void  __libc_free(void *p);
}

namespace {
std::atomic<std::uint64_t> allocations{0};
[[maybe_unused]] void      count() noexcept {
        allocations.fetch_add(1, std::memory_order_relaxed);
}
} // namespace

std::uint64_t segue::cli::allocation_count() noexcept {
   return allocations.load(std::memory_order_relaxed);
}

// Under AddressSanitizer the sanitizer owns malloc and operator new: interposing them here would
// bypass it (and crash during its start-up). `segue bench` then counts nothing.
#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void *malloc(std::size_t size) {
   count();
   return __libc_malloc(size);
}
void *calloc(std::size_t n, std::size_t size) {
   count();
   return __libc_calloc(n, size);
}
void *realloc(void *p, std::size_t size) {
   count();
   return __libc_realloc(p, size);
}
void free(void *p) {
   __libc_free(p);
}
int posix_memalign(void **out, std::size_t alignment, std::size_t size) {
   count();
   void *p = __libc_memalign(alignment, size);
   if (!p)
      return ENOMEM;
   *out = p;
   return 0;
}
void *aligned_alloc(std::size_t alignment, std::size_t size) {
   count();
   return __libc_memalign(alignment, size);
}
void *memalign(std::size_t alignment, std::size_t size) {
   count();
   return __libc_memalign(alignment, size);
}
}

void *operator new(std::size_t size) {
   count();
   if (void *p = __libc_malloc(size ? size : 1))
      return p;
   throw std::bad_alloc();
}
void *operator new[](std::size_t size) {
   return ::operator new(size);
}
void *operator new(std::size_t size, const std::nothrow_t &) noexcept {
   count();
   return __libc_malloc(size ? size : 1);
}
void *operator new[](std::size_t size, const std::nothrow_t &) noexcept {
   count();
   return __libc_malloc(size ? size : 1);
}
void *operator new(std::size_t size, std::align_val_t alignment) {
   count();
   if (void *p = __libc_memalign(std::size_t(alignment), size ? size : 1))
      return p;
   throw std::bad_alloc();
}
void *operator new[](std::size_t size, std::align_val_t alignment) {
   return ::operator new(size, alignment);
}
void operator delete(void *p) noexcept {
   __libc_free(p);
}
void operator delete[](void *p) noexcept {
   __libc_free(p);
}
void operator delete(void *p, std::size_t) noexcept {
   __libc_free(p);
}
void operator delete[](void *p, std::size_t) noexcept {
   __libc_free(p);
}
void operator delete(void *p, std::align_val_t) noexcept {
   __libc_free(p);
}
void operator delete[](void *p, std::align_val_t) noexcept {
   __libc_free(p);
}
void operator delete(void *p, std::size_t, std::align_val_t) noexcept {
   __libc_free(p);
}
void operator delete[](void *p, std::size_t, std::align_val_t) noexcept {
   __libc_free(p);
}
#endif // !__SANITIZE_ADDRESS__
