// The MJCF generator (mjcf.hpp).
#include "mjcf.hpp"

#include <segue/robot/planar_tree.hpp>
#include <segue/task/errors.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace segue::sim {
namespace {

// 17 significant digits: the MJCF reproduces the model's numbers exactly.
std::string num(double v) {
   return fmt::format("{:.17g}", v);
}

std::string xml_escape(const std::string &text) {
   std::string out;
   for (char c : text) {
      switch (c) {
      case '&':
         out += "&amp;";
         break;
      case '<':
         out += "&lt;";
         break;
      case '>':
         out += "&gt;";
         break;
      case '"':
         out += "&quot;";
         break;
      case '\'':
         out += "&apos;";
         break;
      default:
         out += c;
      }
   }
   return out;
}

// Collision classes (contype, conaffinity): a pair collides when (contype1 & conaffinity2) or
// (contype2 & conaffinity1) is non-zero.
constexpr const char *robot_class = "contype=\"1\" conaffinity=\"2\"";
constexpr const char *fixture_class = "contype=\"2\" conaffinity=\"1\"";
constexpr const char *object_class = "contype=\"3\" conaffinity=\"3\"";

bool is_finger(const task::SimulationRobot &options, const std::string &joint) {
   return std::find(options.fingers.begin(), options.fingers.end(), joint) != options.fingers.end();
}

void check_fingers(const robot::RobotModel     &robot,
                   const task::SimulationEntry &simulation,
                   const std::string           &manifest_file) {
   const auto &fingers = simulation.robot.fingers;
   for (std::size_t i = 0; i < fingers.size(); ++i)
      if (robot.joint_index(fingers[i]) < 0)
         throw task::InputError(
             fmt::format("{}: {}/robot/fingers/{}: '{}' is not a joint of the robot", manifest_file,
                         simulation.pointer, i, fingers[i]));
}

void planar_bodies(const robot::PlanarTree     &tree,
                   const task::SimulationEntry &simulation,
                   std::ostringstream          &xml) {
   const auto  &o = simulation.robot;
   const auto  &joints = tree.joints();
   const double unit = o.length_unit;
   // Children of each joint, in declaration order.
   std::vector<std::vector<int>> children(joints.size() + 1);
   for (int j = 0; j < int(joints.size()); ++j)
      children[std::size_t(tree.parent_index(j) + 1)].push_back(j);
   // The aliases of each joint's frame.
   std::vector<std::vector<std::string>> aliases(joints.size());
   for (int f = int(joints.size()); f < int(tree.frame_names().size()); ++f)
      aliases[std::size_t(tree.frame_joint(f))].push_back(tree.frame_names()[std::size_t(f)]);

   std::function<void(int, int)> body = [&](int j, int depth) {
      const auto       &joint = joints[std::size_t(j)];
      const int         parent = tree.parent_index(j);
      const double      x = parent < 0 ? 0.0 : joints[std::size_t(parent)].length * unit;
      const double      length = joint.length * unit;
      const double      radius = o.radius_ratio * length;
      const std::string pad(std::size_t(depth) * 2, ' ');
      const std::string name = xml_escape(joint.name);
      xml << pad << "<body name=\"" << name << "\" pos=\"" << num(x) << " 0 0\">\n";
      xml << pad << "  <joint name=\"" << name
          << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"" << num(joint.limits.lower)
          << ' ' << num(joint.limits.upper) << "\"/>\n";
      if (is_finger(o, joint.name))
         xml << pad << "  <geom name=\"" << name << "\" type=\"box\" pos=\"" << num(length / 2)
             << " 0 0\" size=\"" << num(length / 2) << ' ' << num(radius) << ' '
             << num(o.finger_depth) << "\" " << robot_class << "/>\n";
      else
         xml << pad << "  <geom name=\"" << name << "\" type=\"capsule\" fromto=\"0 0 0 "
             << num(length) << " 0 0\" size=\"" << num(radius) << "\" " << robot_class << "/>\n";
      xml << pad << "  <site name=\"" << xml_escape(frame_site(joint.name)) << "\" pos=\""
          << num(length) << " 0 0\"/>\n";
      for (const auto &alias : aliases[std::size_t(j)])
         xml << pad << "  <site name=\"" << xml_escape(frame_site(alias)) << "\" pos=\""
             << num(length) << " 0 0\"/>\n";
      for (int child : children[std::size_t(j + 1)])
         body(child, depth + 1);
      xml << pad << "</body>\n";
   };
   for (int root : children[0])
      body(root, 2);
}

void scene_bodies(const task::SimulationEntry &simulation, std::ostringstream &xml) {
   for (const auto &b : simulation.bodies) {
      const auto &p = b.position;
      const auto &q = b.quaternion;
      xml << "    <body name=\"" << xml_escape(b.name) << "\" pos=\"" << num(p[0]) << ' '
          << num(p[1]) << ' ' << num(p[2]) << "\" quat=\"" << num(q[0]) << ' ' << num(q[1]) << ' '
          << num(q[2]) << ' ' << num(q[3]) << "\">\n";
      if (!b.fixed)
         xml << "      <freejoint name=\"" << xml_escape(b.name) << "\"/>\n";
      xml << "      <geom name=\"" << xml_escape(b.name) << "\" type=\"" << task::to_string(b.shape)
          << "\" size=\"";
      for (std::size_t i = 0; i < b.size.size(); ++i)
         xml << (i ? " " : "") << num(b.size[i]);
      xml << "\" friction=\"" << num(b.friction) << " 0.005 0.0001\" "
          << (b.fixed ? fixture_class : object_class);
      if (!b.fixed)
         xml << " mass=\"" << num(b.mass) << "\"";
      xml << " rgba=\"" << (b.fixed ? "0.6 0.5 0.4 1" : "0.2 0.5 0.9 1") << "\"/>\n";
      xml << "    </body>\n";
   }
}

} // namespace

