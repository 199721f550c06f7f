// Inverse kinematics (segue/robot/inverse_kinematics.hpp) on the WAM and on planar chains: poses of
// random configurations recovered from perturbed starts, the limits never left, unreachable targets
// answered with the closest pose (against a brute-force grid), orientation goals, task-space
// weights, joint subsets, warm starts and malformed goals.
#include "segue/robot/inverse_kinematics.hpp"
#include "segue/robot/paper_robots.hpp"
#include "segue/robot/urdf_chain.hpp"

#include "random_configuration.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

using namespace segue;
using namespace segue::robot;
using segue::robot::testing::random_within_limits;

namespace {

std::shared_ptr<UrdfChain> wam() {
   return UrdfChain::load(std::string(SEGUE_ROBOTS_DIR) + "/wam.urdf",
                          {"/wam_base", {"/wam7"}, {{"tool", "/wam7"}}});
}

// A serial planar chain of `lengths`, every joint within ±limit.
std::shared_ptr<PlanarTree> planar_chain(const std::vector<double> &lengths, double limit) {
   std::vector<PlanarJoint> joints;
   std::string              parent;
   for (std::size_t i = 0; i < lengths.size(); ++i) {
      std::string name = "j0"; // ≤ 10 joints (GCC 12 warns falsely on "j" + to_string)
      name[1] = char('0' + i);
      joints.push_back({name, parent, lengths[i], {-limit, limit, 1.0}});
      parent = joints.back().name;
   }
   return std::make_shared<PlanarTree>(std::move(joints), std::vector<FrameAlias>{{"tip", parent}});
}

struct Pose {
   Eigen::VectorXd position, orientation;
};

Pose pose(const RobotModel &model, const Eigen::VectorXd &q, int frame) {
   auto cache = model.make_cache();
   model.forward(q, *cache);
   Pose p{Eigen::VectorXd(model.workspace_dim()), Eigen::VectorXd(model.orientation_dim())};
   model.frame_position(*cache, frame, p.position);
   model.frame_orientation(*cache, frame, p.orientation);
   return p;
}

bool within_limits(const RobotModel &model, const Eigen::VectorXd &q, double margin = 0.0) {
   for (int i = 0; i < model.dof(); ++i) {
      const JointLimits &l = model.limits()[std::size_t(i)];
      if (!(q[i] >= l.lower + margin && q[i] <= l.upper - margin))
         return false;
   }
   return true;
}

// Random configurations → FK → IK from the configuration perturbed by up to ±`perturbation` per
// joint recovers the pose to 1e-8 (position [m], orientation [rad]) and stays within the limits.
void recovers_poses(const std::shared_ptr<const RobotModel> &model,
                    const std::string                       &frame_name,
                    bool                                     with_orientation,
                    double                                   perturbation,
                    int                                      trials) {
   const int                              frame = model->frame_index(frame_name);
   InverseKinematics                      ik(model);
   std::mt19937                           rng(11);
   std::uniform_real_distribution<double> noise(-perturbation, perturbation);
   int                                    worst_iterations = 0;
   for (int trial = 0; trial < trials; ++trial) {
      const Eigen::VectorXd q = random_within_limits(*model, rng);
      const Pose            target = pose(*model, q, frame);
      Eigen::VectorXd       start = q;
      for (int i = 0; i < start.size(); ++i)
         start[i] += noise(rng);
      IkGoal         goal{frame, target.position,
                  with_orientation ? target.orientation : Eigen::VectorXd()};
      const IkResult r = ik.solve(goal, start);
      INFO("trial " << trial << ": " << to_string(r.status) << " after " << r.iterations
                    << " iterations, residual " << r.residual);
      CHECK(r.converged);
      CHECK(within_limits(*model, r.q));
      const Pose reached = pose(*model, r.q, frame);
      CHECK((reached.position - target.position).norm() <= 1e-8);
      if (with_orientation)
         CHECK(distance(model->orientation_geometry(), reached.orientation, target.orientation) <=
               1e-8);
      CHECK(r.position_error == Approx((reached.position - target.position).norm()).margin(1e-12));
      worst_iterations = std::max(worst_iterations, r.iterations);
   }
   WARN(frame_name << ": at most " << worst_iterations << " iterations");
}

} // namespace

TEST_CASE("WAM: random poses recovered to 1e-8 from a perturbed start (position + orientation)") {
   recovers_poses(wam(), "tool", true, 0.15, 200);
}

TEST_CASE("WAM: random positions recovered to 1e-8 (position only)") {
   recovers_poses(wam(), "tool", false, 0.3, 100);
}

