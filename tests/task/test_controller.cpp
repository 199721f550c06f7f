// segue::Controller against `segue run`: stepped from the caller's loop with the caller's clock, it
// reproduces the trajectory.csv run_task writes (joints, phase, quantities and weights by name);
// its misuses and bad inputs are exceptions with one-line messages, its faults a status.
#include "controller_fixture.hpp"
#include "temp_dir.hpp"

#include <segue/controller.hpp>
#include <segue/task/csv_table.hpp>
#include <segue/task/errors.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

using Catch::Matchers::Contains;
using segue::Controller;
using namespace segue::task;

namespace {

// Steps `c` the way exec::run does (q ← q + q̇·dt, time t·dt) and compares every row of `csv`, the
// trajectory.csv of the same run: exactly, as %.17g round-trips doubles.
void expect_reproduces(Controller &c, const CsvTable &csv) {
   REQUIRE(long(c.planned_steps()) == csv.rows.rows());
   c.reset();
   Eigen::VectorXd q = c.q0();
   const auto     &joints = c.joint_names();
   long            differ = 0;
   for (int t = 0; t < c.planned_steps(); ++t) {
      const Eigen::VectorXd &qdot = c.step(q, t * c.dt());
      REQUIRE(c.status().ok());
      // Quantities and weights of the step: of the measured q, i.e. the row before.
      if (t > 0)
         for (const auto &name : c.quantity_names()) {
            const auto value = c.quantity(name);
            for (long i = 0; i < value.size(); ++i)
               differ +=
                   value[i] != csv.rows(t - 1, csv.column(name + "[" + std::to_string(i) + "]"));
         }
      for (const auto &name : c.skill_names())
         differ += c.skill_weight(name) != csv.rows(t, csv.column("w_" + name));
      differ += c.phase() != csv.rows(t, csv.column("phase"));
      q += c.dt() * qdot;
      for (std::size_t j = 0; j < joints.size(); ++j)
         differ += q[long(j)] != csv.rows(t, csv.column("q_" + joints[j]));
   }
   CHECK(c.finished());
   CHECK(differ == 0);
}

} // namespace

TEST_CASE("a Controller reproduces segue run's trajectory.csv", "[controller]") {
   test::TempDir dir;
   const auto    model = (dir.path() / "teacher.model.json").string();
   test::train_model(test::teacher_manifest, model);

   SECTION("learned weights (segue run --model)") {
      auto task = load_task(test::teacher_manifest);
      write_run((dir.path() / "run").string(), task, run_task(task, *load_model_file(model, task)));
      Controller c(test::teacher_manifest, model);
      expect_reproduces(c, read_csv((dir.path() / "run" / "trajectory.csv").string()));
   }
   SECTION("the manual sequence (segue run --manual)") {
      auto task = load_task(test::teacher_manifest);
      write_run((dir.path() / "run").string(), task, run_task_manual(task));
      auto c = Controller::manual(test::teacher_manifest);
      expect_reproduces(c, read_csv((dir.path() / "run" / "trajectory.csv").string()));
   }
   SECTION("a second run after reset() is the first one again") {
      auto task = load_task(test::teacher_manifest);
      write_run((dir.path() / "run").string(), task, run_task(task, *load_model_file(model, task)));
      const auto csv = read_csv((dir.path() / "run" / "trajectory.csv").string());
      Controller c(test::teacher_manifest, model);
      expect_reproduces(c, csv);
      expect_reproduces(c, csv);
   }
}

TEST_CASE("a Controller's clock starts at the first step after reset", "[controller]") {
   test::TempDir dir;
   const auto    model = (dir.path() / "teacher.model.json").string();
   test::train_model(test::teacher_manifest, model);
   Controller      c(test::teacher_manifest, model);
   Eigen::VectorXd q = c.q0(), qdot(c.dof());
   const double    t0 = 12345.678; // a robot's clock
   const int       n = c.task().manifest.execution.steps;
   c.step(q, t0, qdot);
   CHECK(c.phase() == 0.0);
   c.step(q, t0 + 0.5 * (n - 1) * c.dt(), qdot);
   CHECK(c.phase() == Approx(0.5).epsilon(1e-12));
   c.step(q, t0 + 10.0 * n * c.dt(), qdot);
   CHECK(c.phase() == 1.0);
   c.reset();
   c.step(q, 3.0, qdot);
   CHECK(c.phase() == 0.0);
}

TEST_CASE("a Controller reads quantities and skills by name", "[controller]") {
   test::TempDir dir;
   const auto    model = (dir.path() / "teacher.model.json").string();
   test::train_model(test::teacher_manifest, model);
   Controller c(test::teacher_manifest, model);
   // The manifest declares wrist.position, wrist.orientation, gripper.joints in this order; the
   // executor's order differs (by name): each name gives its own values.
   CHECK(c.quantity("wrist.position").size() == 2);
   CHECK(c.quantity("wrist.orientation").size() == 2);
   CHECK(c.quantity("gripper.joints").size() == 6);
   CHECK(c.quantity("wrist.orientation").norm() == Approx(1.0));
   const auto &joints = c.joint_names();
   const auto  q0 = c.q0();
   const auto  gripper = c.quantity("gripper.joints");
   for (long i = 0; i < 6; ++i)
      CHECK(gripper[i] == q0[long(joints.size()) - 6 + i]); // lf0..rf2 are the last joints
   CHECK(c.skill_names() == std::vector<std::string>{"pick", "place", "close", "open"});
   CHECK(c.skill_index("close") == 2);
   CHECK_THROWS_WITH(c.quantity("wrist.pos"),
                     Contains("no quantity 'wrist.pos'") && Contains("wrist.position"));
   CHECK_THROWS_WITH(c.skill_weight("grasp"), Contains("no skill 'grasp'") && Contains("pick"));
}

TEST_CASE("a Controller's bad inputs are exceptions, its faults a status", "[controller]") {
   test::TempDir dir;
   const auto    model = (dir.path() / "teacher.model.json").string();
   test::train_model(test::teacher_manifest, model);

   // Bad files: the one-line messages of `segue run`.
   CHECK_THROWS_AS(Controller(test::teacher_manifest, (dir.path() / "none.json").string()),
                   InputError);
   CHECK_THROWS_WITH(Controller(test::teacher_manifest, (dir.path() / "none.json").string()),
                     Contains("none.json"));
   std::ofstream((dir.path() / "vars.json").string()) << R"({"nope": 1})";
   CHECK_THROWS_AS(
       Controller(test::teacher_manifest, model,
                  {.variables_file = (dir.path() / "vars.json").string(), .plugin_paths = {}}),
       InputError);
   CHECK_THROWS_AS(Controller(std::shared_ptr<Task>(), nullptr), std::invalid_argument);

   Controller c(test::teacher_manifest, model);
   CHECK_THROWS_WITH(c.reset(Eigen::VectorXd::Zero(3)), Contains("q0 has 3 entries"));
   Eigen::VectorXd q = c.q0(), qdot = Eigen::VectorXd::Ones(c.dof());
   q[1] = std::numeric_limits<double>::quiet_NaN();
   const auto status = c.step(q, 0.0, qdot);
   CHECK(status.fault == segue::exec::Fault::bad_input);
   CHECK(qdot.isZero());
   q = c.q0();
   CHECK_FALSE(c.step(q, 0.01, qdot).ok()); // latched until reset()
   CHECK(qdot.isZero());
   c.reset();
   CHECK(c.step(q, 0.0, qdot).ok());
   Eigen::VectorXd short_qdot(2);
   CHECK(c.step(q, 0.01, short_qdot).fault == segue::exec::Fault::bad_input);
}
