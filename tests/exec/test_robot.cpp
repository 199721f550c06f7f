#include "segue/robot/description.hpp"
#include "segue/robot/paper_robots.hpp"
#include "segue/robot/task_map.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <numbers>
#include <random>

using namespace segue;
using namespace segue::robot;

namespace {

constexpr double pi = std::numbers::pi;

std::vector<TaskQuantity> paper_quantities(const RobotModel &model) {
   std::vector<TaskQuantity> q{
       {"wrist.position", Geometry::euclidean, 2, {BindingKind::position, "wrist", {}}},
       {"wrist.orientation", Geometry::unit_vector, 2, {BindingKind::orientation, "wrist", {}}},
       {"gripper",
        Geometry::euclidean,
        6,
        {BindingKind::joints, "", {"lf0", "lf1", "lf2", "rf0", "rf1", "rf2"}}},
       {"left.tip", Geometry::euclidean, 2, {BindingKind::position, "lf2", {}}},
       {"right.tip.orientation", Geometry::unit_vector, 2, {BindingKind::orientation, "rf2", {}}}};
   (void)model;
   return q;
}

Eigen::VectorXd random_q(int n, std::mt19937 &rng) {
   std::uniform_real_distribution<double> u(-pi, pi);
   Eigen::VectorXd                        q(n);
   for (int i = 0; i < n; ++i)
      q[i] = u(rng);
   return q;
}

// Every quantity's Jacobian against central differences of Log_{x(q)}(x(q ± h e_j)).
void check_jacobians(const std::shared_ptr<const RobotModel> &model) {
   TaskMap      map(model, paper_quantities(*model)), probe(model, paper_quantities(*model));
   std::mt19937 rng(42);
   const double h = 1e-6;
   const int    n = model->dof();
   for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_q(n, rng);
      map.update(q);
      for (int i = 0; i < map.size(); ++i) {
         const auto     &e = map.entry(i);
         Eigen::MatrixXd fd(e.tangent_dim, n);
         for (int j = 0; j < n; ++j) {
            Eigen::VectorXd plus(e.tangent_dim), minus(e.tangent_dim);
            Eigen::VectorXd dq = Eigen::VectorXd::Unit(n, j) * h;
            probe.update(q + dq);
            log_map(e.geometry, map.value(i), probe.value(i), plus);
            probe.update(q - dq);
            log_map(e.geometry, map.value(i), probe.value(i), minus);
            fd.col(j) = (plus - minus) / (2 * h);
         }
         INFO("quantity " << e.name << " trial " << trial);
         CHECK((fd - map.jacobian(i)).cwiseAbs().maxCoeff() < 1e-6);
      }
   }
}

const char *teacher_json = R"({
  "type": "planar",
  "name": "teacher",
  "limits": 6.083185307179586,
  "velocity_limit": 10,
  "joints": [
    {"chain": "arm", "count": 4, "length": 4.0},
    {"chain": "lf", "count": 3, "length": 2.0, "parent": "arm3"},
    {"chain": "rf", "count": 3, "length": 2.0, "parent": "arm3"}
  ],
  "frames": {"wrist": "arm3"}
})";

std::string parse_error(const std::string &text) {
   try {
      parse_robot(nlohmann::json::parse(text), "/robot");
   } catch (const ModelError &e) {
      return e.what();
   }
   return "no error";
}

} // namespace

TEST_CASE("the teacher's forward kinematics at known poses") {
   const auto teacher = paper_teacher();
   TaskMap    map(teacher, paper_quantities(*teacher));
   REQUIRE(teacher->dof() == 10);
   Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
   map.update(q);
   CHECK(map.value(0).isApprox(Eigen::Vector2d(16.0, 0.0)));
   CHECK(map.value(1).isApprox(Eigen::Vector2d(1.0, 0.0)));
   CHECK(map.value(3).isApprox(Eigen::Vector2d(22.0, 0.0))); // left fingertip: wrist + 3 × 2.0
   // Arm straight up, left finger bent back by π: the fingertip sits 6 below the wrist.
   q[0] = pi / 2;
   q[4] = pi;
   map.update(q);
   CHECK((map.value(0) - Eigen::Vector2d(0.0, 16.0)).norm() < 1e-12);
   CHECK((map.value(3) - Eigen::Vector2d(0.0, 10.0)).norm() < 1e-12);
   CHECK(map.value(2)[0] == pi);
   CHECK(teacher->limits()[3].upper == Approx(2 * pi - 0.2));
   CHECK(teacher->limits()[9].velocity == 10.0);
}

