// The demonstration generator (demo_shapes.hpp): the non-monotone shapes of issue 19 have >= 30 %
// of their velocities increasing the best-fit quadratic Lyapunov function; the older shapes,
// which a quadratic Lyapunov function fits, have few.
#include "demo_shapes.hpp"

#include <catch2/catch.hpp>

using namespace segue::skills_test;

TEST_CASE("shapes: the non-monotone shapes defeat every quadratic Lyapunov function", "[shapes]") {
   for (const unsigned seed : {1u, 1001u}) {
      FamilyOptions o;
      o.seed = seed;
      for (const auto &shape : shapes_nonmonotone()) {
         INFO("shape " << shape << " seed " << seed);
         const auto demos = make_family(shape, o);
         for (const auto &d : demos) { // ends at the origin, at rest
            for (std::size_t k = 0; k < d.dim; ++k)
               CHECK(std::abs(d.at(d.size() - 1, k)) < 1e-12);
         }
         const LyapunovIncrease r = quadratic_lyapunov_increase(demos);
         CHECK(r.share >= 0.30);
         CHECK(r.share <= r.share_identity);
      }
      for (const auto &shape : {"angle", "worm", "spiral", "helix"}) {
         INFO("shape " << shape << " seed " << seed);
         CHECK(quadratic_lyapunov_increase(make_family(shape, o)).share < 0.1);
      }
   }
}
