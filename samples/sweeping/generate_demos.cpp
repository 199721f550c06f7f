// Demonstrations of the bimanual sweeping task (docs/method.md §5C) on the Atlas v3 upper body.
//
// The paper's human data (KIT motion database) is not public, so two scripted "subjects" perform
// the task: each arm goes through four segments (left: approach, hold, place, retreat; right:
// approach, sweep, place, retreat). Every segment is a joint-space motion from one keyframe to the
// next with a minimum-jerk time profile and a via-point bump; the keyframes are hand positions in
// the utorso frame turned into joint angles by a damped least-squares IK, and every sample's hand
// position and orientation come from the robot's forward kinematics, so every demonstration is
// reachable and within the joint limits (checked). Subject 2 differs from subject 1 in the timing
// of its transitions, a faster sweep and other via-point amplitudes. Each demonstration adds its
// own seeded jitter (transition times, keyframes, via amplitudes) and a smooth joint-space noise.
//
// Output (README.md of this folder): data/subject<1|2>_<arm>_<i>.csv and data/transitions.json.
// Usage: generate_demos URDF OUT_DIR [--seed N]. Deterministic: same seed, same bytes.
#include <segue/robot/description.hpp>
#include <segue/robot/model.hpp>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int    rows = 400; // = the manifests' execution steps: s_r = r / (rows - 1)
constexpr double dt = 0.01;  // [s], t = r * dt, so the task lasts T = 3.99 s
constexpr int    segments = 4;
constexpr int    arm_dof = 6;

using Vec3 = Eigen::Vector3d;
using Joints = Eigen::Matrix<double, arm_dof, 1>;

// Uniform numbers from mt19937_64's raw output (the standard fixes it; the distributions are
// implementation-defined, so we convert ourselves).
class Random {
 public:
   explicit Random(std::uint64_t seed) : engine_(seed) {}
   double uniform(double lo, double hi) {
      return lo + (hi - lo) * double(engine_() >> 11) * 0x1.0p-53;
   }

 private:
   std::mt19937_64 engine_;
};

// One subject's way of doing the task, for one arm.
struct Style {
   std::array<double, segments - 1> transitions; // phases where a segment ends and the next begins
   std::array<double, segments>     via_gain;    // scale of each segment's via-point bump
   std::array<Vec3, segments>       via_offset;  // the bump at mid-segment, before scaling [m]
   std::array<Vec3, segments + 1>   keyframes;   // hand positions: rest, then each segment's end
};

struct Arm {
   std::string                name;     // "left" / "right"
   std::array<std::string, 4> skills;   // the segments' skill names
   int                        q_offset; // the arm's first joint in the two-chain model
   Joints                     posture;  // IK preference (elbow bent, hand in front)
};

struct Kinematics {
   std::shared_ptr<segue::robot::RobotModel>      model;
   std::unique_ptr<segue::robot::KinematicsCache> cache;
   int                                            left_hand, right_hand;

   int hand(const Arm &arm) const { return arm.name == "left" ? left_hand : right_hand; }

   void forward(const Arm &arm, const Joints &qa, Vec3 &p, Eigen::Vector4d &quat) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dof());
      q.segment(arm.q_offset, arm_dof) = qa;
      model->forward(q, *cache);
      Eigen::VectorXd pos(3), ori(4);
      model->frame_position(*cache, hand(arm), pos);
      model->frame_orientation(*cache, hand(arm), ori);
      p = pos;
      quat = ori;
   }

   // Damped least squares on the position, inside the joint limits; the first iterations also pull
   // toward `posture` (which picks the arm configuration), the last ones converge on the target.
   Joints inverse(const Arm &arm, const Vec3 &target, const Joints &posture) {
      Joints          qa = posture;
      const auto     &limits = model->limits();
      Eigen::MatrixXd J(3, model->dof());
      Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dof());
      for (int iteration = 0; iteration < 2000; ++iteration) {
         q.segment(arm.q_offset, arm_dof) = qa;
         model->forward(q, *cache);
         Eigen::VectorXd p(3);
         model->frame_position(*cache, hand(arm), p);
         model->position_jacobian(*cache, hand(arm), J);
         const Eigen::Matrix<double, 3, arm_dof> Ja = J.middleCols(arm.q_offset, arm_dof);
         const Vec3                              e = target - p;
         const double                            mu = 1e-3;
         const Joints                            step =
             (Ja.transpose() * Ja + mu * Joints::Ones().asDiagonal().toDenseMatrix())
                 .ldlt()
                 .solve(Ja.transpose() * e + (iteration < 300 ? mu : 0.0) * (posture - qa));
         qa += 0.5 * step;
         for (int j = 0; j < arm_dof; ++j) {
            const auto &l = limits[std::size_t(arm.q_offset + j)];
            qa[j] = std::clamp(qa[j], l.lower + 0.05, l.upper - 0.05);
         }
         if (e.norm() < 1e-7 && step.norm() < 1e-9)
            break;
      }
      Vec3            p;
      Eigen::Vector4d quat;
      forward(arm, qa, p, quat);
      if ((p - target).norm() > 1e-4)
         throw std::runtime_error(fmt::format("{} arm: keyframe ({:.3f}, {:.3f}, {:.3f}) not "
                                              "reachable (IK stops {:.4f} m away)",
                                              arm.name, target.x(), target.y(), target.z(),
                                              (p - target).norm()));
      return qa;
   }
};

