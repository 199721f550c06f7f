// Zero heap allocations in solve() and backward() after prepare(): the tests' heap counter
// (tests/support) and Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) around each step.
#include "random_qp.hpp"

#include <segue/qp/solver.hpp>

#include <catch2/catch.hpp>

#include "realtime.hpp"

#include <cstdlib>
#include <random>
#include <vector>

using segue::test::CountingScope;
using segue::test::RealtimeScope;

TEST_CASE("the allocation counter sees new, malloc and Eigen", "[qp][alloc]") {
   CountingScope c;
   // volatile: the compiler may otherwise drop an allocation whose memory is never used.
   std::vector<double> *volatile p = new std::vector<double>(100);
   void *volatile m = std::malloc(64);
   const long seen = c.count();
   std::free(m);
   delete p;
   CHECK(seen >= 3);
   CountingScope         e;
   const Eigen::VectorXd v = Eigen::VectorXd::Ones(100); // Eigen allocates with malloc
   CHECK(e.count() >= 1);
   CHECK(v.sum() == 100);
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
         RealtimeScope c;
         Status        st = s.solve(seq.problems[k]);
         st = s.solve(seq.problems[k], previous);
         if (st == Status::optimal) {
            ++optimal;
            s.backward(dl, g);
            s.backward_blend(dl, seq.W[k], seq.z_hat[k], bg);
         }
         previous.assign(s.result().active.indices.begin(), s.result().active.indices.end());
         total += c.count();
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
   RealtimeScope c;
   const Status  infeasible = s.solve(p);
   p.Q(3, 3) = 0;
   const Status not_convex = s.solve(p);
   const long   seen = c.count();
   CHECK(infeasible == Status::infeasible);
   CHECK(not_convex == Status::not_convex);
   CHECK(seen == 0);
}