TEST_CASE("planar chain: random poses recovered to 1e-8 (teacher wrist, a finger tip, a chain)") {
   recovers_poses(paper_teacher(), "wrist", true, 0.15, 200);
   recovers_poses(paper_teacher(), "lf2", true, 0.15, 100);
   recovers_poses(paper_student(), "wrist", false, 0.2, 100);
   recovers_poses(planar_chain({1.0, 0.8, 0.5}, 2.5), "tip", true, 0.15, 200);
}

TEST_CASE("orientation only: the WAM's tool turned to random orientations") {
   const auto        model = wam();
   const int         tool = model->frame_index("tool");
   InverseKinematics ik(model);
   std::mt19937      rng(5);
   for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = random_within_limits(*model, rng);
      const Pose            target = pose(*model, q, tool);
      Eigen::VectorXd       start = q;
      start.array() += 0.2;
      const IkResult r = ik.solve(IkGoal{tool, {}, target.orientation}, start);
      CHECK(r.converged);
      CHECK(within_limits(*model, r.q));
      CHECK(distance(Geometry::unit_quaternion, pose(*model, r.q, tool).orientation,
                     target.orientation) <= 1e-8);
      CHECK(r.position_error == 0.0); // no position goal
   }
}

TEST_CASE("limits: never left, starts outside them projected, margins kept") {
   // A chain whose joints may turn only ±0.6 rad: most targets in its annulus are out of its range.
   const auto        model = planar_chain({1.0, 1.0, 1.0}, 0.6);
   const int         tip = model->frame_index("tip");
   InverseKinematics ik(model);
   IkOptions         with_margin;
   with_margin.limit_margin = 0.05;
   InverseKinematics                      ik_margin(model, with_margin);
   std::mt19937                           rng(3);
   std::uniform_real_distribution<double> coordinate(-3.2, 3.2), joint(-3.0, 3.0);
   for (int trial = 0; trial < 300; ++trial) {
      Eigen::VectorXd target(2);
      target << coordinate(rng), coordinate(rng);
      Eigen::VectorXd start(3);
      start << joint(rng), joint(rng), joint(rng); // mostly outside the limits
      const IkResult r = ik.solve(IkGoal{tip, target, {}}, start);
      CHECK(within_limits(*model, r.q));
      const IkResult rm = ik_margin.solve(IkGoal{tip, target, {}}, start);
      CHECK(within_limits(*model, rm.q, 0.05 - 1e-15));
   }
   // The WAM from random starts far outside its limits toward random reachable poses.
   const auto        arm = wam();
   const int         tool = arm->frame_index("tool");
   InverseKinematics wam_ik(arm);
   for (int trial = 0; trial < 50; ++trial) {
      const Pose      target = pose(*arm, random_within_limits(*arm, rng), tool);
      Eigen::VectorXd start(7);
      for (int i = 0; i < 7; ++i)
         start[i] = 3.0 * joint(rng);
      const IkResult r = wam_ik.solve(IkGoal{tool, target.position, target.orientation}, start);
      CHECK(within_limits(*arm, r.q));
   }
   // A reachable pose whose configuration sits on a limit is found there.
   Eigen::VectorXd q(3);
   q << 0.6, -0.6, 0.3;
   const Pose     on_limit = pose(*model, q, tip);
   const IkResult r = ik.solve(IkGoal{tip, on_limit.position, on_limit.orientation},
                               Eigen::Vector3d(0.3, -0.2, 0.0));
   CHECK(r.converged);
   CHECK((r.q - q).norm() < 1e-7);
   CHECK(within_limits(*model, r.q));
}

