// The manifest's optional `simulation` section (docs/manifest.md, "simulation";
// docs/simulation.md): how the task's robot becomes a MuJoCo model (scale, collision sizes, servo
// gains), the scene's bodies and the simulation checks that `segue-sim` evaluates. Read with the
// rest of the manifest (so `segue validate` checks it) but used only by the simulation host
// (hosts/segue-sim).
//
// Units: SI (metres, kilograms, seconds). A planar robot moves in the vertical x-y plane of the
// simulation (y up, gravity −y), its lengths scaled by /simulation/length_unit (metres per robot
// unit); a URDF robot is in metres already, z up, gravity −z.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace segue::task {

class JsonNode;

enum class BodyShape { box, sphere, cylinder, capsule };

// /simulation/bodies/N: a rigid body of the scene. `size` holds MuJoCo's half sizes: box (x, y, z),
// sphere (radius), cylinder and capsule (radius, half length along the body's z axis).
struct SimulationBody {
   std::string           name;
   BodyShape             shape = BodyShape::box;
   std::vector<double>   size;
   double                mass = 0.1;             // [kg]; ignored for a fixed body
   double                friction = 0.8;         // sliding friction coefficient, in (0, 1]
   std::array<double, 3> position{};             // [m] world frame
   std::array<double, 4> quaternion{1, 0, 0, 0}; // (w, x, y, z), normalised when read
   bool                  fixed = false;          // a fixture (table, shelf): welded to the world
   std::string           pointer;                // /simulation/bodies/N
};

// /simulation/robot/tools/N: a rigid tool mounted on a robot frame (a brush, a paddle): one more
// collision geom of the frame's link (the robot's collision class), at `position` and `quaternion`
// in the frame (metres; planar: x along the link), with its own mass. Part of the robot, not an
// object: it moves no frame of the model.
struct SimulationTool {
   std::string           name;
   std::string           frame; // a frame of the robot model
   BodyShape             shape = BodyShape::box;
   std::vector<double>   size;                   // MuJoCo's half sizes [m], as a body's
   double                mass = 0.1;             // [kg]
   std::array<double, 3> position{};             // [m] in the frame
   std::array<double, 4> quaternion{1, 0, 0, 0}; // (w, x, y, z) in the frame, normalised
   std::string           pointer;                // /simulation/robot/tools/N
};

// /simulation/robot: how the generated MJCF realises the robot (docs/simulation.md, "robot").
struct SimulationRobot {
   double length_unit = 1.0;            // [m per robot length unit] (planar robots)
   double radius_ratio = 0.075;         // link capsule radius = ratio × link length
   double finger_depth = 0.01;          // [m] half depth (out of the plane) of a finger pad box
   std::vector<std::string>    fingers; // joints whose links are box pads (default: none)
   double                      density = 1000.0; // [kg/m³] of the links
   double                      damping = 0.5;    // [N·m·s/rad] joint damping
   double                      armature = 0.05;  // [kg·m²] reflected rotor inertia per joint
   double                      kp = 400.0; // [N·m/rad] position servo on the integrated command
   double                      kv = 20.0;  // [N·m·s/rad] velocity servo on the commanded velocity
   double                      finger_kp = 20.0; // [N·m/rad] the same for the joints in `fingers`
   double                      finger_kv = 1.0;  // [N·m·s/rad]
   double                      windup = 0.3; // [rad] |q_ref − q| bound of the integrated command
   double                      friction = 1.0; // finger and link friction coefficient, in (0, 1]
   std::vector<SimulationTool> tools;          // mounted on robot frames (default: none)
};

enum class SimulationCheckType {
   object_at_end,
   object_lifted,
   object_never_dropped,
   object_off_fixtures,
   object_contact_force,
   objects_in_region
};

// /simulation/checks/N (docs/simulation.md, "checks").
struct SimulationCheck {
   std::string           name;
   SimulationCheckType   type = SimulationCheckType::object_at_end;
   int                   body = 0;          // index into bodies
   std::array<double, 3> point{};           // object_at_end: [m]
   double                radius = 0.02;     // object_at_end: [m] pass when the distance ≤ radius
   double                height = 0.0;      // object_lifted: [m] above the body's initial height
   double                from = 0.0;        // window [s] (object_lifted, object_never_dropped)
   double                to = 1e300;        // [s]; default: the end of the run
   double                max_fall = 0.05;   // object_never_dropped: [s] of free flight at most
   double                min_seconds = 0.3; // object_off_fixtures: [s] off every fixture at least
   double                max_force = 1e300; // object_contact_force: [N] normal force at most
   // objects_in_region: the free bodies counted, the region's corners [m] (world frame, an
   // axis-aligned box) and the fraction of them whose final centre lies inside at least.
   std::vector<int>      bodies;
   std::array<double, 3> lower{}, upper{};
   double                min_fraction = 0.8;
   std::string           pointer;
};

// /simulation/perturbations/N: an external force pushing a body (a robot link: its joint's name, or
// a scene body) during [from, from + duration] s, in the world frame, at the body's centre of mass.
struct SimulationPerturbation {
   std::string           body;
   std::array<double, 3> force{}; // [N]
   double                from = 0.0;
   double                duration = 0.2;
   std::string           pointer;
};

// /simulation/render/camera: MuJoCo's free camera (docs/simulation.md, "Pictures"). An absent field
// takes the default that frames the robot's reach and the scene's bodies.
struct SimulationCamera {
   std::optional<std::array<double, 3>> lookat;      // [m] the point looked at (world frame)
   std::optional<double>                distance;    // [m] from `lookat`
   std::optional<double>                azimuth;     // [deg] about the world's z axis
   std::optional<double>                elevation;   // [deg] above the x-y plane (−90: from +z)
   double                               fovy = 45.0; // [deg] vertical field of view
};

// /simulation/render: frames rendered offscreen at chosen phases (or times) of the run.
struct SimulationRender {
   std::vector<double> phases{0.0, 0.25, 0.5, 0.75, 1.0}; // in [0, 1]
   std::vector<double> times;                             // [s], besides the phases
   int                 width = 480, height = 360;         // [px]
   SimulationCamera    camera;
   bool                given = false; // the manifest holds /simulation/render (frames required)
   std::string         pointer = "/simulation/render";
};

struct SimulationEntry {
   double                       timestep = 0.002; // [s] physics step; /execution/dt a multiple
   int                          substeps = 5;     // dt / timestep
   SimulationRobot              robot;
   std::vector<SimulationBody>  bodies;
   std::vector<SimulationCheck> checks;
   std::vector<SimulationPerturbation> perturbations;
   SimulationRender                    render;
   std::string                         pointer = "/simulation";
   int body_index(const std::string &name) const noexcept; // −1 when absent
};

// Reads /simulation; `dt` is /execution/dt (the timestep must divide it). Throws InputError naming
// the file and the JSON pointer.
SimulationEntry parse_simulation(const JsonNode &node, double dt);

std::string to_string(BodyShape shape);

} // namespace segue::task
