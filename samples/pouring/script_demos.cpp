// The pouring demonstrations as an operator scripts them (README.md of this folder): Cartesian
// keyframes of the hand, interpolated in Cartesian space and turned into joint angles by the SDK's
// inverse kinematics (segue/robot/inverse_kinematics.hpp), sample by sample, each solve warm
// started from the previous sample. The skills of the task play no part, so they cannot reproduce
// the demonstrations exactly.
//
// The script (scripts/demo_K.json, written by make_setups.py) has three tracks:
//   "position"    [{"t", "value": [x, y, z], "stop": bool}, ...]  the tool position: a quintic
//                 Hermite through the keyframes, at rest (zero velocity and acceleration) at a stop
//                 and at the ends, Catmull–Rom velocity and zero acceleration at a via keyframe;
//   "orientation" [{"t", "value": [w, x, y, z]}, ...]  the tool orientation: from keyframe to
//                 keyframe along the geodesic with a minimum-jerk time profile;
//   "joints"      {"names": [...], "keys": [{"t", "value": [...]}, ...]}  joints set directly (the
//                 hand), minimum jerk from key to key;
// plus "frame" (the tool frame), "dt", "steps" (rows: t = r·dt, r = 0 … steps − 1) and "q0" (the
// configuration the first IK starts from: the task's execution q0). Every sample's position and
// orientation written are the forward kinematics of the solved joints; the program fails (exit 1,
// naming the sample) when an IK solve does not converge, a joint leaves its limits or moves faster
// than its velocity limit.
//
// Usage: script_demos ROBOT_JSON SCRIPT_JSON OUT_CSV. Deterministic: same inputs, same bytes.
#include <segue/geometry/manifold.hpp>
#include <segue/robot/description.hpp>
#include <segue/robot/inverse_kinematics.hpp>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// Bad input (exit 2), as opposed to a script the robot cannot follow (exit 1).
struct InputError : std::runtime_error {
   using std::runtime_error::runtime_error;
};

using segue::robot::IkGoal;
using segue::robot::InverseKinematics;
using segue::robot::RobotModel;

struct Key {
   double          t = 0.0;
   Eigen::VectorXd value;
   bool            stop = true;
};

