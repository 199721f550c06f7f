// Counts every heap allocation of the process while URDF kinematics run after make_cache():
// expected zero (STYLE.md §4), KDL's solvers included.
#include "segue/robot/urdf_chain.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

namespace {

std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void note() noexcept {
   if (counting.load(std::memory_order_relaxed))
      allocations.fetch_add(1, std::memory_order_relaxed);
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

using namespace segue::robot;

namespace {

// 100 steps of forward() and every frame's position and orientation Jacobian.
long allocations_over_steps(const UrdfChain &model) {
   const int       n = model.dof(), frames = int(model.frame_names().size());
   auto            cache = model.make_cache();
   Eigen::VectorXd q(n), p(3), x(4);
   Eigen::MatrixXd Jp(3, n), Jr(3, n);
   allocations = 0;
   counting = true;
   for (int t = 0; t < 100; ++t) {
      for (int i = 0; i < n; ++i) {
         const JointLimits &l = model.limits()[std::size_t(i)];
         q[i] = l.lower + (l.upper - l.lower) * ((t * 7 + i * 3) % 11) / 10.0;
      }
      model.forward(q, *cache);
      for (int f = 0; f < frames; ++f) {
         model.frame_position(*cache, f, p);
         model.frame_orientation(*cache, f, x);
         model.position_jacobian(*cache, f, Jp);
         model.orientation_jacobian(*cache, f, Jr);
      }
   }
   counting = false;
   return allocations.load();
}

} // namespace

TEST_CASE("the interposer sees allocations") {
   counting = true;
   allocations = 0;
   auto *p = new std::vector<int>(100);
   delete p;
   counting = false;
   CHECK(allocations.load() >= 2);
}

TEST_CASE("WAM kinematics after make_cache allocate nothing") {
   const auto model =
       UrdfChain::load(SEGUE_ROBOTS_DIR "/wam.urdf", {"/wam_base", {"/wam7"}, {{"tool", "/wam7"}}});
   CHECK(allocations_over_steps(*model) == 0);
}

TEST_CASE("two-arm Atlas kinematics after make_cache allocate nothing") {
   const auto model = UrdfChain::load(SEGUE_ROBOTS_DIR "/atlas_v3_no_head.urdf",
                                      {"pelvis", {"l_hand", "r_hand"}, {}});
   CHECK(allocations_over_steps(*model) == 0);
}
