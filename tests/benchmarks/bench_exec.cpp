// A control step of the paper's task: pick and place attractors on the wrist position +
// orientation, close and open joint targets on the 6 finger joints, weights switching smoothly
// along the phase, and the joint-space QP with position and velocity limits. The state is
// integrated between steps and the run restarts from q0 every 400 steps, so the active set changes
// as in a real run.
#include "skills.hpp"

#include "segue/exec/executor.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace segue;

namespace {

// The teacher's kind of schedule: a logistic switch from skill a to skill b at s = 0.5, per group.
class SwitchingWeights final : public exec::WeightSource {
 public:
   explicit SwitchingWeights(const BlendLayout &layout) : layout_(layout) {}
   void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept override {
      W.setZero();
      const double late = 1.0 / (1.0 + std::exp(-20.0 * (s - 0.5)));
      const double w[4] = {1.0 - late, late, late, 1.0 - late};
      for (std::size_t k = 0; k < layout_.skills.size(); ++k) {
         const auto &skill = layout_.skills[k];
         W.diagonal().segment(skill.z_offset, skill.z_dim).setConstant(w[k]);
      }
   }
   void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept override {
      const double late = 1.0 / (1.0 + std::exp(-20.0 * (s - 0.5)));
      w << 1.0 - late, late, late, 1.0 - late;
   }

 private:
   const BlendLayout &layout_;
};

void control_step(benchmark::State                  &state,
                  std::shared_ptr<robot::PlanarTree> robot,
                  Eigen::VectorXd                    q0) {
   test::PaperTask     task = test::paper_task();
   test::PoseAttractor pick({-8.5, 8.5}, test::pi), place({-5.5, -8.5}, -test::pi / 2);
   test::JointTarget   close(test::gripper_close), open(test::gripper_open);
   SwitchingWeights    weights(task.layout);
   exec::Executor      executor(task.layout, robot, task.bindings, {&pick, &place, &close, &open},
                                weights);
   executor.prepare();
   Eigen::VectorXd q = q0, qdot(q0.size());
   int             t = 0, faults = 0;
   for (auto _ : state) {
      const exec::StepStatus s = executor.step(q, t / 399.0, t * 0.01, qdot);
      faults += !s.ok();
      q += 0.01 * qdot;
      if (++t == 400) {
         t = 0;
         q = q0;
      }
      benchmark::DoNotOptimize(qdot.data());
   }
   if (faults)
      state.SkipWithError("a step faulted");
}

void BM_teacher_step(benchmark::State &state) {
   control_step(state, robot::paper_teacher(), test::teacher_q0());
}
void BM_student_step(benchmark::State &state) {
   control_step(state, robot::paper_student(), test::student_q0());
}

} // namespace

BENCHMARK(BM_teacher_step)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_student_step)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
