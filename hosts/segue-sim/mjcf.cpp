// The MJCF generator (mjcf.hpp).
#include "mjcf.hpp"

#include <segue/files/files.hpp>
#include <segue/robot/planar_tree.hpp>
#include <segue/robot/urdf_chain.hpp>
#include <segue/task/errors.hpp>

#include <urdf_parser/urdf_parser.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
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
   const auto &tools = simulation.robot.tools;
   for (std::size_t i = 0; i < tools.size(); ++i)
      if (robot.frame_index(tools[i].frame) < 0)
         throw task::InputError(fmt::format("{}: {}/frame: '{}' is not a frame of the robot",
                                            manifest_file, tools[i].pointer, tools[i].frame));
}

// The tools (/simulation/robot/tools) mounted on `frame`, whose site sits at `origin` in its
// body: one geom each, in the robot's collision class, with its own mass.
void tool_geoms(const task::SimulationEntry &simulation,
                const std::string           &frame,
                const std::array<double, 3> &origin,
                const std::string           &pad,
                std::ostringstream          &xml) {
   for (const auto &t : simulation.robot.tools) {
      if (t.frame != frame)
         continue;
      const auto &p = t.position;
      const auto &q = t.quaternion;
      xml << pad << "<geom name=\"" << xml_escape("tool:" + t.name) << "\" type=\""
          << task::to_string(t.shape) << "\" size=\"";
      for (std::size_t i = 0; i < t.size.size(); ++i)
         xml << (i ? " " : "") << num(t.size[i]);
      xml << "\" pos=\"" << num(origin[0] + p[0]) << ' ' << num(origin[1] + p[1]) << ' '
          << num(origin[2] + p[2]) << "\" quat=\"" << num(q[0]) << ' ' << num(q[1]) << ' '
          << num(q[2]) << ' ' << num(q[3]) << "\" mass=\"" << num(t.mass) << "\" " << robot_class
          << " rgba=\"0.85 0.55 0.2 1\"/>\n";
   }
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
      tool_geoms(simulation, joint.name, {length, 0.0, 0.0}, pad + "  ", xml);
      for (const auto &alias : aliases[std::size_t(j)]) {
         xml << pad << "  <site name=\"" << xml_escape(frame_site(alias)) << "\" pos=\""
             << num(length) << " 0 0\"/>\n";
         tool_geoms(simulation, alias, {length, 0.0, 0.0}, pad + "  ", xml);
      }
      for (int child : children[std::size_t(j + 1)])
         body(child, depth + 1);
      xml << pad << "</body>\n";
   };
   for (int root : children[0])
      body(root, 2);
}

