// The MJCF generator (hosts/segue-sim/mjcf.hpp): MuJoCo's kinematics of the generated model equal
// Segue's forward kinematics to 1e-9 on random configurations (positions and orientations of every
// frame), for the paper's planar robots and a planar tree read from JSON; joint limits and
// actuators are there; a model MuJoCo cannot compile is MuJoCo's error text; a tool mounted on
// a frame (/simulation/robot/tools) moves with the frame to 1e-9 and moves no frame.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "mjcf.hpp"
#include "simulator.hpp"

#include <segue/robot/description.hpp>
#include <segue/robot/paper_robots.hpp>
#include <segue/task/errors.hpp>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

namespace {

using namespace segue;

struct DataDeleter {
   void operator()(mjData *d) const noexcept { mj_deleteData(d); }
};

// Max deviation of MuJoCo's frames from the model's over `samples` random configurations.
double kinematics_error(const robot::RobotModel &robot,
                        double                   unit,
                        int                      samples,
                        const std::string       &urdf = "") {
   task::SimulationEntry sim;
   sim.robot.length_unit = unit;
   const auto model =
       sim::compile_mjcf(sim::generate_mjcf(robot, sim, "test", "test.json", urdf), "test");
   std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
   REQUIRE(model->nu == 2 * robot.dof());
   auto            cache = robot.make_cache();
   std::mt19937    rng(7);
   double          worst = 0.0;
   Eigen::VectorXd q(robot.dof());
   Eigen::VectorXd p(robot.workspace_dim()), o(robot.orientation_dim());
   for (int s = 0; s < samples; ++s) {
      for (int j = 0; j < robot.dof(); ++j) {
         const auto &l = robot.limits()[std::size_t(j)];
         q[j] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
         const int id =
             mj_name2id(model.get(), mjOBJ_JOINT, robot.joint_names()[std::size_t(j)].c_str());
         REQUIRE(id >= 0);
         if (model->jnt_limited[id]) {
            REQUIRE(model->jnt_range[2 * id] == l.lower);
            REQUIRE(model->jnt_range[2 * id + 1] == l.upper);
         } else {
            q[j] = std::uniform_real_distribution<double>(-10.0, 10.0)(rng); // continuous
         }
         data->qpos[model->jnt_qposadr[id]] = q[j];
      }
      mj_kinematics(model.get(), data.get());
      robot.forward(q, *cache);
      for (int f = 0; f < int(robot.frame_names().size()); ++f) {
         const int site = mj_name2id(model.get(), mjOBJ_SITE,
                                     sim::frame_site(robot.frame_names()[std::size_t(f)]).c_str());
         REQUIRE(site >= 0);
         robot.frame_position(*cache, f, p);
         robot.frame_orientation(*cache, f, o);
         const mjtNum *x = data->site_xpos + 3 * site;
         const mjtNum *R = data->site_xmat + 9 * site; // row-major: column 0 = the link's x axis
         if (robot.workspace_dim() == 2) {
            worst = std::max({worst, std::abs(x[0] / unit - p[0]), std::abs(x[1] / unit - p[1]),
                              std::abs(x[2]), std::abs(R[0] - o[0]), std::abs(R[3] - o[1])});
         } else {
            mjtNum quat[4];
            mju_mat2Quat(quat, R);
            const double sign =
                quat[0] * o[0] + quat[1] * o[1] + quat[2] * o[2] + quat[3] * o[3] < 0 ? -1.0 : 1.0;
            for (int i = 0; i < 3; ++i)
               worst = std::max(worst, std::abs(x[i] / unit - p[i]));
            for (int i = 0; i < 4; ++i)
               worst = std::max(worst, std::abs(sign * quat[i] - o[i]));
         }
      }
   }
   return worst;
}

} // namespace

