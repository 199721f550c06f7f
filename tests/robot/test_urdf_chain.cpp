#include "segue/robot/description.hpp"
#include "segue/robot/urdf_chain.hpp"

#include "random_configuration.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

using namespace segue;
using namespace segue::robot;
using segue::robot::testing::random_within_limits;

namespace {

const std::string robots = SEGUE_ROBOTS_DIR;
const std::string wam_file = robots + "/wam.urdf";
const std::string atlas_file = robots + "/atlas_v3_no_head.urdf";

std::shared_ptr<UrdfChain> wam() {
   return UrdfChain::load(wam_file, {"/wam_base", {"/wam7"}, {{"tool", "/wam7"}}});
}
std::shared_ptr<UrdfChain> atlas(const std::string &base = "utorso") {
   return UrdfChain::load(atlas_file, {base, {"l_hand", "r_hand"}, {}});
}

// The WAM's joints as written in wam.urdf (origin rpy, xyz; every axis is z; limits), read by eye
// from the file and composed below with Eigen alone: no urdfdom, no KDL.
struct UrdfJoint {
   double rpy[3], xyz[3], lower, upper, velocity;
};
const UrdfJoint wam_joints[7] = {{{-1.1127E-16, 0, 0}, {0.22, 0.14, 0.346}, -2.6, 2.6, 0.75},
                                 {{-1.5708, -4.0281E-16, -3.9443E-31}, {0, 0, 0}, -2.0, 2.0, 0.75},
                                 {{1.5708, -3.9443E-31, 4.0281E-16}, {0, 0, 0}, -2.8, 2.8, 2.0},
                                 {{-1.5708, 0, 0}, {0.045, 0, 0.55}, -0.9, 3.1, 2.0},
                                 {{1.5708, 0, 0}, {-0.045, 0, 0}, -4.76, 1.24, 2.5},
                                 {{-1.5708, 0, 0}, {0, 0, 0.3}, -1.6, 1.6, 2.5},
                                 {{1.5708, 0, 0}, {0, 0, 0}, -3.0, 3.0, 2.5}};

// Link frames /wam1 ... /wam7 in /wam_base: T_i = T_{i−1} · origin_i · Rz(q_i), with URDF's
// rpy = Rz(yaw) Ry(pitch) Rx(roll).
std::vector<Eigen::Isometry3d> wam_fk(const Eigen::VectorXd &q) {
   std::vector<Eigen::Isometry3d> frames;
   Eigen::Isometry3d              T = Eigen::Isometry3d::Identity();
   for (int i = 0; i < 7; ++i) {
      const UrdfJoint  &j = wam_joints[i];
      Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
      origin.translate(Eigen::Vector3d(j.xyz[0], j.xyz[1], j.xyz[2]));
      origin.rotate(Eigen::AngleAxisd(j.rpy[2], Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(j.rpy[1], Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(j.rpy[0], Eigen::Vector3d::UnitX()));
      T = T * origin * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
      frames.push_back(T);
   }
   return frames;
}

Eigen::VectorXd position(const RobotModel &model, KinematicsCache &cache, int frame) {
   Eigen::VectorXd p(3);
   model.frame_position(cache, frame, p);
   return p;
}
Eigen::VectorXd orientation(const RobotModel &model, KinematicsCache &cache, int frame) {
   Eigen::VectorXd x(4);
   model.frame_orientation(cache, frame, x);
   return x;
}

// Every frame's position and orientation Jacobian against central differences of
// p(q ± h e_j) and Log_{x(q)}(x(q ± h e_j)), at 20 random configurations within the limits.
void check_jacobians(const RobotModel &model) {
   auto         cache = model.make_cache(), probe = model.make_cache();
   std::mt19937 rng(7);
   const double h = 1e-6;
   const int    n = model.dof();
   for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_within_limits(model, rng);
      model.forward(q, *cache);
      for (int f = 0; f < int(model.frame_names().size()); ++f) {
         Eigen::MatrixXd Jp(3, n), Jr(3, n), fd_p(3, n), fd_r(3, n);
         model.position_jacobian(*cache, f, Jp);
         model.orientation_jacobian(*cache, f, Jr);
         const Eigen::VectorXd x = orientation(model, *cache, f);
         for (int j = 0; j < n; ++j) {
            const Eigen::VectorXd dq = Eigen::VectorXd::Unit(n, j) * h;
            Eigen::VectorXd       plus(3), minus(3);
            model.forward(q + dq, *probe);
            const Eigen::VectorXd p_plus = position(model, *probe, f);
            log_map(Geometry::unit_quaternion, x, orientation(model, *probe, f), plus);
            model.forward(q - dq, *probe);
            const Eigen::VectorXd p_minus = position(model, *probe, f);
            log_map(Geometry::unit_quaternion, x, orientation(model, *probe, f), minus);
            fd_p.col(j) = (p_plus - p_minus) / (2 * h);
            fd_r.col(j) = (plus - minus) / (2 * h);
         }
         INFO("frame " << model.frame_names()[std::size_t(f)] << " trial " << trial);
         const double scale_p = std::max(1.0, Jp.cwiseAbs().maxCoeff());
         const double scale_r = std::max(1.0, Jr.cwiseAbs().maxCoeff());
         const double err_p = (fd_p - Jp).cwiseAbs().maxCoeff() / scale_p;
         const double err_r = (fd_r - Jr).cwiseAbs().maxCoeff() / scale_r;
         CHECK(err_p <= 1e-6);
         CHECK(err_r <= 1e-6);
      }
   }
}

std::string parse_error(const std::string &text, const std::filesystem::path &folder = robots) {
   try {
      parse_robot(nlohmann::json::parse(text), "/robot", folder);
   } catch (const ModelError &e) {
      return e.what();
   }
   return "no error";
}

bool starts_with(const std::string &s, const std::string &prefix) {
   return s.rfind(prefix, 0) == 0;
}

} // namespace

TEST_CASE("the WAM: seven joints with the URDF's names and limits") {
   const auto model = wam();
   REQUIRE(model->dof() == 7);
   CHECK(model->workspace_dim() == 3);
   CHECK(model->orientation_geometry() == Geometry::unit_quaternion);
   CHECK(model->robot_name() == "wam");
   CHECK(model->joint_names() ==
         std::vector<std::string>{"/j1", "/j2", "/j3", "/j4", "/j5", "/j6", "/j7"});
   CHECK(model->frame_names() == std::vector<std::string>{"/wam_base", "/wam1", "/wam2", "/wam3",
                                                          "/wam4", "/wam5", "/wam6", "/wam7",
                                                          "tool"});
   for (int i = 0; i < 7; ++i) {
      CHECK(model->limits()[std::size_t(i)].lower == wam_joints[i].lower);
      CHECK(model->limits()[std::size_t(i)].upper == wam_joints[i].upper);
      CHECK(model->limits()[std::size_t(i)].velocity == wam_joints[i].velocity);
   }
}

TEST_CASE("the WAM's forward kinematics match the URDF composed with Eigen") {
   const auto   model = wam();
   auto         cache = model->make_cache();
   std::mt19937 rng(3);
   for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_within_limits(*model, rng);
      model->forward(q, *cache);
      const auto expected = wam_fk(q);
      for (int i = 0; i < 7; ++i) {
         const int frame = model->frame_index("/wam" + std::to_string(i + 1));
         INFO("link " << i + 1 << " trial " << trial);
         CHECK((position(*model, *cache, frame) - expected[std::size_t(i)].translation()).norm() <
               1e-12);
         const Eigen::VectorXd x = orientation(*model, *cache, frame);
         CHECK(x[0] >= 0.0);
         CHECK(std::abs(x.norm() - 1.0) < 1e-12);
         const Eigen::Quaterniond actual(x[0], x[1], x[2], x[3]);
         CHECK((actual.toRotationMatrix() - expected[std::size_t(i)].rotation()).norm() < 1e-12);
      }
      // The alias is the tool link; the base frame is the identity.
      CHECK(position(*model, *cache, model->frame_index("tool")) ==
            position(*model, *cache, model->frame_index("/wam7")));
      CHECK(position(*model, *cache, 0).isZero());
      CHECK(orientation(*model, *cache, 0) == Eigen::Vector4d(1, 0, 0, 0));
   }
}

