// The simulation host's loop (simulator.hpp).
#include "simulator.hpp"

#include "mjcf.hpp"

#include <segue/controller.hpp>
#include <segue/files/files.hpp>
#include <segue/robot/task_map.hpp>
#include <segue/task/errors.hpp>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>

namespace segue::sim {
namespace {

using Clock = std::chrono::steady_clock;

// MuJoCo reports a fatal error through mju_user_error (its default exits the process): ours says
// so on one line, removes the temporaries of the output being written and exits 1.
extern "C" void fatal_mujoco_error(const char *message) {
   std::fprintf(stderr, "segue-sim: MuJoCo error: %s\n", message);
   files::remove_live_temporaries();
   std::_Exit(1);
}
// Warnings (e.g. "Nan, Inf or huge value in QACC") are read from mjData::warning after each
// step, not printed.
extern "C" void quiet_mujoco_warning(const char *) {}

struct DataDeleter {
   void operator()(mjData *d) const noexcept { mj_deleteData(d); }
};
struct VfsDeleter {
   void operator()(mjVFS *v) const noexcept {
      mj_deleteVFS(v);
      delete v;
   }
};

task::SimulationEntry simulation_of(const task::Task &task) {
   return task.manifest.simulation ? *task.manifest.simulation : task::SimulationEntry{};
}

} // namespace

void ModelDeleter::operator()(mjModel *m) const noexcept {
   mj_deleteModel(m);
}

ModelPointer compile_mjcf(const std::string &xml, const std::string &where) {
   std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
   mj_defaultVFS(vfs.get());
   const char *name = "segue_model.xml";
   if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0)
      throw task::InputError(where + ": cannot hold the generated MJCF in MuJoCo's file system");
   const int index = mj_findFileVFS(vfs.get(), name);
   std::memcpy(vfs->filedata[index], xml.data(), xml.size());
   char                                   error[1000] = "";
   std::unique_ptr<mjModel, ModelDeleter> model(mj_loadXML(name, vfs.get(), error, sizeof error));
   if (!model) {
      std::string text(error);
      std::replace(text.begin(), text.end(), '\n', ' ');
      while (!text.empty() && text.back() == ' ')
         text.pop_back();
      throw task::InputError(
          fmt::format("{}: MuJoCo cannot compile the simulation model: {}", where, text));
   }
   return model;
}

namespace {

bool state_finite(const mjModel *m, const mjData *d) {
   for (int i = 0; i < m->nq; ++i)
      if (!std::isfinite(d->qpos[i]))
         return false;
   for (int i = 0; i < m->nv; ++i)
      if (!std::isfinite(d->qvel[i]))
         return false;
   return true;
}

int warnings(const mjData *d) {
   return d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQPOS].number +
          d->warning[mjWARN_BADQVEL].number;
}

std::string csv_number(double v) {
   return fmt::format("{:.10g}", v);
}

// The longest stretch [s] of the window [from, to] in which `touching` (one flag per physics step
// of h seconds) was false: a fall (no contact at all) or a carry (no fixture touched).
double longest_free_stretch(const std::vector<char> &touching, double from, double to, double h) {
   double longest = 0.0, run = 0.0;
   for (std::size_t s = 0; s < touching.size(); ++s) {
      const double time = double(s + 1) * h;
      if (time < from - 1e-9 || time > to + 1e-9) {
         run = 0.0;
         continue;
      }
      run = touching[s] ? 0.0 : run + h;
      longest = std::max(longest, run);
   }
   return longest;
}

// A free body of the scene: where its pose lives in mjData.
struct Tracked {
   int         scene = 0; // index into /simulation/bodies
   int         body = 0;  // MuJoCo body id
   std::string name;
};

} // namespace

