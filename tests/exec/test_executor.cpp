#include "skills.hpp"

#include "segue/exec/executor.hpp"
#include "segue/exec/run.hpp"

#include <catch2/catch.hpp>

#include <Eigen/QR>

#include <cmath>

using namespace segue;
using namespace segue::exec;
using segue::test::pi;

namespace {

struct Rig {
   test::PaperTask                    task;
   std::shared_ptr<robot::PlanarTree> robot;
   test::PoseAttractor                pick;
   test::PoseAttractor                place;
   test::JointTarget                  close;
   test::JointTarget                  open;
   FixedWeights                       weights;
   Executor                           executor;

   Rig(std::shared_ptr<robot::PlanarTree> r,
       std::vector<double>                w,
       ExecutorOptions                    options = {},
       std::vector<double>                close_target = test::gripper_close)
       : task(test::paper_task()), robot(std::move(r)), pick({-8.5, 8.5}, pi),
         place({-5.5, -8.5}, -pi / 2), close(std::move(close_target)), open(test::gripper_open),
         weights(task.layout, std::move(w)),
         executor(
             task.layout, robot, task.bindings, {&pick, &place, &close, &open}, weights, options) {}
};

double wrist_angle(const Eigen::VectorXd &values) {
   return std::atan2(values[3], values[2]);
}

} // namespace

TEST_CASE("two attractors blended by a constant W bring the teacher to the blended goal") {
   Rig              rig(robot::paper_teacher(), {0.7, 0.3, 0.25, 0.75});
   const Trajectory out = run(rig.executor, test::teacher_q0(), {800, 0});
   REQUIRE(out.status.ok());
   REQUIRE(out.completed == 800);
   const Eigen::VectorXd last = out.values.bottomRows(1).transpose();
   // Fixed point of Σ w_k (ξ̂_k − ξ) = 0 for identical linear attractors: the weighted mean goal.
   const Eigen::Vector2d blended =
       0.7 * Eigen::Vector2d(-8.5, 8.5) + 0.3 * Eigen::Vector2d(-5.5, -8.5);
   CHECK((last.head<2>() - blended).norm() < 1e-6);
   // Orientation: a fixed point of 0.7·Log_θ(π) + 0.3·Log_θ(−π/2) = 0 (0.55π or, across the wrap,
   // −0.85π: this start reaches the latter).
   const double theta = wrist_angle(last);
   CHECK(std::abs(0.7 * std::remainder(pi - theta, 2 * pi) +
                  0.3 * std::remainder(-pi / 2 - theta, 2 * pi)) < 1e-6);
   CHECK(std::abs(theta + 0.85 * pi) < 1e-6);
   // Gripper joints: the weighted mean of close and open targets.
   for (int i = 0; i < 6; ++i)
      CHECK(last[4 + i] == Approx(0.25 * test::gripper_close[std::size_t(i)] +
                                  0.75 * test::gripper_open[std::size_t(i)])
                               .margin(1e-6));
   // The recorded weights are the skills'.
   CHECK(out.skill_weights(10, 0) == 0.7);
   CHECK(out.skill_weights(10, 3) == 0.75);
   CHECK(out.phase[0] == 0.0);
   CHECK(out.phase[799] == 1.0);
}

TEST_CASE("without limits a step is the reference's q ← q + K · (weighted least-squares step)") {
   ExecutorOptions options;
   options.position_limits = options.velocity_limits = false;
   options.damping = 1e-8;
   Rig rig(robot::paper_teacher(), {0.6, 0.4, 0.5, 0.5}, options);
   rig.executor.prepare();
   const Eigen::VectorXd q = test::teacher_q0();
   Eigen::VectorXd       qdot(10);
   REQUIRE(rig.executor.step(q, 0.3, 0.0, qdot).ok());
   // Independent oracle: e from the attractors' errors, J, W; min-norm weighted least squares.
   robot::TaskMap map(rig.robot, {{"p", Geometry::euclidean, 2, rig.task.bindings[0]},
                                  {"o", Geometry::unit_vector, 2, rig.task.bindings[1]},
                                  {"g", Geometry::euclidean, 6, rig.task.bindings[2]}});
   map.update(q);
   Eigen::MatrixXd J(18, 10);
   Eigen::VectorXd e(18), w(18);
   const double    theta = std::atan2(map.value(1)[1], map.value(1)[0]);
   const auto      angle = [](double a) { return std::remainder(a, 2 * pi); };
   J << map.jacobian(0), map.jacobian(1), map.jacobian(0), map.jacobian(1), map.jacobian(2),
       map.jacobian(2);
   e.segment<2>(0) = Eigen::Vector2d(-8.5, 8.5) - map.value(0);
   e[2] = angle(pi - theta);
   e.segment<2>(3) = Eigen::Vector2d(-5.5, -8.5) - map.value(0);
   e[5] = angle(-pi / 2 - theta);
   for (int i = 0; i < 6; ++i) {
      e[6 + i] = test::gripper_close[std::size_t(i)] - q[4 + i];
      e[12 + i] = test::gripper_open[std::size_t(i)] - q[4 + i];
   }
   w << Eigen::VectorXd::Constant(3, 0.6), Eigen::VectorXd::Constant(3, 0.4),
       Eigen::VectorXd::Constant(12, 0.5);
   const Eigen::MatrixXd sqrtW = w.cwiseSqrt().asDiagonal();
   const Eigen::VectorXd step =
       (sqrtW * J).completeOrthogonalDecomposition().solve(sqrtW * e); // min-norm WLS
   CHECK((qdot * 0.01 - 0.05 * step).cwiseAbs().maxCoeff() < 1e-7);
}