TEST_CASE("the WAM's Jacobians match finite differences through log_map") {
   check_jacobians(*wam());
}

TEST_CASE("a WAM chain from the world link adds no joint (j0 is fixed)") {
   const auto model = UrdfChain::load(wam_file, {"world", {"/wam4"}, {}});
   CHECK(model->dof() == 4);
   CHECK(model->frame_names().front() == "world");
   check_jacobians(*model);
}

TEST_CASE("Atlas: both arms from the torso, each frame moved by its own arm only") {
   const auto model = atlas();
   REQUIRE(model->chain_count() == 2);
   REQUIRE(model->dof() == 12);
   CHECK(model->joint_names() == std::vector<std::string>{"l_arm_shy", "l_arm_shx", "l_arm_ely",
                                                          "l_arm_elx", "l_arm_wry", "l_arm_wrx",
                                                          "r_arm_shy", "r_arm_shx", "r_arm_ely",
                                                          "r_arm_elx", "r_arm_wry", "r_arm_wrx"});
   CHECK(model->chain_joints(1) == std::vector<int>{6, 7, 8, 9, 10, 11});
   CHECK(model->limits()[3].lower == 0.0); // l_arm_elx
   CHECK(model->limits()[3].upper == 2.35619);
   CHECK(model->limits()[9].lower == -2.35619); // r_arm_elx
   CHECK(model->limits()[9].velocity == 12.0);

   auto         cache = model->make_cache();
   std::mt19937 rng(5);
   model->forward(random_within_limits(*model, rng), *cache);
   for (const char *hand : {"l_hand", "r_hand"}) {
      const int frame = model->frame_index(hand);
      REQUIRE(frame >= 0);
      const int       own = model->frame_chain(frame) * 6;
      Eigen::MatrixXd Jp(3, 12), Jr(3, 12);
      model->position_jacobian(*cache, frame, Jp);
      model->orientation_jacobian(*cache, frame, Jr);
      INFO(hand);
      CHECK(Jp.middleCols(6 - own, 6).isZero()); // the other arm
      CHECK(Jr.middleCols(6 - own, 6).isZero());
      for (int j = own; j < own + 6; ++j)
         CHECK(Jr.col(j).norm() == Approx(1.0)); // a unit axis per revolute joint
   }
   check_jacobians(*model);
}