std::string frame_site(const std::string &frame) {
   return "frame:" + frame;
}
std::string position_actuator(const std::string &joint) {
   return "p:" + joint;
}
std::string velocity_actuator(const std::string &joint) {
   return "v:" + joint;
}

double reach(const robot::RobotModel &robot, const task::SimulationEntry &simulation) {
   if (const auto *tree = dynamic_cast<const robot::PlanarTree *>(&robot)) {
      std::vector<double> to_end(tree->joints().size(), 0.0);
      double              longest = 0.0;
      for (std::size_t j = 0; j < to_end.size(); ++j) {
         const int parent = tree->parent_index(int(j));
         to_end[j] = (parent < 0 ? 0.0 : to_end[std::size_t(parent)]) + tree->joints()[j].length;
         longest = std::max(longest, to_end[j]);
      }
      return longest * simulation.robot.length_unit;
   }
   return 0.0;
}

std::string generate_mjcf(const robot::RobotModel     &robot,
                          const task::SimulationEntry &simulation,
                          const std::string           &name,
                          const std::string           &manifest_file) {
   check_fingers(robot, simulation, manifest_file);
   const auto *tree = dynamic_cast<const robot::PlanarTree *>(&robot);
   if (!tree)
      throw robot::ModelError("segue-sim generates MJCF for planar robots only (a URDF robot is "
                              "not supported yet)");
   const auto        &o = simulation.robot;
   std::ostringstream xml;
   xml << "<mujoco model=\"" << xml_escape(name) << "\">\n";
   xml << "  <compiler angle=\"radian\"/>\n";
   // A planar robot moves in the vertical x-y plane: y up.
   xml << "  <option timestep=\"" << num(simulation.timestep)
       << "\" gravity=\"0 -9.81 0\" integrator=\"implicit\" cone=\"elliptic\"/>\n";
   xml << "  <default>\n";
   // One contact parameter set for every experiment: condim 4 (torsional friction, for grasps).
   xml << "    <geom condim=\"4\" solref=\"0.01 1\" solimp=\"0.95 0.99 0.001\" density=\""
       << num(o.density) << "\" friction=\"" << num(o.friction) << " 0.005 0.0001\"/>\n";
   xml << "    <joint damping=\"" << num(o.damping) << "\" armature=\"" << num(o.armature)
       << "\"/>\n";
   xml << "  </default>\n";
   xml << "  <worldbody>\n";
   xml << "    <light pos=\"0 0 3\" dir=\"0 0 -1\"/>\n";
   planar_bodies(*tree, simulation, xml);
   scene_bodies(simulation, xml);
   xml << "  </worldbody>\n";
   xml << "  <actuator>\n";
   for (const auto &joint : robot.joint_names()) {
      const bool finger = is_finger(o, joint);
      xml << "    <position name=\"" << xml_escape(position_actuator(joint)) << "\" joint=\""
          << xml_escape(joint) << "\" kp=\"" << num(finger ? o.finger_kp : o.kp) << "\"/>\n";
      xml << "    <velocity name=\"" << xml_escape(velocity_actuator(joint)) << "\" joint=\""
          << xml_escape(joint) << "\" kv=\"" << num(finger ? o.finger_kv : o.kv) << "\"/>\n";
   }
   xml << "  </actuator>\n";
   xml << "</mujoco>\n";
   return xml.str();
}

} // namespace segue::sim