// A spatial chain read from URDF: one body per link on the chains (base = the world frame), at its
// joint's origin; hinge or slide joints about the URDF axis; a capsule from each link to each child
// joint's origin (a sphere for a link without such an offset).
void urdf_bodies(const robot::UrdfChain      &chain,
                 const std::string           &urdf_text,
                 const task::SimulationEntry &simulation,
                 std::ostringstream          &xml) {
   const auto model = urdf::parseURDF(urdf_text);
   if (!model)
      throw robot::ModelError("the URDF of the robot could not be parsed again");
   const auto &o = simulation.robot;
   // The links on the chains: every frame's link and its ancestors up to the base.
   std::map<std::string, std::vector<std::string>> children; // link → child links on the chains
   std::set<std::string>                           on_chain{chain.base_link()};
   for (int f = 0; f < int(chain.frame_names().size()); ++f) {
      std::string link = chain.frame_link(f);
      while (link != chain.base_link() && !on_chain.contains(link)) {
         on_chain.insert(link);
         const auto l = model->getLink(link);
         if (!l || !l->getParent())
            throw robot::ModelError("link '" + link + "' is not below the base in the URDF");
         const std::string parent = l->getParent()->name;
         children[parent].push_back(link);
         link = parent;
      }
   }
   std::map<std::string, std::vector<std::string>> sites; // link → frame names on it
   for (int f = 0; f < int(chain.frame_names().size()); ++f)
      sites[chain.frame_link(f)].push_back(chain.frame_names()[std::size_t(f)]);
   const auto &names = chain.joint_names();
   const auto &limits = chain.limits();

   const auto geoms = [&](const std::string &link, const std::string &pad) {
      bool any = false;
      for (const auto &child : children[link]) {
         const auto &p =
             model->getLink(child)->parent_joint->parent_to_joint_origin_transform.position;
         const double length = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
         if (length < 1e-6)
            continue;
         xml << pad << "<geom type=\"capsule\" fromto=\"0 0 0 " << num(p.x) << ' ' << num(p.y)
             << ' ' << num(p.z) << "\" size=\"" << num(std::max(o.radius_ratio * length, 0.005))
             << "\" " << robot_class << "/>\n";
         any = true;
      }
      if (!any)
         xml << pad << "<geom type=\"sphere\" size=\"0.02\" " << robot_class << "/>\n";
      for (const auto &frame : sites[link]) {
         xml << pad << "<site name=\"" << xml_escape(frame_site(frame)) << "\"/>\n";
         tool_geoms(simulation, frame, {0.0, 0.0, 0.0}, pad, xml);
      }
   };
   std::function<void(const std::string &, int)> body = [&](const std::string &link, int depth) {
      const std::string pad(std::size_t(depth) * 2, ' ');
      const auto        joint = model->getLink(link)->parent_joint;
      const auto       &t = joint->parent_to_joint_origin_transform;
      xml << pad << "<body name=\"" << xml_escape(link) << "\" pos=\"" << num(t.position.x) << ' '
          << num(t.position.y) << ' ' << num(t.position.z) << "\" quat=\"" << num(t.rotation.w)
          << ' ' << num(t.rotation.x) << ' ' << num(t.rotation.y) << ' ' << num(t.rotation.z)
          << "\">\n";
      if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS ||
          joint->type == urdf::Joint::PRISMATIC) {
         const auto it = std::find(names.begin(), names.end(), joint->name);
         if (it == names.end())
            throw robot::ModelError("joint '" + joint->name + "' is not a joint of the model");
         const auto &l = limits[std::size_t(it - names.begin())];
         xml << pad << "  <joint name=\"" << xml_escape(joint->name) << "\" type=\""
             << (joint->type == urdf::Joint::PRISMATIC ? "slide" : "hinge") << "\" axis=\""
             << num(joint->axis.x) << ' ' << num(joint->axis.y) << ' ' << num(joint->axis.z)
             << "\"";
         if (joint->type == urdf::Joint::CONTINUOUS)
            xml << " limited=\"false\"/>\n";
         else
            xml << " limited=\"true\" range=\"" << num(l.lower) << ' ' << num(l.upper) << "\"/>\n";
      }
      geoms(link, pad + "  ");
      for (const auto &child : children[link])
         body(child, depth + 1);
      xml << pad << "</body>\n";
   };
   // The base link is the world frame: its geoms and sites in the worldbody.
   geoms(chain.base_link(), "    ");
   for (const auto &child : children[chain.base_link()])
      body(child, 2);
   // Joints outside the URDF's chains (a hand it does not model): a small body each at the base.
   for (std::size_t j = 0; j < names.size(); ++j) {
      if (model->getJoint(names[j]))
         continue;
      xml << "    <body name=\"extra:" << xml_escape(names[j]) << "\">\n"
          << "      <inertial pos=\"0 0 0\" mass=\"0.01\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n"
          << "      <joint name=\"" << xml_escape(names[j])
          << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"" << num(limits[j].lower)
          << ' ' << num(limits[j].upper) << "\"/>\n"
          << "    </body>\n";
   }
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
   return 0.0; // URDF chains: not bounded here (no reach check)
}

std::string generate_mjcf(const robot::RobotModel     &robot,
                          const task::SimulationEntry &simulation,
                          const std::string           &name,
                          const std::string           &manifest_file,
                          const std::string           &urdf_text) {
   check_fingers(robot, simulation, manifest_file);
   const auto *tree = dynamic_cast<const robot::PlanarTree *>(&robot);
   const auto *chain = dynamic_cast<const robot::UrdfChain *>(&robot);
   if (!tree && !(chain && !urdf_text.empty()))
      throw robot::ModelError("segue-sim generates MJCF for planar robots and URDF chains only");
   const auto        &o = simulation.robot;
   std::ostringstream xml;
   xml << "<mujoco model=\"" << xml_escape(name) << "\">\n";
   xml << "  <compiler angle=\"radian\"/>\n";
   // A planar robot moves in the vertical x-y plane: y up. A URDF robot: z up.
   xml << "  <option timestep=\"" << num(simulation.timestep) << "\" gravity=\""
       << (tree ? "0 -9.81 0" : "0 0 -9.81") << "\" integrator=\"implicit\" cone=\"elliptic\"/>\n";
   xml << "  <default>\n";
   // One contact parameter set for every experiment: condim 4 (torsional friction, for grasps).
   xml << "    <geom condim=\"4\" solref=\"0.01 1\" solimp=\"0.95 0.99 0.001\" density=\""
       << num(o.density) << "\" friction=\"" << num(o.friction) << " 0.005 0.0001\"/>\n";
   xml << "    <joint damping=\"" << num(o.damping) << "\" armature=\"" << num(o.armature)
       << "\"/>\n";
   xml << "  </default>\n";
   // For the frames only (render.hpp): a light grey background instead of OpenGL's black.
   xml << "  <asset>\n    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" "
          "rgb1=\"0.92 0.94 0.97\" rgb2=\"0.78 0.82 0.88\" width=\"32\" height=\"32\"/>\n"
          "  </asset>\n";
   xml << "  <worldbody>\n";
   xml << "    <light pos=\"0 0 3\" dir=\"0 0 -1\"/>\n";
   if (tree)
      planar_bodies(*tree, simulation, xml);
   else
      urdf_bodies(*chain, urdf_text, simulation, xml);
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