std::string task_mjcf(const task::Task &task) {
   const auto &m = task.manifest;
   std::string urdf;
   if (m.robot.is_object() && m.robot.value("type", "") == "urdf" && m.robot.contains("file") &&
       m.robot["file"].is_string()) {
      std::filesystem::path file = m.robot["file"].get<std::string>();
      if (file.is_relative())
         file = std::filesystem::absolute(m.robot_file).parent_path() / file;
      try {
         urdf = files::read_input(file.string(), "a URDF file");
      } catch (const files::FileError &e) {
         throw task::InputError(e.what());
      }
   }
   return generate_mjcf(*task.robot, simulation_of(task), m.name, m.file, urdf);
}

SimulationOutcome simulate(std::shared_ptr<task::Task>                 task_ptr,
                           std::shared_ptr<const weights::WeightModel> weight_model) {
   mju_user_error = fatal_mujoco_error;
   mju_user_warning = quiet_mujoco_warning;
   const task::Task &task = *task_ptr;
   const auto       &manifest = task.manifest;
   const auto        simulation = simulation_of(task);
   const std::string where = manifest.file + ": " + simulation.pointer;
   SimulationOutcome out;
   try {
      out.mjcf = task_mjcf(task);
   } catch (const robot::ModelError &e) {
      throw task::InputError(fmt::format("{}: {}", where, e.what()));
   }
   const auto                           model = compile_mjcf(out.mjcf, where);
   std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
   mjModel                             *m = model.get();
   mjData                              *d = data.get();

   // The robot's joints and actuators in q order.
   const auto      &joints = task.robot->joint_names();
   const int        dof = int(joints.size());
   const auto       n = static_cast<std::size_t>(dof);
   std::vector<int> qpos_adr(n), dof_adr(n), pos_act(n), vel_act(n);
   for (int j = 0; j < dof; ++j) {
      const auto &name = joints[std::size_t(j)];
      const int   id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      pos_act[std::size_t(j)] = mj_name2id(m, mjOBJ_ACTUATOR, position_actuator(name).c_str());
      vel_act[std::size_t(j)] = mj_name2id(m, mjOBJ_ACTUATOR, velocity_actuator(name).c_str());
      if (id < 0 || pos_act[std::size_t(j)] < 0 || vel_act[std::size_t(j)] < 0)
         throw task::InputError(where + ": the generated model lacks joint '" + name + "'");
      qpos_adr[std::size_t(j)] = m->jnt_qposadr[id];
      dof_adr[std::size_t(j)] = m->jnt_dofadr[id];
   }
   const bool      planar = task.robot->workspace_dim() == 2;
   const int       up = planar ? 1 : 2; // the axis against gravity
   const auto     &q0v = manifest.execution.q0;
   Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(q0v.data(), long(q0v.size()));
   for (int j = 0; j < dof; ++j)
      d->qpos[qpos_adr[std::size_t(j)]] = q0[j];
   mj_forward(m, d);

   // The scene at the start: nothing overlaps, every free object within the robot's reach.
   std::vector<int> body_of_geom_scene(std::size_t(m->ngeom), -1); // geom → scene body (−1 robot)
   std::vector<Tracked> tracked;
   for (std::size_t i = 0; i < simulation.bodies.size(); ++i) {
      const auto &b = simulation.bodies[i];
      const int   id = mj_name2id(m, mjOBJ_BODY, b.name.c_str());
      if (id < 0)
         throw task::InputError(where + ": the generated model lacks body '" + b.name + "'");
      for (int g = 0; g < m->ngeom; ++g)
         if (m->geom_bodyid[g] == id)
            body_of_geom_scene[std::size_t(g)] = int(i);
      if (!b.fixed)
         tracked.push_back({int(i), id, b.name});
   }
   const auto geom_owner = [&](int g) {
      const int s = body_of_geom_scene[std::size_t(g)];
      return s < 0 ? fmt::format("the robot (link '{}', at /execution/q0)",
                                 mj_id2name(m, mjOBJ_GEOM, g) ? mj_id2name(m, mjOBJ_GEOM, g) : "?")
                   : fmt::format("'{}'", simulation.bodies[std::size_t(s)].name);
   };
   for (int c = 0; c < d->ncon; ++c) {
      const auto &con = d->contact[c];
      if (con.dist < -1e-3) {
         const int s1 = body_of_geom_scene[std::size_t(con.geom1)];
         const int s2 = body_of_geom_scene[std::size_t(con.geom2)];
         const int s = s1 >= 0 ? s1 : s2;
         throw task::InputError(
             fmt::format("{}: {}: {} and {} overlap by {:.1f} mm at the start", manifest.file,
                         s >= 0 ? simulation.bodies[std::size_t(s)].pointer : simulation.pointer,
                         geom_owner(con.geom1), geom_owner(con.geom2), -con.dist * 1e3));
      }
   }
   const double reach_m = reach(*task.robot, simulation);
   for (const auto &t : tracked) {
      const auto  &b = simulation.bodies[std::size_t(t.scene)];
      const double extent = m->geom_rbound[m->body_geomadr[t.body]];
      const double distance =
          std::sqrt(b.position[0] * b.position[0] + b.position[1] * b.position[1] +
                    (planar ? 0.0 : b.position[2] * b.position[2]));
      const bool off_plane =
          planar && std::abs(b.position[2]) - extent > simulation.robot.finger_depth;
      if (reach_m > 0.0 && (distance - extent > reach_m || off_plane))
         throw task::InputError(fmt::format(
             "{}: {}/position: '{}' is out of the robot's reach ({})", manifest.file, b.pointer,
             b.name,
             off_plane
                 ? fmt::format("{:.3f} m out of the robot's plane z = 0", std::abs(b.position[2]))
                 : fmt::format("{:.3f} m from its base, the robot reaches {:.3f} m",
                               distance - extent, reach_m)));
   }

   // External pushes (/simulation/perturbations): the body of a robot joint's link or a scene body.
   std::vector<int> pushed(simulation.perturbations.size());
   for (std::size_t i = 0; i < pushed.size(); ++i) {
      const auto &p = simulation.perturbations[i];
      pushed[i] = mj_name2id(m, mjOBJ_BODY, p.body.c_str());
      if (pushed[i] <= 0)
         throw task::InputError(fmt::format("{}: {}/body: no body '{}' to push (a joint of the "
                                            "robot or a body of /simulation/bodies)",
                                            manifest.file, p.pointer, p.body));
   }

   // The controller: the same API a user's loop calls.
   Controller controller =
       weight_model ? Controller(task_ptr, weight_model) : Controller::manual(task_ptr);
   controller.reset(q0);
   std::vector<robot::TaskQuantity> quantities;
   for (std::size_t i = 0; i < task.bindings.size(); ++i) {
      const auto &q = task.layout.quantities[i];
      quantities.push_back({q.name, q.geometry, q.dim, task.bindings[i]});
   }
   robot::TaskMap map(task.robot, quantities);

   const int        steps = controller.planned_steps();
   const double     dt = controller.dt();
   const int        substeps = simulation.substeps;
   const int        n_skills = int(task.layout.skills.size());
   exec::Trajectory traj;
   traj.phase.resize(steps);
   traj.time.resize(steps);
   traj.q.resize(steps + 1, dof);
   traj.qdot.resize(steps, dof);
   traj.values.resize(steps + 1, map.value_size());
   traj.skill_weights.resize(steps, n_skills);

   // Per control step: each free body's pose; per physics step: its contacts.
   const std::size_t              nt = tracked.size();
   Eigen::MatrixXd                poses(steps + 1, long(7 * nt));
   std::vector<std::vector<char>> touching_any(nt), touching_robot(nt), touching_fixture(nt);
   std::vector<double>            max_force(nt, 0.0);
   const auto                     record_pose = [&](int row) {
      for (std::size_t k = 0; k < nt; ++k)
         for (int i = 0; i < 3; ++i) {
            poses(row, long(7 * k) + i) = d->xpos[3 * tracked[k].body + i];
            poses(row, long(7 * k) + 3 + i) = d->xquat[4 * tracked[k].body + i];
            poses(row, long(7 * k) + 6) = d->xquat[4 * tracked[k].body + 3];
         }
   };
   // Reserved before the run: the loop allocates nothing per step (MuJoCo works in its arena).
   for (std::size_t k = 0; k < nt; ++k) {
      touching_any[k].reserve(std::size_t(steps) * std::size_t(simulation.substeps));
      touching_robot[k].reserve(std::size_t(steps) * std::size_t(simulation.substeps));
      touching_fixture[k].reserve(std::size_t(steps) * std::size_t(simulation.substeps));
   }
   std::vector<char> any(nt), rob(nt), fix(nt);
   const auto        record_contacts = [&]() {
      std::fill(any.begin(), any.end(), 0);
      std::fill(rob.begin(), rob.end(), 0);
      std::fill(fix.begin(), fix.end(), 0);
      for (int c = 0; c < d->ncon; ++c) {
         const auto &con = d->contact[c];
         if (con.dist > 0.0)
            continue; // within the margin, not touching
         mjtNum force[6];
         mj_contactForce(m, d, c, force);
         const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
         for (std::size_t k = 0; k < nt; ++k) {
            const int other = b1 == tracked[k].body   ? con.geom2
                                     : b2 == tracked[k].body ? con.geom1
                                                             : -1;
            if (other < 0)
               continue;
            any[k] = 1;
            const int s = body_of_geom_scene[std::size_t(other)];
            if (s < 0)
               rob[k] = 1;
            else if (simulation.bodies[std::size_t(s)].fixed)
               fix[k] = 1;
            max_force[k] = std::max(max_force[k], std::abs(force[0]));
         }
      }
      for (std::size_t k = 0; k < nt; ++k) {
         touching_any[k].push_back(any[k]);
         touching_robot[k].push_back(rob[k]);
         touching_fixture[k].push_back(fix[k]);
      }
   };
   record_pose(0);
   // The states the frames are rendered from: reserved before the run (no allocation per step).
   out.states.assign(std::size_t(steps) + 1, std::vector<double>(std::size_t(m->nq)));
   std::copy(d->qpos, d->qpos + m->nq, out.states[0].begin());

   Eigen::VectorXd     q(dof), qdot(dof), q_ref = q0;
   const auto         &limits = task.robot->limits();
   const double        windup = simulation.robot.windup;
   double              control_seconds = 0.0, physics_seconds = 0.0;
   std::vector<double> control_us, physics_us; // per control step
   control_us.reserve(std::size_t(steps));
   physics_us.reserve(std::size_t(steps));
   const int   warnings_at_start = warnings(d);
   std::string unstable_message;
   int         t = 0;
   for (; t < steps; ++t) {
      for (int j = 0; j < dof; ++j)
         q[j] = d->qpos[qpos_adr[std::size_t(j)]];
      traj.q.row(t) = q.transpose();
      map.update(q);
      traj.values.row(t) = map.values().transpose();
      const auto   c0 = Clock::now();
      const auto   status = controller.step(q, t * dt, qdot);
      const double control_step = std::chrono::duration<double>(Clock::now() - c0).count();
      control_seconds += control_step;
      control_us.push_back(control_step * 1e6);
      if (!status.ok()) {
         traj.status = status;
         traj.message = status.message;
         break;
      }
      traj.phase[t] = controller.phase();
      traj.time[t] = t * dt;
      traj.qdot.row(t) = qdot.transpose();
      for (int k = 0; k < n_skills; ++k)
         traj.skill_weights(t, k) = controller.skill_weight(k);
      for (int j = 0; j < dof; ++j) {
         const auto &l = limits[std::size_t(j)];
         q_ref[j] = std::clamp(q_ref[j] + qdot[j] * dt, q[j] - windup, q[j] + windup);
         q_ref[j] = std::clamp(q_ref[j], l.lower, l.upper);
         d->ctrl[pos_act[std::size_t(j)]] = q_ref[j];
         d->ctrl[vel_act[std::size_t(j)]] = qdot[j];
      }
      const auto p0 = Clock::now();
      bool       stable = true;
      for (int k = 0; k < substeps && stable; ++k) {
         const double now = t * dt + k * simulation.timestep;
         for (const int body : pushed)
            for (int a = 0; a < 3; ++a)
               d->xfrc_applied[6 * body + a] = 0.0;
         for (std::size_t i = 0; i < pushed.size(); ++i) {
            const auto &p = simulation.perturbations[i];
            if (now >= p.from - 1e-12 && now < p.from + p.duration - 1e-12)
               for (int a = 0; a < 3; ++a)
                  d->xfrc_applied[6 * pushed[i] + a] += p.force[std::size_t(a)];
         }
         mj_step(m, d);
         stable = state_finite(m, d) && warnings(d) == warnings_at_start;
         if (stable)
            record_contacts();
      }
      const double physics_step = std::chrono::duration<double>(Clock::now() - p0).count();
      physics_seconds += physics_step;
      physics_us.push_back(physics_step * 1e6);
      if (!stable) {
         // Stopped: zero command, the state is MuJoCo's no longer.
         for (int a = 0; a < m->nu; ++a)
            d->ctrl[a] = 0.0;
         unstable_message = fmt::format(
             "step {}: the simulation became unstable (NaN, Inf or a huge value in MuJoCo's "
             "state); stopped with a zero command",
             t);
         traj.status.fault = exec::Fault::non_finite_state;
         traj.status.step = t;
         traj.message = unstable_message;
         out.unstable = true;
         break;
      }
      record_pose(t + 1);
      std::copy(d->qpos, d->qpos + m->nq, out.states[std::size_t(t) + 1].begin());
      for (int j = 0; j < dof; ++j)
         q[j] = d->qpos[qpos_adr[std::size_t(j)]];
      traj.q.row(t + 1) = q.transpose();
      map.update(q);
      traj.values.row(t + 1) = map.values().transpose();
   }
   traj.completed = t;
   out.states.resize(std::size_t(t) + 1);
   traj.status.message = traj.message.c_str();
   for (const auto &e : controller.exclusions())
      traj.exclusions.push_back(e);
   const int completed = t;
   traj.phase.conservativeResize(completed);
   traj.time.conservativeResize(completed);
   traj.q.conservativeResize(completed + 1, dof);
   traj.qdot.conservativeResize(completed, dof);
   traj.values.conservativeResize(completed + 1, traj.values.cols());
   traj.skill_weights.conservativeResize(completed, n_skills);
   out.run = task::finish_run(*task_ptr, std::move(traj), map, weight_model.get());
   if (!weight_model)
      out.run.mode = "manual";
   out.run.trajectory.status.message = out.run.trajectory.message.c_str();

   // objects.csv: time, then per free body x, y, z, qw, qx, qy, qz, and its contacts during the
   // step (touching the robot, a fixture).
   std::ostringstream csv;
   csv << "step,time";
   for (const auto &b : tracked)
      for (const char *c :
           {"x", "y", "z", "qw", "qx", "qy", "qz", "robot_contact", "fixture_contact"})
         csv << ',' << b.name << '.' << c;
   csv << '\n';
   for (int r = 0; r <= completed; ++r) {
      csv << r << ',' << csv_number(r * dt);
      for (std::size_t k = 0; k < nt; ++k) {
         for (int i = 0; i < 7; ++i)
            csv << ',' << csv_number(poses(r, long(7 * k) + i));
         bool rob = false, fix = false;
         if (r > 0)
            for (int s = (r - 1) * substeps; s < r * substeps && s < int(touching_robot[k].size());
                 ++s) {
               rob = rob || touching_robot[k][std::size_t(s)];
               fix = fix || touching_fixture[k][std::size_t(s)];
            }
         csv << ',' << int(rob) << ',' << int(fix);
      }
      csv << '\n';
   }
   out.objects_csv = csv.str();

   // The simulation checks.
   const double h = simulation.timestep;
   // The column block of a scene body in `poses` (nt when it is not tracked).
   const auto tracked_index = [&](int scene) {
      std::size_t k = 0;
      while (k < nt && tracked[k].scene != scene)
         ++k;
      return k;
   };
   for (const auto &c : simulation.checks) {
      task::CheckOutcome o;
      o.name = c.name;
      const std::size_t k = tracked_index(c.body);
      const auto        position = [&](int row, int i) { return poses(row, long(7 * k) + i); };
      switch (c.type) {
      case task::SimulationCheckType::object_at_end: {
         double s = 0.0;
         for (int i = 0; i < 3; ++i)
            s += std::pow(position(completed, i) - c.point[std::size_t(i)], 2);
         o.value = std::sqrt(s);
         o.bound = c.radius;
         o.pass = o.value <= c.radius;
         break;
      }
      case task::SimulationCheckType::object_lifted: {
         double lowest = INFINITY;
         for (int r = 0; r <= completed; ++r)
            if (r * dt >= c.from - 1e-9 && r * dt <= c.to + 1e-9)
               lowest = std::min(lowest, position(r, up) - position(0, up));
         o.value = std::isfinite(lowest) ? lowest : NAN;
         o.min_bound = c.height;
         o.pass = std::isfinite(lowest) && lowest >= c.height;
         break;
      }
      case task::SimulationCheckType::object_never_dropped: {
         const double longest = longest_free_stretch(touching_any[k], c.from, c.to, h);
         o.value = longest;
         o.bound = c.max_fall;
         o.pass = longest <= c.max_fall;
         break;
      }
      case task::SimulationCheckType::object_contact_force: {
         o.value = max_force[k];
         o.bound = c.max_force;
         o.pass = max_force[k] <= c.max_force;
         break;
      }
      case task::SimulationCheckType::object_off_fixtures: {
         // The longest stretch of the window the object spent touching no fixture (carried,
         // not dragged along a table).
         const double longest = longest_free_stretch(touching_fixture[k], c.from, c.to, h);
         o.value = longest;
         o.min_bound = c.min_seconds;
         o.pass = longest >= c.min_seconds - 1e-9;
         break;
      }
      case task::SimulationCheckType::objects_in_region: {
         // The fraction of the listed bodies whose centre ends inside the box [lower, upper].
         int inside = 0;
         for (const int body : c.bodies) {
            const std::size_t b = tracked_index(body);
            bool              in = b < nt;
            for (int i = 0; i < 3 && in; ++i) {
               const double x = poses(completed, long(7 * b) + i);
               in = x >= c.lower[std::size_t(i)] && x <= c.upper[std::size_t(i)];
            }
            inside += in ? 1 : 0;
         }
         o.value = double(inside) / double(c.bodies.size());
         o.min_bound = c.min_fraction;
         o.pass = o.value >= c.min_fraction - 1e-12;
         break;
      }
      }
      if (out.unstable || completed < steps)
         o.pass = false; // a run that stopped has no outcome to trust
      out.checks.push_back(o);
   }

   // The simulation's own measures.
   const double sim_seconds = completed * dt;
   auto        &j = out.measures;
   j["engine"] = fmt::format("MuJoCo {}", mj_versionString());
   j["timestep"] = h;
   j["substeps"] = substeps;
   j["simulated_seconds"] = sim_seconds;
   j["control_seconds"] = control_seconds;
   j["physics_seconds"] = physics_seconds;
   j["real_time_factor"] =
       (control_seconds + physics_seconds) > 0.0
           ? nlohmann::ordered_json(sim_seconds / (control_seconds + physics_seconds))
           : nlohmann::ordered_json();
   const auto quantile = [](std::vector<double> v, double p) {
      if (v.empty())
         return nlohmann::ordered_json();
      const auto at = v.begin() + long(p * double(v.size() - 1));
      std::nth_element(v.begin(), at, v.end());
      return nlohmann::ordered_json(*at);
   };
   j["control_step_us_median"] = quantile(control_us, 0.5);
   j["control_step_us_p99"] = quantile(control_us, 0.99);
   j["physics_per_control_step_us_median"] = quantile(physics_us, 0.5);
   j["physics_per_control_step_us_p99"] = quantile(physics_us, 0.99);
   j["unstable"] = out.unstable;
   nlohmann::ordered_json objects = nlohmann::ordered_json::object();
   for (std::size_t k = 0; k < nt; ++k) {
      double held = 0.0, highest = -INFINITY;
      for (std::size_t s = 0; s < touching_robot[k].size(); ++s)
         if (touching_robot[k][s] && !touching_fixture[k][s])
            held += h;
      for (int r = 0; r <= completed; ++r)
         highest = std::max(highest, poses(r, long(7 * k) + up) - poses(0, long(7 * k) + up));
      objects[tracked[k].name] = {
          {"initial_position",
           {poses(0, long(7 * k)), poses(0, long(7 * k) + 1), poses(0, long(7 * k) + 2)}},
          {"final_position",
           {poses(completed, long(7 * k)), poses(completed, long(7 * k) + 1),
            poses(completed, long(7 * k) + 2)}},
          {"final_quaternion",
           {poses(completed, long(7 * k) + 3), poses(completed, long(7 * k) + 4),
            poses(completed, long(7 * k) + 5), poses(completed, long(7 * k) + 6)}},
          {"held_seconds", held},
          {"max_height_gain", highest},
          {"max_contact_normal_force", max_force[k]}};
   }
   j["objects"] = objects;
   return out;
}