TEST_CASE("unreachable: converged = false, the closest pose, no exception") {
   SECTION("beyond the reach of a free chain: stretched toward the target") {
      const auto        model = planar_chain({1.0, 1.0, 1.0}, 3.0);
      const int         tip = model->frame_index("tip");
      InverseKinematics ik(model);
      const IkResult    r =
          ik.solve(IkGoal{tip, Eigen::Vector2d(0.0, 5.0), {}}, Eigen::Vector3d(0.3, 0.4, -0.2));
      CHECK_FALSE(r.converged);
      CHECK(r.status == IkStatus::stalled);
      CHECK(r.position_error == Approx(2.0).margin(1e-6)); // 5 − the reach 3
      CHECK(r.q[0] == Approx(std::acos(-1.0) / 2).margin(1e-3));
      CHECK(std::abs(r.q[1]) < 1e-3);
      CHECK(std::abs(r.q[2]) < 1e-3);
   }
   SECTION("inside the reach but out of the joint range: no worse than a brute-force grid") {
      const auto                             model = planar_chain({1.0, 1.0, 1.0}, 0.6);
      const int                              tip = model->frame_index("tip");
      InverseKinematics                      ik(model);
      std::mt19937                           rng(9);
      std::uniform_real_distribution<double> coordinate(-2.5, 2.5);
      auto                                   cache = model->make_cache();
      int                                    unreachable = 0;
      for (int trial = 0; trial < 20; ++trial) {
         const Eigen::Vector2d target(coordinate(rng), coordinate(rng));
         // The closest point on a 41³ grid of the joint box, and where it is.
         double          best = std::numeric_limits<double>::infinity();
         Eigen::VectorXd best_q(3), q(3), p(2);
         const int       steps = 40;
         for (int a = 0; a <= steps; ++a)
            for (int b = 0; b <= steps; ++b)
               for (int c = 0; c <= steps; ++c) {
                  q << -0.6 + 1.2 * a / steps, -0.6 + 1.2 * b / steps, -0.6 + 1.2 * c / steps;
                  model->forward(q, *cache);
                  model->frame_position(*cache, tip, p);
                  if ((p - target).norm() < best) {
                     best = (p - target).norm();
                     best_q = q;
                  }
               }
         const IkResult r = ik.solve(IkGoal{tip, target, {}}, best_q);
         INFO("target " << target.transpose() << ": grid " << best << ", IK " << r.position_error);
         CHECK(r.position_error <= best + 1e-12);
         CHECK(within_limits(*model, r.q));
         if (best > 0.1) { // the grid (steps of 0.03 rad) is within ~0.05 of any reachable point
            ++unreachable;
            CHECK_FALSE(r.converged);
            CHECK(r.status == IkStatus::stalled);
         }
      }
      CHECK(unreachable >= 5); // the case is exercised
   }
   SECTION("the WAM toward a point 3 m away") {
      const auto        model = wam();
      const int         tool = model->frame_index("tool");
      InverseKinematics ik(model);
      Eigen::VectorXd   start = Eigen::VectorXd::Zero(7);
      start[3] = 1.0;
      const double before =
          (pose(*model, start, tool).position - Eigen::Vector3d(3, 0, 0.5)).norm();
      const IkResult r = ik.solve(IkGoal{tool, Eigen::Vector3d(3.0, 0.0, 0.5), {}}, start);
      CHECK_FALSE(r.converged);
      CHECK(r.q.allFinite());
      CHECK(within_limits(*model, r.q));
      CHECK(r.position_error < before);
      CHECK(r.position_error > 1.5); // the WAM reaches about 1.3 m from its base at (0.22, 0.14)
      // The closest point: the arm stretched toward the target, its Jacobian-transpose gradient 0.
      CHECK(r.position_error ==
            Approx((pose(*model, r.q, tool).position - Eigen::Vector3d(3, 0, 0.5)).norm()));
   }
}

TEST_CASE("task-space weights trade position against orientation when both cannot be met") {
   // Two links: a position and an orientation of the tip are 3 constraints for 2 joints.
   const auto            model = planar_chain({1.0, 1.0}, 3.0);
   const int             tip = model->frame_index("tip");
   InverseKinematics     ik(model);
   const Eigen::Vector2d target(1.2, 0.9);
   const Eigen::Vector2d heading(0.0, -1.0); // pointing down: not what reaches (1.2, 0.9)
   IkGoal                position_first{tip, target, heading, 100.0, 1.0};
   IkGoal                orientation_first{tip, target, heading, 1.0, 100.0};
   const IkResult        a = ik.solve(position_first, Eigen::Vector2d(0.3, 0.5));
   const IkResult        b = ik.solve(orientation_first, Eigen::Vector2d(0.3, 0.5));
   CHECK_FALSE(a.converged);
   CHECK_FALSE(b.converged);
   CHECK(a.position_error < 0.02);
   CHECK(b.orientation_error < 0.02);
   CHECK(a.position_error < b.position_error);
   CHECK(a.orientation_error > b.orientation_error);
}