TEST_CASE("Atlas from the pelvis: the back joints are shared by both hands") {
   const auto model = atlas("pelvis");
   REQUIRE(model->dof() == 15);
   CHECK(model->joint_names()[0] == "back_bkz");
   CHECK(model->chain_joints(1) == std::vector<int>{0, 1, 2, 9, 10, 11, 12, 13, 14});
   auto         cache = model->make_cache();
   std::mt19937 rng(9);
   model->forward(random_within_limits(*model, rng), *cache);
   Eigen::MatrixXd Jl(3, 15), Jr(3, 15);
   model->position_jacobian(*cache, model->frame_index("l_hand"), Jl);
   model->position_jacobian(*cache, model->frame_index("r_hand"), Jr);
   CHECK(Jl.leftCols(3).norm() > 0.1);
   CHECK(Jr.leftCols(3).norm() > 0.1);
   CHECK(Jl.rightCols(6).isZero());
   CHECK(Jr.middleCols(3, 6).isZero());
   check_jacobians(*model);
}

TEST_CASE(
    "chain_frames: each chain's links base to tip, shared links once, as a drawing joins them") {
   CHECK(wam()->chain_frames(0) == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7});
   const auto  model = atlas("pelvis");
   const auto &left = model->chain_frames(0), &right = model->chain_frames(1);
   REQUIRE(left.size() > 4);
   REQUIRE(right.size() > 4);
   CHECK(left.front() == 0);
   CHECK(right.front() == 0);
   CHECK(model->frame_link(left.back()) == "l_hand");
   CHECK(model->frame_link(right.back()) == "r_hand");
   // the back links (before the arms part) are the same frames in both chains
   CHECK(model->frame_link(right[1]) == model->frame_link(left[1]));
   CHECK(right[1] == left[1]);
   for (int f : right)
      CHECK((f == 0 || model->frame_chain(f) == 1 || std::count(left.begin(), left.end(), f) == 1));
}

