// segue::Controller's real-time path: step() and the readers by name or index allocate nothing
// (tests/support/realtime.hpp: every heap call of the process, the plugins' included).
#include "controller_fixture.hpp"
#include "temp_dir.hpp"

#include <segue/controller.hpp>

#include <catch2/catch.hpp>

#include "realtime.hpp"

using segue::Controller;
using segue::test::RealtimeScope;

namespace {

// Steps a whole run; returns the heap calls seen while stepping and reading by name.
long allocations_over_run(Controller &c) {
   c.reset();
   Eigen::VectorXd q = c.q0(), qdot(c.dof());
   const int       wrist = c.quantity_index("wrist.position");
   double          sum = 0.0;
   bool            ok = true;
   RealtimeScope   realtime;
   for (int t = 0; t < c.planned_steps(); ++t) {
      ok = c.step(q, t * c.dt(), qdot).ok() && ok;
      q += c.dt() * qdot;
      sum += c.quantity("wrist.position")[0] + c.quantity(wrist)[1] + c.skill_weight("pick") +
             c.skill_weight(1) + c.phase();
      const Eigen::VectorXd &command = c.step(q, (t + 0.5) * c.dt()); // the owned buffer
      sum += command[0];
   }
   const long seen = realtime.count();
   REQUIRE(ok);
   REQUIRE(std::isfinite(sum));
   return seen;
}

} // namespace

TEST_CASE("a Controller step allocates nothing", "[controller][realtime]") {
   segue::task::test::TempDir dir;
   const auto                 model = (dir.path() / "teacher.model.json").string();
   segue::task::test::train_model(segue::task::test::teacher_manifest, model);
   Controller learned(segue::task::test::teacher_manifest, model);
   CHECK(allocations_over_run(learned) == 0);
   auto manual = Controller::manual(segue::task::test::teacher_manifest);
   CHECK(allocations_over_run(manual) == 0);
}

TEST_CASE("a faulted Controller step allocates nothing", "[controller][realtime]") {
   auto            c = Controller::manual(segue::task::test::teacher_manifest);
   Eigen::VectorXd q = c.q0(), qdot(c.dof());
   q[0] = std::numeric_limits<double>::infinity();
   RealtimeScope realtime;
   const bool    faulted = !c.step(q, 0.0, qdot).ok() && !c.step(q, 0.01, qdot).ok();
   CHECK(realtime.count() == 0);
   CHECK(faulted);
}