TEST_CASE("task Jacobians match finite differences through log_map: teacher") {
   check_jacobians(paper_teacher());
}

TEST_CASE("task Jacobians match finite differences through log_map: student") {
   const auto student = paper_student();
   REQUIRE(student->dof() == 16);
   REQUIRE(student->joint_names()[10] == "lf0");
   check_jacobians(student);
}

TEST_CASE("a finger joint does not move the wrist; an arm joint moves the fingertips") {
   const auto teacher = paper_teacher();
   TaskMap    map(teacher, paper_quantities(*teacher));
   map.update(Eigen::VectorXd::Constant(10, 0.3));
   CHECK(map.jacobian(0).rightCols(6).isZero());
   CHECK(map.jacobian(1).leftCols(4).isOnes());
   CHECK(map.jacobian(1).rightCols(6).isZero());
   CHECK(map.jacobian(4).rightCols(3).isOnes());     // rf chain
   CHECK(map.jacobian(4).middleCols(4, 3).isZero()); // lf chain is a sibling
}

TEST_CASE("the teacher written as JSON is the paper's teacher") {
   const auto parsed = parse_robot(nlohmann::json::parse(teacher_json), "/robot");
   const auto teacher = paper_teacher();
   REQUIRE(parsed->joint_names() == teacher->joint_names());
   REQUIRE(parsed->frame_names() == teacher->frame_names());
   const auto &tree = dynamic_cast<const PlanarTree &>(*parsed);
   for (int j = 0; j < teacher->dof(); ++j) {
      CHECK(tree.parent_index(j) == teacher->parent_index(j));
      CHECK(tree.joints()[std::size_t(j)].length == teacher->joints()[std::size_t(j)].length);
      CHECK(parsed->limits()[std::size_t(j)].lower == teacher->limits()[std::size_t(j)].lower);
      CHECK(parsed->limits()[std::size_t(j)].upper == teacher->limits()[std::size_t(j)].upper);
      CHECK(parsed->limits()[std::size_t(j)].velocity == 10.0);
   }
   std::mt19937 rng(1);
   TaskMap      a(parsed, paper_quantities(*parsed)), b(teacher, paper_quantities(*teacher));
   const Eigen::VectorXd q = random_q(10, rng);
   a.update(q);
   b.update(q);
   CHECK(a.values() == b.values());
}

TEST_CASE("robot JSON errors start with the JSON pointer of the value at fault") {
   const std::string joints =
       R"({"type": "planar", "limits": [-3, 3], "velocity_limit": 10, "joints": [
           {"name": "a", "length": 1}, {"name": "b", "length": 1}, {"name": "c", "length": 1},
           {"name": "d", "length": -1}]})";
   CHECK(parse_error(joints).rfind("/robot/joints/3/length: expected a positive number", 0) == 0);
   CHECK(parse_error(R"({"type": "spatial", "joints": []})").rfind("/robot/type: ", 0) == 0);
   CHECK(parse_error(R"({"type": "planar", "velocity_limit": 1, "limits": 1,
                        "joints": [{"name": "a", "length": 1, "lenght": 2}]})")
             .rfind("/robot/joints/0/lenght: unknown key", 0) == 0);
   CHECK(parse_error(R"({"type": "planar", "velocity_limit": 1, "limits": 1,
                        "joints": [{"name": "a", "length": 1}, {"name": "b", "length": 1, "parent": "z"}]})")
             .rfind("/robot/joints/1/parent: 'z' is not a joint", 0) == 0);
   CHECK(parse_error(R"({"type": "planar", "velocity_limit": 1,
                        "joints": [{"name": "a", "length": 1}]})")
             .rfind("/robot/joints/0: no position limits", 0) == 0);
   CHECK(parse_error(R"({"type": "planar", "velocity_limit": 1, "limits": [2, 1],
                        "joints": [{"name": "a", "length": 1}]})")
             .rfind("/robot/limits: lower limit 2", 0) == 0);
   CHECK(
       parse_error(R"({"type": "planar", "velocity_limit": 1, "limits": 1,
                        "joints": [{"name": "a", "length": 1}, {"name": "a", "length": 1}]})")
           .rfind(
               "/robot/joints/1/name: 'a' is already the name of the joint at /robot/joints/0/name",
               0) == 0);
   CHECK(parse_error(R"({"type": "planar", "velocity_limit": 1, "limits": 1,
                        "joints": [{"name": "a", "length": 1}], "frames": {"tip": "b"}})")
             .rfind("/robot/frames/tip: 'b' is not a joint", 0) == 0);
   CHECK(parse_error(R"({"type": "planar", "velocity_limit": 1, "limits": 1,
                        "joints": [{"chain": "arm", "count": 0, "length": 1}]})")
             .rfind("/robot/joints/0/count: expected a positive integer", 0) == 0);
}