TEST_CASE("a URDF robot from JSON, with a file relative to the description's folder") {
   const auto model = parse_robot(nlohmann::json::parse(R"({
      "type": "urdf", "name": "wam", "file": "wam.urdf", "base": "/wam_base", "tip": "/wam7",
      "frames": {"tool": "/wam7", "elbow": "/wam4"}})"),
                                  "/robot", robots);
   CHECK(model->dof() == 7);
   const auto &chain = dynamic_cast<const UrdfChain &>(*model);
   CHECK(chain.frame_link(model->frame_index("elbow")) == "/wam4");
   CHECK(chain.frame_link(model->frame_index("tool")) == "/wam7");
   nlohmann::json atlas = {
       {"type", "urdf"},
       {"file", atlas_file}, // absolute: no folder needed
       {"chains", {{{"base", "utorso"}, {"tip", "l_hand"}}, {{"tip", "r_hand"}}}}};
   const auto two = parse_robot(atlas, "/robot");
   CHECK(two->dof() == 12);
   CHECK(two->limits()[0].velocity == 12.0);
}

TEST_CASE("URDF defaults: continuous joints, missing velocity, prismatic joints") {
   const std::string urdf = R"(<robot name="r">
      <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 2"/></joint>
      <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/>
        <origin xyz="1 0 0" rpy="0.3 0.2 0.1"/><axis xyz="1 1 0"/>
        <limit lower="-0.5" upper="0.5" effort="1" velocity="0"/></joint>
      <joint name="tip" type="fixed"><parent link="c"/><child link="d"/>
        <origin xyz="0 0.2 0"/></joint>
   </robot>)";
   UrdfChain         model(urdf, {"a", {"d"}, {}, 0.25, 100.0});
   REQUIRE(model.dof() == 2);
   CHECK(model.limits()[0].lower == -100.0);
   CHECK(model.limits()[0].upper == 100.0);
   CHECK(model.limits()[0].velocity == 0.25);
   CHECK(model.limits()[1].lower == -0.5);
   CHECK(model.limits()[1].velocity == 0.25);
   check_jacobians(model);
}

TEST_CASE("extra joints: actuated joints after the chains' that move no frame") {
   const auto model = parse_robot(nlohmann::json::parse(R"({
      "type": "urdf", "file": "wam.urdf", "base": "/wam_base", "tip": "/wam7",
      "frames": {"tool": "/wam7"}, "velocity_limit": 3,
      "extra_joints": [{"name": "thumb", "limits": [0, 1.6], "velocity_limit": 4},
                       {"name": "index", "limits": 1.5}]})"),
                                  "/robot", robots);
   REQUIRE(model->dof() == 9);
   CHECK(model->joint_names()[6] == "/j7");
   CHECK(model->joint_names()[7] == "thumb");
   CHECK(model->joint_names()[8] == "index");
   CHECK(model->limits()[7].lower == 0.0);
   CHECK(model->limits()[7].upper == 1.6);
   CHECK(model->limits()[7].velocity == 4.0);
   CHECK(model->limits()[8].lower == -1.5);
   CHECK(model->limits()[8].velocity == 3.0); // the robot's velocity_limit
   auto            cache = model->make_cache();
   Eigen::VectorXd q = Eigen::VectorXd::Constant(9, 0.3);
   model->forward(q, *cache);
   Eigen::MatrixXd J(3, 9);
   Eigen::VectorXd p_before(3), p_after(3);
   const int       tool = model->frame_index("tool");
   model->position_jacobian(*cache, tool, J);
   CHECK(J.rightCols(2).norm() == 0.0);
   CHECK(J.leftCols(7).norm() > 0.1);
   model->frame_position(*cache, tool, p_before);
   q.tail(2).setConstant(1.2); // the fingers move, the tool does not
   model->forward(q, *cache);
   model->frame_position(*cache, tool, p_after);
   CHECK((p_after - p_before).norm() == 0.0);

   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam_base",
                                    "tip": "/wam7", "extra_joints": [{"name": "/j3", "limits": 1}]})"),
                     "/robot/extra_joints/0/name: '/j3' is empty or already a joint"));
   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam_base",
                                    "tip": "/wam7", "extra_joints": [{"name": "thumb"}]})"),
                     "/robot/extra_joints/0: an extra joint needs"));
}