double minimum_jerk(double u) {
   u = std::clamp(u, 0.0, 1.0);
   return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// One demonstration: joint angles at every row, and where the segments switch.
struct Demonstration {
   std::vector<Joints>              q;
   std::array<double, segments + 1> boundaries; // 0, the three transitions, 1
};

Demonstration
demonstrate(Kinematics &kin, const Arm &arm, const Style &nominal, Random &random, bool jitter) {
   Style style = nominal;
   if (jitter) {
      for (double &b : style.transitions)
         b += random.uniform(-0.008, 0.008);
      for (double &g : style.via_gain)
         g *= random.uniform(0.9, 1.1);
      for (int k = 1; k <= segments; ++k)
         if (k < segments) // everyone starts and ends at rest
            for (int i = 0; i < 3; ++i)
               style.keyframes[std::size_t(k)][i] += random.uniform(-0.01, 0.01);
   }
   // Keyframes and mid-segment via-points in joint space, each IK started from the previous one.
   std::array<Joints, segments + 1> key;
   std::array<Joints, segments>     via;
   key[0] = kin.inverse(arm, style.keyframes[0], arm.posture);
   for (int k = 0; k < segments; ++k) {
      const Vec3 mid =
          0.5 * (style.keyframes[std::size_t(k)] + style.keyframes[std::size_t(k + 1)]) +
          style.via_gain[std::size_t(k)] * style.via_offset[std::size_t(k)];
      via[std::size_t(k)] = kin.inverse(arm, mid, key[std::size_t(k)]);
      key[std::size_t(k + 1)] =
          kin.inverse(arm, style.keyframes[std::size_t(k + 1)], via[std::size_t(k)]);
   }
   // Smooth joint noise (three sines per joint), zero at rest at the start.
   std::array<std::array<double, 3>, arm_dof> phase{}, amplitude{};
   if (jitter)
      for (int j = 0; j < arm_dof; ++j)
         for (int h = 0; h < 3; ++h) {
            phase[std::size_t(j)][std::size_t(h)] = random.uniform(0.0, 2.0 * std::numbers::pi);
            amplitude[std::size_t(j)][std::size_t(h)] = random.uniform(-0.004, 0.004);
         }

   Demonstration demo;
   demo.boundaries = {0.0, style.transitions[0], style.transitions[1], style.transitions[2], 1.0};
   const auto &limits = kin.model->limits();
   for (int r = 0; r < rows; ++r) {
      const double s = double(r) / double(rows - 1);
      int          k = 0;
      while (k + 1 < segments && s >= demo.boundaries[std::size_t(k + 1)])
         ++k;
      const double u = (s - demo.boundaries[std::size_t(k)]) /
                       (demo.boundaries[std::size_t(k + 1)] - demo.boundaries[std::size_t(k)]);
      const double m = minimum_jerk(u);
      // Through the via configuration at m = 1/2: a straight joint-space line plus a sine bump.
      const Joints line = (1.0 - m) * key[std::size_t(k)] + m * key[std::size_t(k + 1)];
      const Joints bump =
          via[std::size_t(k)] - 0.5 * (key[std::size_t(k)] + key[std::size_t(k + 1)]);
      Joints       q = line + std::sin(std::numbers::pi * m) * bump;
      const double window = std::sin(0.5 * std::numbers::pi * std::min(1.0, 4.0 * s));
      for (int j = 0; j < arm_dof; ++j)
         for (int h = 0; h < 3; ++h)
            q[j] += window * amplitude[std::size_t(j)][std::size_t(h)] *
                    std::sin(2.0 * std::numbers::pi * (h + 1) * s +
                             phase[std::size_t(j)][std::size_t(h)]);
      for (int j = 0; j < arm_dof; ++j) {
         const auto &l = limits[std::size_t(arm.q_offset + j)];
         if (q[j] < l.lower || q[j] > l.upper)
            throw std::runtime_error(
                fmt::format("{} arm: joint {} leaves its limits at row {}", arm.name,
                            kin.model->joint_names()[std::size_t(arm.q_offset + j)], r));
      }
      demo.q.push_back(q);
   }
   return demo;
}

// The demonstration's hand pose at phase s (linear interpolation of q between rows).
void pose_at(Kinematics          &kin,
             const Arm           &arm,
             const Demonstration &demo,
             double               s,
             Vec3                &p,
             Eigen::Vector4d     &quat) {
   const double x = std::clamp(s, 0.0, 1.0) * double(rows - 1);
   const int    r = std::min(rows - 2, int(std::floor(x)));
   const double a = x - double(r);
   kin.forward(arm, (1.0 - a) * demo.q[std::size_t(r)] + a * demo.q[std::size_t(r + 1)], p, quat);
}

std::string number(double v) {
   return fmt::format("{:.7f}", v == 0.0 ? 0.0 : v);
}

void write_csv(Kinematics                  &kin,
               const Arm                   &arm,
               const Demonstration         &demo,
               bool                         skill_views,
               const std::filesystem::path &file) {
   std::string text = "t,s,x,y,z,qw,qx,qy,qz";
   for (int j = 0; j < arm_dof; ++j)
      text += fmt::format(",q_{}", kin.model->joint_names()[std::size_t(arm.q_offset + j)]);
   if (skill_views)
      for (const auto &skill : arm.skills)
         for (const char *c : {"x", "y", "z", "qw", "qx", "qy", "qz"})
            text += fmt::format(",{}_{}", skill, c);
   text += "\n";
   for (int r = 0; r < rows; ++r) {
      const double    s = double(r) / double(rows - 1);
      Vec3            p;
      Eigen::Vector4d quat;
      kin.forward(arm, demo.q[std::size_t(r)], p, quat);
      text += fmt::format("{},{}", number(double(r) * dt), number(s));
      for (int i = 0; i < 3; ++i)
         text += fmt::format(",{}", number(p[i]));
      for (int i = 0; i < 4; ++i)
         text += fmt::format(",{}", number(quat[i]));
      for (int j = 0; j < arm_dof; ++j)
         text += fmt::format(",{}", number(demo.q[std::size_t(r)][j]));
      // Skill k's view of the whole task: its own segment, its start held before, its goal after.
      if (skill_views)
         for (int k = 0; k < segments; ++k) {
            pose_at(
                kin, arm, demo,
                std::clamp(s, demo.boundaries[std::size_t(k)], demo.boundaries[std::size_t(k + 1)]),
                p, quat);
            for (int i = 0; i < 3; ++i)
               text += fmt::format(",{}", number(p[i]));
            for (int i = 0; i < 4; ++i)
               text += fmt::format(",{}", number(quat[i]));
         }
      text += "\n";
   }
   std::ofstream out(file, std::ios::binary);
   out << text;
   if (!out)
      throw std::runtime_error("cannot write " + file.string());
}

} // namespace