TEST_CASE("joint subset, warm starts, several goals") {
   const auto      model = paper_teacher(); // arm0..arm3, lf0..lf2, rf0..rf2
   const int       wrist = model->frame_index("wrist"), lf = model->frame_index("lf2");
   std::mt19937    rng(21);
   Eigen::VectorXd q = random_within_limits(*model, rng);
   q.head(4) << 0.3, 0.4, -0.5, 0.2;

   SECTION("only the listed joints move") {
      IkOptions options;
      options.joints = {1, 2, 3};
      InverseKinematics ik(model, options);
      const Pose        target = pose(*model, q, wrist);
      Eigen::VectorXd   start = q;
      start.segment(1, 3).array() += 0.1;
      start.tail(6).array() += 0.3; // fingers: not listed, kept as they are
      const IkResult r = ik.solve(IkGoal{wrist, target.position, target.orientation}, start);
      CHECK(r.converged);
      CHECK(r.q[0] == start[0]);
      CHECK(r.q.tail(6) == start.tail(6));
      CHECK(r.position_error <= 1e-8);
   }
   SECTION("a warm start at the solution takes no step; small moves take few") {
      InverseKinematics ik(model);
      const Pose        target = pose(*model, q, wrist);
      CHECK(ik.solve(IkGoal{wrist, target.position, target.orientation}, q).iterations == 0);
      Eigen::VectorXd previous = q;
      for (int k = 1; k <= 50; ++k) {
         Eigen::VectorXd p = target.position;
         p[0] += 0.002 * k; // a 2 mm step per sample
         const IkResult r = ik.solve(IkGoal{wrist, p, target.orientation}, previous);
         CHECK(r.converged);
         CHECK(r.iterations <= 4);
         CHECK((r.q - previous).norm() < 0.01);
         previous = r.q;
      }
   }
   SECTION("two frames at once: the wrist and a finger tip") {
      InverseKinematics ik(model);
      const Pose        w = pose(*model, q, wrist), f = pose(*model, q, lf);
      Eigen::VectorXd   start = q;
      start.array() += 0.1;
      const std::vector<IkGoal> goals{{wrist, w.position, w.orientation}, {lf, f.position, {}}};
      const IkResult            r = ik.solve(goals, start);
      CHECK(r.converged);
      CHECK((pose(*model, r.q, wrist).position - w.position).norm() <= 1e-8);
      CHECK((pose(*model, r.q, lf).position - f.position).norm() <= 1e-8);
   }
}

TEST_CASE("joint weights: the same pose, reached moving the heavy joints less") {
   // The teacher's wrist position (2 rows) with 4 arm joints: redundant.
   const auto      model = paper_teacher();
   const int       wrist = model->frame_index("wrist");
   Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dof());
   q.head(4) << 0.3, 0.4, -0.5, 0.2;
   Eigen::VectorXd target = pose(*model, q, wrist).position;
   target[1] += 0.5;
   IkOptions heavy_base;
   heavy_base.joint_weights.assign(std::size_t(model->dof()), 1.0);
   heavy_base.joint_weights[0] = 100.0;
   const IkResult plain = InverseKinematics(model).solve(IkGoal{wrist, target, {}}, q);
   const IkResult weighted =
       InverseKinematics(model, heavy_base).solve(IkGoal{wrist, target, {}}, q);
   CHECK(plain.converged);
   CHECK(weighted.converged);
   CHECK(weighted.position_error <= 1e-8);
   CHECK(std::abs(weighted.q[0] - q[0]) < 0.3 * std::abs(plain.q[0] - q[0]));
   heavy_base.joint_weights[0] = 0.0;
   CHECK_THROWS_AS(InverseKinematics(model, heavy_base), std::invalid_argument);
}

TEST_CASE("malformed goals and options throw std::invalid_argument, out of reach does not") {
   const auto            model = wam();
   const int             tool = model->frame_index("tool");
   InverseKinematics     ik(model);
   const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
   CHECK_THROWS_AS(ik.solve(IkGoal{99, Eigen::Vector3d(0, 0, 1), {}}, q), std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, Eigen::Vector2d(0, 1), {}}, q), std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, {}, Eigen::Vector3d(1, 0, 0)}, q), std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, {}, Eigen::Vector4d(2, 0, 0, 0)}, q),
                   std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, {}, {}}, q), std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, Eigen::Vector3d(NAN, 0, 1), {}}, q),
                   std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, Eigen::Vector3d(0, 0, 1), {}, 0.0}, q),
                   std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(IkGoal{tool, Eigen::Vector3d(0, 0, 1), {}}, Eigen::VectorXd(3)),
                   std::invalid_argument);
   CHECK_THROWS_AS(ik.solve(std::span<const IkGoal>(), q), std::invalid_argument);
   IkOptions bad;
   bad.joints = {7};
   CHECK_THROWS_AS(InverseKinematics(model, bad), std::invalid_argument);
   bad.joints = {};
   bad.limit_margin = 10.0;
   CHECK_THROWS_AS(InverseKinematics(model, bad), std::invalid_argument);
   CHECK_NOTHROW(
       ik.solve(IkGoal{tool, Eigen::Vector3d(1e3, 0, 0), Eigen::Vector4d(1, 0, 0, 0)}, q));
}