TEST_CASE("a joint target beyond a limit stops at the limit; velocities stay within theirs") {
   std::vector<double> beyond = test::gripper_close;
   beyond[0] = 7.0; // lf0 target above 2π − 0.2
   ExecutorOptions options;
   options.gain = 0.5; // large steps so that the velocity bound binds
   Rig              rig(robot::paper_teacher(), {0.5, 0.5, 1.0, 1e-3}, options, beyond);
   const Trajectory out = run(rig.executor, test::teacher_q0(), {300, 0});
   REQUIRE(out.status.ok());
   const double upper = robot::paper_position_limit;
   CHECK(out.q.col(4).maxCoeff() <= upper + 1e-9);
   CHECK(out.q(300, 4) == Approx(upper).margin(1e-9));
   CHECK(out.qdot.cwiseAbs().maxCoeff() <= 10.0 + 1e-9);
   CHECK(out.qdot.cwiseAbs().maxCoeff() >= 10.0 - 1e-9); // the bound was active at the start
}

TEST_CASE("a NaN-producing skill yields a zero command naming the skill, and the executor holds") {
   test::PaperTask       task = test::paper_task(Level::velocity, false);
   const auto            teacher = robot::paper_teacher();
   robot::TaskMap        map(teacher, {{"p", Geometry::euclidean, 2, task.bindings[0]}});
   const Eigen::VectorXd q0 = test::teacher_q0();
   map.update(q0);
   // The place skill's goal is the wrist itself: (g − x)/|g − x| = 0/0 at the first step.
   test::ConstantSpeedAttractor pick({-8.5, 8.5}, 1.0), place(map.value(0), 1.0);
   test::JointTarget            close(test::gripper_close), open(test::gripper_open);
   FixedWeights                 weights(task.layout, {0.5, 0.5, 0.5, 0.5});
   ExecutorOptions              strict;
   strict.exclude_faulty_skills = false; // the first skill fault latches a zero command
   Executor executor(task.layout, teacher, task.bindings, {&pick, &place, &close, &open}, weights,
                     strict);
   executor.prepare();
   Eigen::VectorXd  qdot = Eigen::VectorXd::Constant(10, 42.0);
   const StepStatus s = executor.step(q0, 0.0, 0.0, qdot);
   CHECK(s.fault == Fault::skill_non_finite);
   CHECK(s.skill == 1);
   CHECK(s.step == 0);
   CHECK_THAT(std::string(s.message), Catch::Contains("skill 'place'"));
   CHECK(qdot.isZero());
   CHECK(executor.record().qdot.isZero());
   qdot.setConstant(1.0);
   const StepStatus later = executor.step(q0 + Eigen::VectorXd::Constant(10, 0.1), 0.1, 0.01, qdot);
   CHECK(later.fault == Fault::skill_non_finite);
   CHECK(later.step == 0); // where it happened, not where we are
   CHECK(qdot.isZero());
   executor.reset();
   CHECK(executor.step(q0 + Eigen::VectorXd::Constant(10, 0.1), 0.1, 0.01, qdot).ok());
   CHECK(!qdot.isZero());
}

TEST_CASE("a skill error stops the run at its step with the skill's code and message") {
   test::PaperTask     task = test::paper_task();
   const auto          teacher = robot::paper_teacher();
   test::PoseAttractor pick({-8.5, 8.5}, pi), place({-5.5, -8.5}, -pi / 2);
   // The open skill refuses once the close skill has pulled the fingers far from its target.
   test::JointTarget close(test::gripper_close), open(test::gripper_open, 0.4);
   FixedWeights      weights(task.layout, {0.5, 0.5, 0.999, 0.001});
   ExecutorOptions   strict;
   strict.exclude_faulty_skills = false;
   Executor executor(task.layout, teacher, task.bindings, {&pick, &place, &close, &open}, weights,
                     strict);
   Eigen::VectorXd q0 = test::teacher_q0();
   for (int i = 0; i < 6; ++i)
      q0[4 + i] = test::gripper_open[std::size_t(i)];
   const Trajectory out = run(executor, q0, {400, 0});
   REQUIRE(out.status.fault == Fault::skill_error);
   CHECK(out.status.skill == 3);
   CHECK(out.status.code == 7);
   CHECK(out.status.step == out.completed);
   CHECK(out.completed > 5);
   CHECK_THAT(out.message, Catch::Contains("skill 'open' failed with code 7") &&
                               Catch::Contains("too far from the target"));
   CHECK(out.q.rows() == out.completed + 1);
}