int main(int argc, char **argv) {
   if (argc < 3) {
      std::fprintf(stderr, "usage: generate_demos URDF OUT_DIR [--seed N]\n");
      return 2;
   }
   std::uint64_t seed = 8;
   for (int i = 3; i + 1 < argc; i += 2)
      if (std::string(argv[i]) == "--seed")
         seed = std::stoull(argv[i + 1]);
   try {
      const std::filesystem::path urdf = std::filesystem::absolute(argv[1]), out = argv[2];
      std::filesystem::create_directories(out);
      Kinematics kin;
      kin.model = segue::robot::parse_robot(
          nlohmann::json{{"type", "urdf"},
                         {"file", urdf.string()},
                         {"base", "utorso"},
                         {"chains", {{{"tip", "l_hand"}}, {{"tip", "r_hand"}}}}});
      kin.cache = kin.model->make_cache();
      kin.left_hand = kin.model->frame_index("l_hand");
      kin.right_hand = kin.model->frame_index("r_hand");

      Joints left_posture, right_posture;
      left_posture << 0.0, -1.0, 1.5, 1.2, 1.5, 0.0;
      right_posture << 0.0, 1.0, 1.5, -1.2, 1.5, 0.0;
      const Arm left{"left", {"approach", "hold", "place", "retreat"}, 0, left_posture};
      const Arm right{"right", {"approach", "sweep", "place", "retreat"}, 6, right_posture};

      // Hand positions [m] in the utorso frame (x forward, y left, z up): rest beside the body; the
      // dustpan (left) and the brush (right) on a surface in front; the sweep brushes towards the
      // dustpan; both tools are put down to the side before the hands go back to rest.
      const Vec3 left_rest(0.20, 0.36, -0.20), right_rest(0.20, -0.36, -0.20);
      Style      left1{{0.22, 0.66, 0.84},
                  {1.0, 1.0, 1.0, 1.0},
                  {Vec3(0.0, 0.05, 0.08), Vec3(0.02, 0.0, -0.03), Vec3(-0.02, 0.0, 0.08),
                        Vec3(-0.04, 0.04, 0.0)},
                  {left_rest, Vec3(0.36, 0.14, -0.04), Vec3(0.38, 0.11, -0.02),
                        Vec3(0.32, 0.32, 0.0), left_rest}};
      Style      right1{{0.25, 0.60, 0.80},
                   {1.0, 1.0, 1.0, 1.0},
                   {Vec3(0.0, -0.05, 0.08), Vec3(0.03, 0.0, -0.03), Vec3(-0.02, 0.0, 0.08),
                         Vec3(-0.04, -0.04, 0.0)},
                   {right_rest, Vec3(0.36, -0.30, -0.02), Vec3(0.38, -0.02, -0.02),
                         Vec3(0.32, -0.34, 0.0), right_rest}};
      // Subject 2: an earlier reach, a faster sweep with a deeper stroke, a slower place, other
      // via-point amplitudes; the left hand holds until shortly after the sweep, as for subject 1.
      Style left2 = left1, right2 = right1;
      left2.transitions = {0.17, 0.55, 0.86};
      left2.via_gain = {1.6, 2.0, 0.5, 1.5};
      right2.transitions = {0.20, 0.47, 0.76};
      right2.via_gain = {0.5, 1.8, 1.5, 0.6};

      Random         random(seed);
      nlohmann::json transitions;
      transitions["definition"] =
          "phase s (t = s * T, T = 3.99 s) at which the demonstrated motion ends one segment and "
          "starts the next: the hand passes the segment's end keyframe there, at rest "
          "(minimum-jerk "
          "segments), before the smooth joint noise";
      transitions["seed"] = seed;
      for (int subject = 1; subject <= 2; ++subject)
         for (const Arm *arm : {&left, &right}) {
            const Style          &style = arm->name == "left" ? (subject == 1 ? left1 : left2)
                                                              : (subject == 1 ? right1 : right2);
            nlohmann::json        per_demo = nlohmann::json::array();
            std::array<double, 3> mean{};
            for (int i = 1; i <= 3; ++i) {
               const Demonstration demo = demonstrate(kin, *arm, style, random, true);
               write_csv(kin, *arm, demo, subject == 1,
                         out / fmt::format("subject{}_{}_{}.csv", subject, arm->name, i));
               std::vector<double> b;
               for (int k = 1; k < segments; ++k) {
                  const double v = std::round(demo.boundaries[std::size_t(k)] * 1e6) / 1e6;
                  b.push_back(v);
                  mean[std::size_t(k - 1)] += demo.boundaries[std::size_t(k)] / 3.0;
               }
               per_demo.push_back(b);
            }
            const std::string key = fmt::format("subject{}", subject);
            transitions[key][arm->name]["skills"] = arm->skills;
            transitions[key][arm->name]["demonstrations"] = per_demo;
            transitions[key][arm->name]["mean"] = {std::round(mean[0] * 1e6) / 1e6,
                                                   std::round(mean[1] * 1e6) / 1e6,
                                                   std::round(mean[2] * 1e6) / 1e6};
         }
      std::ofstream(out / "transitions.json", std::ios::binary) << transitions.dump(2) << "\n";
   } catch (const std::exception &e) {
      std::fprintf(stderr, "generate_demos: error: %s\n", e.what());
      return 1;
   }
   return 0;
}