TEST_CASE("the teacher's MJCF has the model's kinematics to 1e-9") {
   CHECK(kinematics_error(*robot::paper_teacher(), 0.05, 200) < 1e-9);
   CHECK(kinematics_error(*robot::paper_teacher(), 1.0, 50) < 1e-9);
}

TEST_CASE("the student's MJCF (16 joints) has the model's kinematics to 1e-9") {
   CHECK(kinematics_error(*robot::paper_student(), 0.05, 200) < 1e-9);
}

TEST_CASE("a planar tree from JSON with a branch and uneven links") {
   const auto json = nlohmann::json::parse(R"({"type": "planar", "limits": 3.0, "velocity_limit": 5,
     "joints": [{"name": "a", "length": 0.7}, {"name": "b", "parent": "a", "length": 1.3},
                {"name": "c", "parent": "a", "length": 0.4}, {"name": "d", "parent": "c", "length": 2.1}],
     "frames": {"tool": "d"}})");
   const auto robot = robot::parse_robot(json);
   CHECK(kinematics_error(*robot, 0.1, 300) < 1e-9);
}

TEST_CASE(
    "the WAM (URDF chain, 7 joints + 5 extra hand joints) has the model's kinematics to 1e-9") {
   const std::string dir = SEGUE_SAMPLES_DIR "/pouring/robots";
   std::ifstream     in(dir + "/wam_hand.json");
   const auto        robot = robot::parse_robot(nlohmann::json::parse(in), "", dir);
   std::ifstream     urdf_in(SEGUE_SAMPLES_DIR "/robots/wam.urdf");
   const std::string urdf((std::istreambuf_iterator<char>(urdf_in)),
                          std::istreambuf_iterator<char>());
   CHECK(kinematics_error(*robot, 1.0, 200, urdf) < 1e-9);
}

TEST_CASE("Atlas's two arms from the torso (URDF, two chains sharing joints)") {
   const std::string dir = SEGUE_SAMPLES_DIR "/sweeping";
   const auto        json =
       nlohmann::json::parse(R"({"type": "urdf", "file": "../robots/atlas_v3_no_head.urdf",
     "base": "utorso", "chains": [{"tip": "l_hand"}, {"tip": "r_hand"}]})");
   const auto        robot = robot::parse_robot(json, "", dir);
   std::ifstream     urdf_in(SEGUE_SAMPLES_DIR "/robots/atlas_v3_no_head.urdf");
   const std::string urdf((std::istreambuf_iterator<char>(urdf_in)),
                          std::istreambuf_iterator<char>());
   CHECK(kinematics_error(*robot, 1.0, 200, urdf) < 1e-9);
}

TEST_CASE("an MJCF MuJoCo cannot compile is MuJoCo's error text") {
   try {
      sim::compile_mjcf("<mujoco><worldbody><geom type=\"box\"/></worldbody></mujoco>", "x.json");
      FAIL("compiled");
   } catch (const task::InputError &e) {
      const std::string what = e.what();
      CHECK(what.starts_with("x.json: MuJoCo cannot compile the simulation model: "));
      CHECK(what.find('\n') == std::string::npos);
   }
}

TEST_CASE("a finger name that is not a joint names its pointer") {
   task::SimulationEntry sim;
   sim.robot.fingers = {"lf0", "thumb"};
   CHECK_THROWS_WITH(sim::generate_mjcf(*robot::paper_teacher(), sim, "t", "m.json"),
                     "m.json: /simulation/robot/fingers/1: 'thumb' is not a joint of the robot");
}