TEST_CASE("a faulty skill is excluded and the rest of its group takes over") {
   test::PaperTask       task = test::paper_task(Level::velocity, false);
   const auto            teacher = robot::paper_teacher();
   robot::TaskMap        map(teacher, {{"p", Geometry::euclidean, 2, task.bindings[0]}});
   const Eigen::VectorXd q0 = test::teacher_q0();
   map.update(q0);
   // As above, the place skill gives 0/0 at the first step; pick alone must now drive the wrist.
   test::ConstantSpeedAttractor pick({-8.5, 8.5}, 1.0), place(map.value(0), 1.0);
   test::ConstantSpeedAttractor pick_alone({-8.5, 8.5}, 1.0), place_unused({0.0, 0.0}, 1.0);
   test::JointTarget            close(test::gripper_close), open(test::gripper_open);
   FixedWeights                 weights(task.layout, {0.5, 0.5, 0.5, 0.5});
   FixedWeights                 pick_only(task.layout, {1.0, 0.0, 0.5, 0.5});
   Executor executor(task.layout, teacher, task.bindings, {&pick, &place, &close, &open}, weights);
   Executor reference(task.layout, teacher, task.bindings,
                      {&pick_alone, &place_unused, &close, &open}, pick_only);
   executor.prepare();
   reference.prepare();
   Eigen::VectorXd  qdot(10), expected(10);
   const StepStatus s = executor.step(q0, 0.0, 0.0, qdot);
   REQUIRE(s.ok());
   REQUIRE(executor.exclusions().size() == 1);
   CHECK(executor.exclusions()[0].skill == 1);
   CHECK(executor.exclusions()[0].step == 0);
   CHECK(executor.exclusions()[0].fault == Fault::skill_non_finite);
   CHECK(executor.record().skill_weights[0] == Approx(1.0)); // 0.5 renormalised over {pick}
   CHECK(executor.record().skill_weights[1] == 0.0);
   REQUIRE(reference.step(q0, 0.0, 0.0, expected).ok());
   CHECK((qdot - expected).cwiseAbs().maxCoeff() < 1e-9); // the same command as pick alone
   // Excluded from then on: later steps neither call it nor fault.
   REQUIRE(executor.step(q0 + 0.01 * qdot, 0.1, 0.01, qdot).ok());
   CHECK(executor.exclusions().size() == 1);
   executor.reset();
   CHECK(executor.exclusions().empty());
}

TEST_CASE("non-finite q, a joint beyond its limit and an undamped redundant QP are task faults") {
   Rig             rig(robot::paper_teacher(), {0.5, 0.5, 0.5, 0.5});
   Eigen::VectorXd qdot(10);
   CHECK(rig.executor.step(test::teacher_q0(), 0, 0, qdot).fault == Fault::not_prepared);
   rig.executor.prepare();
   Eigen::VectorXd q = test::teacher_q0();
   q[2] = std::nan("");
   StepStatus s = rig.executor.step(q, 0, 0, qdot);
   CHECK(s.fault == Fault::bad_input);
   CHECK(s.constraint == 2);
   rig.executor.reset();
   q = test::teacher_q0();
   q[6] = -7.0;
   s = rig.executor.step(q, 0, 0, qdot);
   CHECK(s.fault == Fault::joint_limit);
   CHECK(s.constraint == 6);
   CHECK_THAT(std::string(s.message), Catch::Contains("joint 'lf2'"));
   CHECK(qdot.isZero());

   // A measured overshoot within the tolerance is driven back, not faulted.
   rig.executor.reset();
   q = test::teacher_q0();
   q[0] = robot::paper_position_limit + 5e-4;
   REQUIRE(rig.executor.step(q, 0, 0, qdot).ok());
   CHECK(qdot[0] * 0.01 <= -5e-4 + 1e-12);

   ExecutorOptions undamped;
   undamped.damping = 0.0;
   Rig redundant(robot::paper_student(), {0.5, 0.5, 0.5, 0.5}, undamped);
   redundant.executor.prepare();
   Eigen::VectorXd qd(16);
   s = redundant.executor.step(test::student_q0(), 0, 0, qd);
   CHECK(s.fault == Fault::qp_failed);
   CHECK(s.qp_status != qp::Status::optimal);
   CHECK(qd.isZero());
}

