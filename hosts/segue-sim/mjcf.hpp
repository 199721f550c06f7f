// The MJCF (MuJoCo's model format) of a task's robot and scene (docs/simulation.md, "robot"):
// planar trees (robot::PlanarTree) and spatial chains read from URDF (robot::UrdfChain).
//
// The robot is generated from its kinematics, never from meshes: each link is a capsule from its
// joint to the next (radius = radius_ratio × length), each finger link a box pad; hinge joints with
// the model's limits, damping and armature; per joint an integrated position servo (kp, ctrl =
// q_ref) and a velocity servo (kv, ctrl = the commanded q̇). A site "frame:<name>" sits at every
// frame of the model, so its pose can be compared with the model's forward kinematics.
// Collision classes: robot geoms touch objects and fixtures, not each other; fixtures touch
// robots and objects; objects touch everything.
#pragma once

#include <segue/robot/model.hpp>
#include <segue/task/simulation.hpp>

#include <string>

namespace segue::sim {

// Where a frame of the robot sits in the world of the MJCF, in metres.
struct MjcfScale {
   double length_unit = 1.0; // metres per robot length unit (planar); 1 for URDF robots
};

// The MJCF text. `name` becomes the model's name. Throws robot::ModelError for a robot the
// generator cannot build (the message names the joint or link) and task::InputError when a
// /simulation/robot/fingers name is not a joint (naming its pointer and `manifest_file`).
// A URDF chain (robot::UrdfChain) needs its URDF text, `urdf_text`, for the joint origins and
// axes: its links become bodies at their joints' origins (positions in metres, z up, gravity −z).
std::string generate_mjcf(const robot::RobotModel     &robot,
                          const task::SimulationEntry &simulation,
                          const std::string           &name,
                          const std::string           &manifest_file,
                          const std::string           &urdf_text = "");

// The site name of a robot frame, the actuator names of a joint.
std::string frame_site(const std::string &frame);
std::string position_actuator(const std::string &joint);
std::string velocity_actuator(const std::string &joint);

// How far a point of the robot can be from its base [m]: the sum of the link lengths of the
// longest chain (planar), or of the joint offsets (URDF).
double reach(const robot::RobotModel &robot, const task::SimulationEntry &simulation);

} // namespace segue::sim