TEST_CASE("serial default parents, explicit base, per-joint limits and lengths lists") {
   const auto  model = parse_robot(nlohmann::json::parse(R"({
      "type": "planar", "limits": 1, "velocity_limit": 2,
      "joints": [{"name": "a", "length": 1}, {"name": "b", "length": 2, "limits": [-0.5, 0.25]},
                 {"name": "c", "length": 1, "parent": "base", "velocity_limit": 5},
                 {"chain": "f", "lengths": [1, 2], "parent": "a"}]})"));
   const auto &tree = dynamic_cast<const PlanarTree &>(*model);
   REQUIRE(model->dof() == 5);
   CHECK(tree.parent_index(1) == 0);
   CHECK(tree.parent_index(2) == -1);
   CHECK(tree.parent_index(3) == 0);
   CHECK(tree.parent_index(4) == 3);
   CHECK(tree.joints()[4].length == 2.0);
   CHECK(model->limits()[1].lower == -0.5);
   CHECK(model->limits()[1].upper == 0.25);
   CHECK(model->limits()[2].velocity == 5.0);
   CHECK(model->limits()[0].lower == -1.0);
}

TEST_CASE("task-map bindings are checked against the robot") {
   const auto teacher = paper_teacher();
   const auto build = [&](TaskQuantity q) {
      try {
         TaskMap map(teacher, {q});
      } catch (const ModelError &e) {
         return std::string(e.what());
      }
      return std::string("no error");
   };
   CHECK_THAT(build({"x", Geometry::euclidean, 3, {BindingKind::position, "wrist", {}}}),
              Catch::Contains("quantity 'x'") &&
                  Catch::Contains("a euclidean value of dimension 2"));
   CHECK_THAT(build({"x", Geometry::euclidean, 2, {BindingKind::position, "hand", {}}}),
              Catch::Contains("'hand' is not a frame"));
   CHECK_THAT(build({"x", Geometry::unit_quaternion, 4, {BindingKind::orientation, "wrist", {}}}),
              Catch::Contains("a unit_vector value of dimension 2"));
   CHECK_THAT(build({"x", Geometry::euclidean, 1, {BindingKind::joints, "", {"thumb"}}}),
              Catch::Contains("'thumb' is not a joint"));
   CHECK_THROWS_WITH(
       parse_binding(nlohmann::json::parse(R"({"joints": ["lf0", 3]})"), "/bindings/g"),
       Catch::StartsWith("/bindings/g/joints/1: expected a string"));
   CHECK_THROWS_WITH(
       parse_binding(nlohmann::json::parse(R"({"position": "a", "joints": []})"), "/b"),
       Catch::StartsWith("/b: expected exactly one of"));
   CHECK(parse_binding(nlohmann::json::parse(R"({"orientation": "wrist"})")).kind ==
         BindingKind::orientation);
}