double minimum_jerk(double u) {
   u = std::clamp(u, 0.0, 1.0);
   return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

std::vector<Key> read_keys(const nlohmann::json &keys, int dim, const std::string &where) {
   std::vector<Key> out;
   for (std::size_t k = 0; k < keys.size(); ++k) {
      const auto &j = keys[k];
      Key         key;
      key.t = j.at("t").get<double>();
      const auto v = j.at("value").get<std::vector<double>>();
      if (int(v.size()) != dim)
         throw InputError(fmt::format("{}/{}/value: expected {} numbers", where, k, dim));
      key.value = Eigen::Map<const Eigen::VectorXd>(v.data(), dim);
      key.stop = j.value("stop", true);
      if (k > 0 && !(key.t > out.back().t))
         throw InputError(fmt::format("{}/{}/t: the times must increase", where, k));
      out.push_back(std::move(key));
   }
   if (out.empty())
      throw InputError(where + ": no keyframe");
   return out;
}

// The segment of `keys` holding t (clamped to the first and last keyframes) and where in it t is.
std::size_t segment(const std::vector<Key> &keys, double t, double &u) {
   if (keys.size() == 1 || t <= keys.front().t) {
      u = 0.0;
      return 0;
   }
   for (std::size_t k = 0; k + 1 < keys.size(); ++k)
      if (t < keys[k + 1].t) {
         u = (t - keys[k].t) / (keys[k + 1].t - keys[k].t);
         return k;
      }
   u = 1.0;
   return keys.size() - 2;
}

// The tool position track: quintic Hermite pieces, zero acceleration at every keyframe.
class PositionTrack {
 public:
   explicit PositionTrack(std::vector<Key> keys) : keys_(std::move(keys)) {
      const std::size_t n = keys_.size();
      velocity_.assign(n, Eigen::VectorXd::Zero(keys_.front().value.size()));
      for (std::size_t k = 1; k + 1 < n; ++k)
         if (!keys_[k].stop)
            velocity_[k] =
                (keys_[k + 1].value - keys_[k - 1].value) / (keys_[k + 1].t - keys_[k - 1].t);
   }
   Eigen::VectorXd at(double t) const {
      double            u = 0.0;
      const std::size_t k = segment(keys_, t, u);
      if (keys_.size() == 1)
         return keys_[0].value;
      const double T = keys_[k + 1].t - keys_[k].t;
      const double u3 = u * u * u, u4 = u3 * u, u5 = u4 * u;
      const double h0 = 1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5;
      const double h1 = u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5;
      const double h3 = 10.0 * u3 - 15.0 * u4 + 6.0 * u5;
      const double h4 = -4.0 * u3 + 7.0 * u4 - 3.0 * u5;
      return h0 * keys_[k].value + h1 * T * velocity_[k] + h3 * keys_[k + 1].value +
             h4 * T * velocity_[k + 1];
   }

 private:
   std::vector<Key>             keys_;
   std::vector<Eigen::VectorXd> velocity_;
};

// Minimum jerk between keyframes; along the geodesic for a unit quaternion.
Eigen::VectorXd interpolate(const std::vector<Key> &keys, double t, bool quaternion) {
   double            u = 0.0;
   const std::size_t k = segment(keys, t, u);
   if (keys.size() == 1)
      return keys[0].value;
   const double m = minimum_jerk(u);
   if (!quaternion)
      return (1.0 - m) * keys[k].value + m * keys[k + 1].value;
   Eigen::VectorXd v(3), out(4);
   segue::log_map(segue::Geometry::unit_quaternion, keys[k].value, keys[k + 1].value, v);
   segue::exp_map(segue::Geometry::unit_quaternion, keys[k].value, m * v, out);
   return out;
}

int run(int argc, char **argv) {
   if (argc != 4) {
      std::fprintf(stderr, "usage: script_demos ROBOT_JSON SCRIPT_JSON OUT_CSV\n");
      return 2;
   }
   const std::filesystem::path robot_file = argv[1], script_file = argv[2], out_file = argv[3];
   const auto                  read_json = [](const std::filesystem::path &file) {
      std::ifstream in(file);
      if (!in)
         throw InputError(fmt::format("{}: cannot read", file.string()));
      return nlohmann::json::parse(in);
   };
   const std::shared_ptr<const RobotModel> model =
       segue::robot::parse_robot(read_json(robot_file), "", robot_file.parent_path());
   const nlohmann::json script = read_json(script_file);

   const std::string frame_name = script.at("frame").get<std::string>();
   const int         frame = model->frame_index(frame_name);
   if (frame < 0 || model->workspace_dim() != 3)
      throw InputError(fmt::format("{}/frame: '{}' is not a frame of a spatial robot",
                                   script_file.string(), frame_name));
   const double dt = script.at("dt").get<double>();
   const int    steps = script.at("steps").get<int>();
   const auto   q0v = script.at("q0").get<std::vector<double>>();
   if (int(q0v.size()) != model->dof() || steps < 2 || !(dt > 0.0))
      throw InputError(fmt::format("{}: q0 must have {} values, steps ≥ 2, dt > 0",
                                   script_file.string(), model->dof()));
   const PositionTrack position(
       read_keys(script.at("position"), 3, script_file.string() + ": /position"));
   const std::vector<Key> orientation =
       read_keys(script.at("orientation"), 4, script_file.string() + ": /orientation");
   const auto joint_names = script.at("joints").at("names").get<std::vector<std::string>>();
   const std::vector<Key> joint_keys =
       read_keys(script.at("joints").at("keys"), int(joint_names.size()),
                 script_file.string() + ": /joints/keys");
   std::vector<int> set_directly;
   for (const auto &name : joint_names) {
      const int j = model->joint_index(name);
      if (j < 0)
         throw InputError(fmt::format("{}/joints/names: '{}' is not a joint of the robot",
                                      script_file.string(), name));
      set_directly.push_back(j);
   }
   segue::robot::IkOptions options; // the arm: every joint the script does not set
   for (int j = 0; j < model->dof(); ++j)
      if (std::find(set_directly.begin(), set_directly.end(), j) == set_directly.end())
         options.joints.push_back(j);
   // Redundancy resolved in the time metric: a joint's step is weighted by 1 / its velocity
   // limit², so the slow shoulder joints (0.75 rad/s) move least.
   for (const auto &l : model->limits())
      options.joint_weights.push_back(1.0 / (l.velocity * l.velocity));
   options.limit_avoidance = true; // and away from the joint limits (the wrist's ±1.6 rad)
   InverseKinematics ik(model, options);

   std::ostringstream csv;
   csv << "step,s";
   for (const auto &name : model->joint_names())
      csv << ",q_" << name;
   csv << ",qw,qx,qy,qz,x,y,z\n";
   Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q0v.data(), model->dof());
   Eigen::VectorXd previous = q, p(3), x(4);
   auto            cache = model->make_cache();
   int             worst_iterations = 0;
   double          worst_speed_ratio = 0.0;
   for (int r = 0; r < steps; ++r) {
      const double t = r * dt;
      for (std::size_t i = 0; i < set_directly.size(); ++i)
         q[set_directly[i]] = interpolate(joint_keys, t, false)[Eigen::Index(i)];
      Eigen::VectorXd target_orientation = interpolate(orientation, t, true);
      if (target_orientation[0] < 0.0) // the model reports w ≥ 0
         target_orientation = -target_orientation;
      const IkGoal goal{frame, position.at(t), target_orientation};
      const auto   result = ik.solve(goal, q);
      if (!result.converged)
         throw std::runtime_error(fmt::format(
             "sample {} (t = {:.2f} s): the IK did not converge ({}, {:.3g} m, {:.3g} rad)", r, t,
             to_string(result.status), result.position_error, result.orientation_error));
      q = result.q;
      worst_iterations = std::max(worst_iterations, result.iterations);
      for (int j = 0; j < model->dof(); ++j) {
         const auto &l = model->limits()[std::size_t(j)];
         if (q[j] < l.lower || q[j] > l.upper)
            throw std::runtime_error(fmt::format("sample {}: joint '{}' = {} outside [{}, {}]", r,
                                                 model->joint_names()[std::size_t(j)], q[j],
                                                 l.lower, l.upper));
         if (r > 0) {
            const double ratio = std::abs(q[j] - previous[j]) / dt / l.velocity;
            worst_speed_ratio = std::max(worst_speed_ratio, ratio);
            if (ratio > 1.0)
               throw std::runtime_error(fmt::format(
                   "sample {} (t = {:.2f} s): joint '{}' moves at {:.3f}, limit {}", r, t,
                   model->joint_names()[std::size_t(j)], ratio * l.velocity, l.velocity));
         }
      }
      previous = q;
      model->forward(q, *cache);
      model->frame_position(*cache, frame, p);
      model->frame_orientation(*cache, frame, x);
      csv << r << ',' << fmt::format("{:.17g}", double(r) / double(steps - 1));
      for (int j = 0; j < model->dof(); ++j)
         csv << ',' << fmt::format("{:.17g}", q[j]);
      for (int i = 0; i < 4; ++i)
         csv << ',' << fmt::format("{:.17g}", x[i]);
      for (int i = 0; i < 3; ++i)
         csv << ',' << fmt::format("{:.17g}", p[i]);
      csv << '\n';
   }
   const std::filesystem::path tmp = out_file.string() + ".tmp";
   {
      std::ofstream out(tmp, std::ios::binary);
      out << csv.str();
      if (!out)
         throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
   }
   std::filesystem::rename(tmp, out_file);
   std::fprintf(stderr,
                "%s: %d samples, at most %d IK iterations a sample, joint speed ≤ %.0f %% "
                "of its limit\n",
                out_file.string().c_str(), steps, worst_iterations, 100.0 * worst_speed_ratio);
   return 0;
}

} // namespace

int main(int argc, char **argv) {
   try {
      return run(argc, argv);
   } catch (const InputError &e) {
      std::fprintf(stderr, "script_demos: %s\n", e.what());
      return 2;
   } catch (const nlohmann::json::exception &e) {
      std::fprintf(stderr, "script_demos: %s\n", e.what());
      return 2;
   } catch (const segue::robot::ModelError &e) {
      std::fprintf(stderr, "script_demos: %s: %s\n", argv[1], e.what());
      return 2;
   } catch (const std::exception &e) {
      std::fprintf(stderr, "script_demos: %s\n", e.what());
      return 1;
   }
}
