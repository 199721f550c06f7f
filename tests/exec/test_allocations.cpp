// Counts every heap allocation of the process while control steps run: expected zero
// (docs/execution.md: a control step never allocates).
#include "skills.hpp"

#include "segue/exec/executor.hpp"

#include <catch2/catch.hpp>

#include "counting_allocator.hpp"

using segue::test::allocations;
using segue::test::counting;

using namespace segue;

namespace {

long allocations_over_steps(std::shared_ptr<robot::PlanarTree> robot, const Eigen::VectorXd &q0) {
   test::PaperTask     task = test::paper_task();
   test::PoseAttractor pick({-8.5, 8.5}, test::pi), place({-5.5, -8.5}, -test::pi / 2);
   test::JointTarget   close(test::gripper_close), open(test::gripper_open);
   exec::FixedWeights  weights(task.layout, {0.7, 0.3, 0.4, 0.6});
   exec::Executor      executor(task.layout, robot, task.bindings, {&pick, &place, &close, &open},
                                weights);
   executor.prepare();
   Eigen::VectorXd q = q0, qdot(q0.size());
   allocations = 0;
   counting = true;
   bool ok = true;
   for (int t = 0; t < 200; ++t) {
      ok = executor.step(q, t / 199.0, t * 0.01, qdot).ok() && ok;
      q += 0.01 * qdot;
   }
   counting = false;
   REQUIRE(ok);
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

TEST_CASE("a control step of the teacher allocates nothing") {
   CHECK(allocations_over_steps(robot::paper_teacher(), test::teacher_q0()) == 0);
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
      Eigen::VectorXd q = test::teacher_q0(), qdot(10);
      allocations = 0;
      counting = true;
      const exec::StepStatus s = executor.step(q, 0, 0, qdot);
      executor.step(q, 0, 0, qdot);
      counting = false;
      if (exclude)
         CHECK(executor.exclusions().size() == 1);
      else
         CHECK(s.fault == exec::Fault::skill_error);
      CHECK(allocations.load() == 0);
   }
}
