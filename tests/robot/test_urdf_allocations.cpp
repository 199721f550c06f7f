// Counts every heap call of the process while URDF kinematics run after make_cache(): expected
// zero, KDL's solvers included (tests/support/realtime.hpp).
#include "segue/robot/urdf_chain.hpp"

#include <catch2/catch.hpp>

#include "realtime.hpp"

using segue::test::CountingScope;
using segue::test::RealtimeScope;

using namespace segue::robot;

namespace {

// 100 steps of forward() and every frame's position and orientation Jacobian.
long allocations_over_steps(const UrdfChain &model) {
   const int       n = model.dof(), frames = int(model.frame_names().size());
   auto            cache = model.make_cache();
   Eigen::VectorXd q(n), p(3), x(4);
   Eigen::MatrixXd Jp(3, n), Jr(3, n);
   RealtimeScope   realtime;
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
   return realtime.count();
}

} // namespace

TEST_CASE("the interposer sees allocations") {
   CountingScope counter;
   auto         *p = new std::vector<int>(100);
   delete p;
   CHECK(counter.count() >= 2);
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
