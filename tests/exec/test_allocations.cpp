// Counts every heap call of the process while control steps run: expected zero
// (tests/support/realtime.hpp).
#include "skills.hpp"

#include "segue/exec/executor.hpp"

#include <catch2/catch.hpp>

#include <limits>

#include "realtime.hpp"

using segue::test::CountingScope;
using segue::test::RealtimeScope;

using namespace segue;

namespace {

long allocations_over_steps(std::shared_ptr<robot::PlanarTree> robot,
                            const Eigen::VectorXd             &q0,
                            exec::ExecutorOptions              options = {},
                            Eigen::VectorXd                   *wrist = nullptr,
                            Eigen::VectorXd                   *first = nullptr) {
   test::PaperTask     task = test::paper_task();
   test::PoseAttractor pick({-8.5, 8.5}, test::pi), place({-5.5, -8.5}, -test::pi / 2);
   test::JointTarget   close(test::gripper_close), open(test::gripper_open);
   exec::FixedWeights  weights(task.layout, {0.7, 0.3, 0.4, 0.6});
   exec::Executor      executor(task.layout, robot, task.bindings, {&pick, &place, &close, &open},
                                weights, options);
   executor.prepare();
   if (first != nullptr) {
      *first = Eigen::VectorXd(executor.task_map().value_size());
      executor.quantity_values(q0, *first);
   }
   Eigen::VectorXd q = q0, qdot(q0.size());
   RealtimeScope   realtime;
   bool            ok = true;
   for (int t = 0; t < 200; ++t) {
      ok = executor.step(q, t / 199.0, t * 0.01, qdot).ok() && ok;
      q += 0.01 * qdot;
   }
   const long seen = realtime.count();
   REQUIRE(ok);
   if (wrist != nullptr) {
      *wrist = Eigen::VectorXd(executor.task_map().value_size());
      executor.quantity_values(q, *wrist);
   }
   return seen;
}

} // namespace

TEST_CASE("the interposer sees allocations") {
   CountingScope counter;
   auto         *p = new std::vector<int>(100);
   delete p;
   CHECK(counter.count() >= 2);
}

TEST_CASE("a control step of the teacher allocates nothing") {
   CHECK(allocations_over_steps(robot::paper_teacher(), test::teacher_q0()) == 0);
}

TEST_CASE("a control step with quantity bounds (a floor the run reaches) allocates nothing") {
   Eigen::VectorXd free, start, bounded;
   allocations_over_steps(robot::paper_teacher(), test::teacher_q0(), {}, &free, &start);
   // A bound halfway along the unbounded run's wrist height: reached, then held.
   const double          middle = 0.5 * (start[1] + free[1]);
   const bool            down = free[1] < start[1];
   exec::ExecutorOptions options;
   constexpr double      inf = std::numeric_limits<double>::infinity();
   options.quantity_bounds.push_back({0, 1, down ? middle : -inf, down ? inf : middle});
   options.quantity_bounds.push_back({0, 0, -50.0, 50.0});
   CHECK(allocations_over_steps(robot::paper_teacher(), test::teacher_q0(), options, &bounded) ==
         0);
   CHECK(bounded[1] == Approx(middle).margin(1e-3));
}

TEST_CASE("a control step of the student allocates nothing") {
   CHECK(allocations_over_steps(robot::paper_student(), test::student_q0()) == 0);
}

TEST_CASE("a faulted step allocates nothing either") {
   test::PaperTask     task = test::paper_task();
   test::PoseAttractor pick({-8.5, 8.5}, test::pi), place({-5.5, -8.5}, -test::pi / 2);
   test::JointTarget   close(test::gripper_close), open(test::gripper_open, 1e-3);
   exec::FixedWeights  weights(task.layout, {0.7, 0.3, 0.4, 0.6});
   for (const bool exclude : {false, true}) {
      exec::ExecutorOptions options;
      options.exclude_faulty_skills = exclude; // latch, or exclude 'open' and let 'close' take over
      exec::Executor executor(task.layout, robot::paper_teacher(), task.bindings,
                              {&pick, &place, &close, &open}, weights, options);
      executor.prepare();
      Eigen::VectorXd        q = test::teacher_q0(), qdot(10);
      RealtimeScope          realtime;
      const exec::StepStatus s = executor.step(q, 0, 0, qdot);
      executor.step(q, 0, 0, qdot);
      const long seen = realtime.count();
      if (exclude)
         CHECK(executor.exclusions().size() == 1);
      else
         CHECK(s.fault == exec::Fault::skill_error);
      CHECK(seen == 0);
   }
}
