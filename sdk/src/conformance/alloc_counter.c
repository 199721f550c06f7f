/* libsegue_alloc_counter.so: an LD_PRELOAD shim that counts heap allocations while enabled.
 * `segue check-plugin` preloads it into the child that runs the allocation checks; the child
 * finds the controls below with dlsym(RTLD_DEFAULT, ...). Every call forwards to glibc's own
 * allocator (__libc_*), so memory from before, during and after counting mixes freely.
 * glibc 2.34+ has no malloc hooks, hence interposition. Not for sanitizer builds. */
#include <errno.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#define EXPORT __attribute__((visibility("default")))

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t count, size_t size);
extern void *__libc_realloc(void *ptr, size_t size);
extern void  __libc_free(void *ptr);
extern void *__libc_memalign(size_t alignment, size_t size);
extern void *__libc_valloc(size_t size);
extern void *__libc_pvalloc(size_t size);

static atomic_int   enabled;
static atomic_ulong allocations;
static atomic_ulong frees;

EXPORT void segue_alloc_counter_enable(int on) {
   atomic_store(&enabled, on);
}
EXPORT unsigned long segue_alloc_counter_allocations(void) {
   return atomic_load(&allocations);
}
EXPORT unsigned long segue_alloc_counter_frees(void) {
   return atomic_load(&frees);
}

static void count_alloc(void) {
   if (atomic_load_explicit(&enabled, memory_order_relaxed))
      atomic_fetch_add_explicit(&allocations, 1, memory_order_relaxed);
}
static void count_free(void) {
   if (atomic_load_explicit(&enabled, memory_order_relaxed))
      atomic_fetch_add_explicit(&frees, 1, memory_order_relaxed);
}

EXPORT void *malloc(size_t size) {
   count_alloc();
   return __libc_malloc(size);
}
EXPORT void *calloc(size_t count, size_t size) {
   count_alloc();
   return __libc_calloc(count, size);
}
EXPORT void *realloc(void *ptr, size_t size) {
   count_alloc();
   return __libc_realloc(ptr, size);
}
EXPORT void free(void *ptr) {
   if (ptr != NULL)
      count_free();
   __libc_free(ptr);
}
EXPORT void *memalign(size_t alignment, size_t size) {
   count_alloc();
   return __libc_memalign(alignment, size);
}
EXPORT void *aligned_alloc(size_t alignment, size_t size) {
   count_alloc();
   return __libc_memalign(alignment, size);
}
EXPORT int posix_memalign(void **out, size_t alignment, size_t size) {
   if (alignment % sizeof(void *) != 0 || (alignment & (alignment - 1)) != 0)
      return EINVAL;
   count_alloc();
   void *p = __libc_memalign(alignment, size);
   if (p == NULL && size != 0)
      return ENOMEM;
   *out = p;
   return 0;
}
EXPORT void *valloc(size_t size) {
   count_alloc();
   return __libc_valloc(size);
}
EXPORT void *pvalloc(size_t size) {
   count_alloc();
   return __libc_pvalloc(size);
}