nlohmann::ordered_json simulation_metrics(const task::Task &task, const SimulationOutcome &out) {
   auto metrics = task::metrics_json(task, out.run);
   for (const auto &c : out.checks) {
      metrics["checks"][c.name] = {
          {"value",
           std::isfinite(c.value) ? nlohmann::ordered_json(c.value) : nlohmann::ordered_json()},
          {"bound", c.bound ? nlohmann::ordered_json(*c.bound) : nlohmann::ordered_json()},
          {"pass", c.pass}};
      if (c.min_bound)
         metrics["checks"][c.name]["min"] = *c.min_bound;
   }
   metrics["simulation"] = out.measures;
   auto frames = nlohmann::ordered_json::array();
   for (const auto &f : out.frames)
      frames.push_back({{"file", f.file},
                        {"at", f.at},
                        {"requested", f.requested},
                        {"step", f.step},
                        {"time", f.time},
                        {"phase", f.phase}});
   metrics["simulation"]["frames"] = frames;
   metrics["simulation"]["frames_skipped"] = out.frames_skipped.empty()
                                                 ? nlohmann::ordered_json()
                                                 : nlohmann::ordered_json(out.frames_skipped);
   return metrics;
}

void write_simulation(const std::string       &dir,
                      const task::Task        &task,
                      const SimulationOutcome &out) {
   const auto metrics = simulation_metrics(task, out);
   try {
      files::OutputFolder folder(dir, simulation_folder_files);
      folder.write("trajectory.csv", task::trajectory_csv(task, out.run));
      folder.write("metrics.json", metrics.dump(1) + "\n");
      folder.write("objects.csv", out.objects_csv);
      folder.write("model.xml", out.mjcf);
      for (const auto &f : out.frames)
         folder.write(f.file, f.png);
      folder.commit();
   } catch (const files::FileError &e) {
      throw task::InputError(e.what());
   }
}

int exit_code(const SimulationOutcome &out) {
   const auto &status = out.run.trajectory.status;
   if (!status.ok()) {
      switch (status.fault) {
      case exec::Fault::skill_error:
      case exec::Fault::skill_non_finite:
      case exec::Fault::skill_overrun:
      case exec::Fault::no_skill_left:
         return 3;
      default:
         return 1;
      }
   }
   if (!out.run.trajectory.exclusions.empty())
      return 3;
   bool pass = true;
   for (const auto &c : out.run.checks)
      pass = pass && c.pass;
   for (const auto &c : out.checks)
      pass = pass && c.pass;
   return pass ? 0 : 1;
}

} // namespace segue::sim