TEST_CASE("URDF errors name the JSON pointer and say what to try") {
   const std::string missing = parse_error(
       R"({"type": "urdf", "file": "nowhere.urdf", "base": "/wam_base", "tip": "/wam7"})");
   CHECK(starts_with(missing, "/robot/file: cannot read the URDF file"));
   CHECK(missing.find("nowhere.urdf") != std::string::npos);

   const std::string tip =
       parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam_base", "tip": "/wam8"})");
   CHECK(starts_with(tip, "/robot/tip: '/wam8' is not a link of"));
   CHECK(tip.find("closest: /wam") != std::string::npos);

   const std::string chain = parse_error(
       R"({"type": "urdf", "file": "atlas_v3_no_head.urdf", "base": "utorso",
           "chains": [{"tip": "l_hand"}, {"tip": "r_hnd"}]})");
   CHECK(starts_with(chain, "/robot/chains/1/tip: 'r_hnd' is not a link of"));
   CHECK(chain.find("closest: r_hand") != std::string::npos);

   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "wam_base",
                                    "tip": "/wam7"})"),
                     "/robot/base: 'wam_base' is not a link of"));
   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam7",
                                    "tip": "/wam3"})"),
                     "/robot/tip: '/wam3' is not below the base link '/wam7'"));
   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam_base",
                                    "tip": "/wam7", "frames": {"tool": "/wam9"}})"),
                     "/robot/frames/tool: '/wam9' is not a link of the chains"));
   CHECK(starts_with(
       parse_error(R"({"type": "urdf", "file": "atlas_v3_no_head.urdf", "base": "utorso",
                       "chains": [{"tip": "l_hand"}, {"tip": "r_hand", "base": "pelvis"}]})"),
       "/robot/chains/1/base: 'pelvis' differs from the base 'utorso' at /robot/base"));
   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam_base"})"),
                     "/robot: give either \"tip\""));
   CHECK(starts_with(parse_error(R"({"type": "urdf", "file": "wam.urdf", "base": "/wam_base",
                                    "tip": "/wam7", "velocity_limt": 1})"),
                     "/robot/velocity_limt: unknown key"));

   // A malformed URDF: the file pointer, the path and urdfdom's reason.
   const auto bad = std::filesystem::path(SEGUE_TEST_SCRATCH) / "malformed.urdf";
   std::ofstream(bad) << R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>)";
   const std::string malformed = parse_error(R"({"type": "urdf", "file": ")" + bad.string() +
                                             R"(", "base": "a", "tip": "b"})");
   std::filesystem::remove(bad);
   CHECK(starts_with(malformed, "/robot/file: " + bad.string() + ": not a valid URDF"));
   CHECK(malformed.find("does not specify limits") != std::string::npos);
   CHECK_THROWS_AS(UrdfChain("<robot", {"a", {"b"}, {}}), UrdfError);
   CHECK_THROWS_WITH(UrdfChain(R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>)",
                               {"a", {"b"}, {}}),
                     Catch::Contains("only revolute, continuous, prismatic and fixed"));
}
