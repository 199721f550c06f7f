// Zero heap allocations in solve() and backward() after prepare(): global operator new/delete and
// malloc/free are interposed in this executable by counting wrappers around glibc's allocator.
#include "random_qp.hpp"

#include <segue/qp/solver.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

extern "C" {
void *__libc_malloc(std::size_t size);
void  __libc_free(void *ptr);
void *__libc_calloc(std::size_t count, std::size_t size);
void *__libc_realloc(void *ptr, std::size_t size);
void *__libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
void              count() noexcept {
                if (counting.load(std::memory_order_relaxed)) {
                   allocations.fetch_add(1, std::memory_order_relaxed);
   }
}
} // namespace

extern "C" {
void *malloc(std::size_t size) {
   count();
   return __libc_malloc(size);
}
void free(void *ptr) {
   __libc_free(ptr);
}
void *calloc(std::size_t n, std::size_t size) {
   count();
   return __libc_calloc(n, size);
}
void *realloc(void *ptr, std::size_t size) {
   count();
   return __libc_realloc(ptr, size);
}
void *aligned_alloc(std::size_t alignment, std::size_t size) {
   count();
   return __libc_memalign(alignment, size);
}
void *memalign(std::size_t alignment, std::size_t size) {
   count();
   return __libc_memalign(alignment, size);
}
int posix_memalign(void **out, std::size_t alignment, std::size_t size) {
   count();
   *out = __libc_memalign(alignment, size);
   return *out != nullptr ? 0 : ENOMEM;
}
}

void *operator new(std::size_t size) {
   if (void *p = std::malloc(size)) {
      return p;
   }
   throw std::bad_alloc();
}
void *operator new[](std::size_t size) {
   return operator new(size);
}
void *operator new(std::size_t size, const std::nothrow_t &) noexcept {
   return std::malloc(size);
}
void *operator new[](std::size_t size, const std::nothrow_t &) noexcept {
   return std::malloc(size);
}
void *operator new(std::size_t size, std::align_val_t al) {
   if (void *p = aligned_alloc(static_cast<std::size_t>(al), size)) {
      return p;
   }
   throw std::bad_alloc();
}
void *operator new[](std::size_t size, std::align_val_t al) {
   return operator new(size, al);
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
void operator delete(void *p, std::align_val_t) noexcept {
   std::free(p);
}
void operator delete[](void *p, std::align_val_t) noexcept {
   std::free(p);
}
void operator delete(void *p, std::size_t, std::align_val_t) noexcept {
   std::free(p);
}
void operator delete[](void *p, std::size_t, std::align_val_t) noexcept {
   std::free(p);
}

namespace {
struct Counter {
   Counter() {
      allocations = 0;
      counting = true;
   }
   ~Counter() { counting = false; }
   long stop() {
      counting = false;
      return allocations.load();
   }
};
} // namespace

TEST_CASE("the allocation counter sees new and malloc", "[qp][alloc]") {
   Counter    c;
   auto      *p = new std::vector<double>(100);
   void      *m = std::malloc(64);
   const long seen = c.stop();
   std::free(m);
   delete p;
   CHECK(seen >= 3);
}

TEST_CASE("solve, warm solve and backward do not allocate after prepare", "[qp][alloc]") {
   using namespace segue::qp;
   std::mt19937_64 rng(3);
   for (const int n : {2, 10, 33, 60, 100}) {
      const auto seq = testing::drifting_sequence(rng, n, n / 4, n / 2, 30);
      Solver     s;
      s.prepare(seq.sizes);
      Gradient g;
      g.resize(seq.sizes);
      BlendGradient bg;
      bg.resize(n);
      std::vector<int> previous;
      previous.reserve(static_cast<std::size_t>(n));
      const Eigen::VectorXd dl = Eigen::VectorXd::Ones(n);
      long                  total = 0;
      int                   optimal = 0;
      for (std::size_t k = 0; k < seq.problems.size(); ++k) {
         Counter c;
         Status  st = s.solve(seq.problems[k]);
         st = s.solve(seq.problems[k], previous);
         if (st == Status::optimal) {
            ++optimal;
            s.backward(dl, g);
            s.backward_blend(dl, seq.W[k], seq.z_hat[k], bg);
         }
         previous.assign(s.result().active.indices.begin(), s.result().active.indices.end());
         total += c.stop();
      }
      INFO("n " << n);
      CHECK(optimal == static_cast<int>(seq.problems.size()));
      CHECK(total == 0);
   }
   // Non-optimal paths (infeasible, not convex) must not allocate either.
   Solver      s;
   const Sizes sizes{4, 1, 2, true};
   s.prepare(sizes);
   Problem p;
   p.resize(sizes);
   p.Q.setIdentity();
   p.A << 0, 0, 1, 1;
   p.G << 1, 0, 0, 0, -1, 0, 0, 0;
   p.h << 0, -1;
   Counter      c;
   const Status infeasible = s.solve(p);
   p.Q(3, 3) = 0;
   const Status not_convex = s.solve(p);
   const long   seen = c.stop();
   CHECK(infeasible == Status::infeasible);
   CHECK(not_convex == Status::not_convex);
   CHECK(seen == 0);
}