namespace {

// Max deviation of a tool's geom from its frame's pose composed with the tool's offset, over random
// configurations (metres; rotation matrix entries).
double
tool_error(const robot::RobotModel &robot, task::SimulationEntry sim, const std::string &urdf) {
   const auto model =
       sim::compile_mjcf(sim::generate_mjcf(robot, sim, "test", "test.json", urdf), "test");
   std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
   const auto                          &tool = sim.robot.tools.at(0);
   const int geom = mj_name2id(model.get(), mjOBJ_GEOM, ("tool:" + tool.name).c_str());
   const int site = mj_name2id(model.get(), mjOBJ_SITE, sim::frame_site(tool.frame).c_str());
   REQUIRE(geom >= 0);
   REQUIRE(site >= 0);
   REQUIRE(model->geom_contype[geom] == 1); // the robot's collision class: touches objects
   REQUIRE(model->body_mass[model->geom_bodyid[geom]] >= tool.mass); // the link and its tool
   mjtNum offset[9];
   mju_quat2Mat(offset, tool.quaternion.data());
   std::mt19937 rng(3);
   double       worst = 0.0;
   for (int s = 0; s < 100; ++s) {
      for (int j = 0; j < robot.dof(); ++j) {
         const auto &l = robot.limits()[std::size_t(j)];
         const int   id =
             mj_name2id(model.get(), mjOBJ_JOINT, robot.joint_names()[std::size_t(j)].c_str());
         data->qpos[model->jnt_qposadr[id]] =
             std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
      }
      mj_kinematics(model.get(), data.get());
      const mjtNum *x = data->site_xpos + 3 * site, *R = data->site_xmat + 9 * site;
      mjtNum        expected[3], rotation[9];
      mju_mulMatVec(expected, R, tool.position.data(), 3, 3);
      mju_mulMatMat(rotation, R, offset, 3, 3, 3);
      for (int i = 0; i < 3; ++i)
         worst = std::max(worst, std::abs(x[i] + expected[i] - data->geom_xpos[3 * geom + i]));
      for (int i = 0; i < 9; ++i)
         worst = std::max(worst, std::abs(rotation[i] - data->geom_xmat[9 * geom + i]));
   }
   return worst;
}

} // namespace

TEST_CASE("a tool mounted on a frame moves with it (Atlas's hand, the teacher's wrist)") {
   task::SimulationTool brush;
   brush.name = "brush";
   brush.frame = "hand";
   brush.size = {0.04, 0.06, 0.01};
   brush.mass = 0.15;
   brush.pointer = "/simulation/robot/tools/0";
   brush.position = {0.0576, -0.0155, 0.0064};
   brush.quaternion = {0.954057, 0.26432, -0.086693, -0.111332};
   const double n = std::sqrt(0.954057 * 0.954057 + 0.26432 * 0.26432 + 0.086693 * 0.086693 +
                              0.111332 * 0.111332);
   for (auto &v : brush.quaternion)
      v /= n;
   task::SimulationEntry sim;
   sim.robot.tools = {brush};
   const std::string dir = SEGUE_SAMPLES_DIR "/sweeping";
   const auto        json = nlohmann::json::parse(
              R"({"type": "urdf", "file": "../robots/atlas_v3_no_head.urdf", "base": "utorso",
           "tip": "r_hand", "frames": {"hand": "r_hand"}})");
   const auto        atlas = robot::parse_robot(json, "", dir);
   std::ifstream     urdf_in(SEGUE_SAMPLES_DIR "/robots/atlas_v3_no_head.urdf");
   const std::string urdf((std::istreambuf_iterator<char>(urdf_in)),
                          std::istreambuf_iterator<char>());
   CHECK(tool_error(*atlas, sim, urdf) < 1e-9);
   // The frames stay where the model puts them (the tool moves none).
   CHECK(kinematics_error(*atlas, 1.0, 50, urdf) < 1e-9);

   sim.robot.length_unit = 0.05;
   sim.robot.tools[0].frame = "wrist";
   CHECK(tool_error(*robot::paper_teacher(), sim, "") < 1e-9);
   sim.robot.tools[0].frame = "palm";
   CHECK_THROWS_WITH(sim::generate_mjcf(*robot::paper_teacher(), sim, "t", "m.json"),
                     "m.json: /simulation/robot/tools/0/frame: 'palm' is not a frame of the robot");
}