TEST_CASE("the redundant 10-DoF student gives finite, bounded commands and reaches the pick goal") {
   Rig              rig(robot::paper_student(), {1.0, 1e-9, 1.0, 1e-9});
   const Trajectory out = run(rig.executor, test::student_q0(), {400, 200});
   REQUIRE(out.status.ok());
   CHECK(out.qdot.allFinite());
   CHECK(out.qdot.cwiseAbs().maxCoeff() <= 10.0 + 1e-9);
   const double lim = robot::paper_position_limit;
   CHECK(out.q.cwiseAbs().maxCoeff() <= lim + 1e-9);
   const Eigen::VectorXd last = out.values.bottomRows(1).transpose();
   CHECK((last.head<2>() - Eigen::Vector2d(-8.5, 8.5)).norm() < 1e-3);
   CHECK(std::abs(std::remainder(wrist_angle(last) - pi, 2 * pi)) < 1e-3);
   // Damping keeps the null-space motion small: the joints settle too.
   CHECK(out.qdot.bottomRows(1).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("executor construction rejects mismatched skills, bindings and options") {
   test::PaperTask     task = test::paper_task();
   test::PoseAttractor pick({0, 0}, 0);
   FixedWeights        weights(task.layout, {1, 1, 1, 1});
   const auto          teacher = robot::paper_teacher();
   CHECK_THROWS_WITH(Executor(task.layout, teacher, task.bindings, {&pick}, weights),
                     Catch::Contains("1 skill evaluators for 4 skills"));
   auto bindings = task.bindings;
   bindings[0].frame = "elbow";
   CHECK_THROWS_WITH(
       Executor(task.layout, teacher, bindings, {&pick, &pick, &pick, &pick}, weights),
       Catch::Contains("'elbow' is not a frame"));
   ExecutorOptions bad;
   bad.dt = 0.0;
   CHECK_THROWS_WITH(
       Executor(task.layout, teacher, task.bindings, {&pick, &pick, &pick, &pick}, weights, bad),
       Catch::Contains("dt must be"));
   CHECK_THROWS_AS(FixedWeights(task.layout, {1, -1, 1, 1}), std::invalid_argument);
}

TEST_CASE("a quantity bound holds when the blended target lies beyond it; unreached, it changes "
          "nothing") {
   // place's goal (−5.5, −8.5) is below a floor y ≥ −6: the wrist must stop on the floor and
   // slide along it to the goal's x (the weighted least-squares point on the floor).
   const std::vector<double> w{1e-9, 1.0, 1.0, 1e-9};
   Rig                       free(robot::paper_teacher(), w);
   const Trajectory          unbounded = run(free.executor, test::teacher_q0(), {600, 0});
   REQUIRE(unbounded.status.ok());
   REQUIRE(unbounded.values(0, 1) > -6.0);
   REQUIRE(unbounded.values.col(1).minCoeff() < -8.0); // without the floor it goes through

   ExecutorOptions floor;
   floor.quantity_bounds.push_back({0, 1, -6.0, std::numeric_limits<double>::infinity()});
   Rig              bounded(robot::paper_teacher(), w, floor);
   const Trajectory out = run(bounded.executor, test::teacher_q0(), {600, 0});
   REQUIRE(out.status.ok());
   // Linearised rows: the step's second-order error is the only violation, far below the step.
   CHECK(out.values.col(1).minCoeff() >= -6.0 - 1e-3);
   const Eigen::VectorXd last = out.values.bottomRows(1).transpose();
   CHECK(last[1] == Approx(-6.0).margin(1e-3));
   CHECK(last[0] == Approx(-5.5).margin(1e-2));

   // A bound the run never reaches (and an infinite side) gives the same trajectory bit for bit.
   ExecutorOptions far;
   far.quantity_bounds.push_back({0, 1, -50.0, 50.0});
   Rig              loose(robot::paper_teacher(), w, far);
   const Trajectory same = run(loose.executor, test::teacher_q0(), {600, 0});
   REQUIRE(same.status.ok());
   CHECK(same.q == unbounded.q);

   // Bad bounds are rejected at construction.
   for (const QuantityBound &b : {QuantityBound{1, 0, -1.0, 1.0}, QuantityBound{0, 2, -1.0, 1.0},
                                  QuantityBound{0, 0, 1.0, -1.0}, QuantityBound{7, 0, 0.0, 1.0}}) {
      ExecutorOptions bad;
      bad.quantity_bounds.push_back(b);
      CHECK_THROWS_AS(Rig(robot::paper_teacher(), w, bad), std::invalid_argument);
   }
}
