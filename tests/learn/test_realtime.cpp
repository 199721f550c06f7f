// evaluate() and skill_weights() are [realtime]: no heap allocation once the workspace exists.
#include "fixtures.hpp"

#include "segue/weights/weights.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

void *operator new(std::size_t size) {
   g_allocations.fetch_add(1, std::memory_order_relaxed);
   if (void *p = std::malloc(size == 0 ? 1 : size))
      return p;
   throw std::bad_alloc();
}
void operator delete(void *p) noexcept {
   std::free(p);
}
void operator delete(void *p, std::size_t) noexcept {
   std::free(p);
}

using namespace segue;
using namespace segue::weights;

TEST_CASE("evaluate and skill_weights do not allocate", "[learn][realtime]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 1);
   FullWeights     full(diagonal, {}, 2);
   for (const WeightModel *model :
        {static_cast<const WeightModel *>(&diagonal), static_cast<const WeightModel *>(&full)}) {
      auto            ws = model->make_workspace();
      Eigen::MatrixXd W(18, 18);
      Eigen::VectorXd w(4);
      const long      before = g_allocations.load();
      for (int t = 0; t < 100; ++t) {
         model->evaluate(t / 99.0, W, *ws);
         model->skill_weights(t / 99.0, w, *ws);
      }
      CHECK(g_allocations.load() - before == 0);
   }
}
