// Quality measures of the learned skills on the synthetic demonstration families
// (demo_shapes.hpp): shared by the tests (which assert the issue's targets) and the report
// (which prints docs/skills.md's tables).
#pragma once

#include "demo_shapes.hpp"

#include <segue/host/fit.hpp>
#include <segue/host/plugin_registry.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace segue::skills_test {

inline host::PluginRegistry &registry() {
   static host::PluginRegistry r = [] {
      host::DiscoverOptions o;
      o.paths = {SEGUE_BUILD_PLUGIN_DIR};
      o.use_env = o.use_install_dir = o.use_build_dir = false;
      return host::PluginRegistry::discover(o);
   }();
   return r;
}

inline std::vector<host::Demonstration> to_host(const std::vector<Demo> &demos) {
   std::vector<host::Demonstration> out;
   for (const auto &d : demos)
      out.push_back({d.time, d.values});
   return out;
}

// Bounding-box diagonal of every sample.
inline double workspace_size(const std::vector<Demo> &demos) {
   const std::size_t   dim = demos[0].dim;
   std::vector<double> lo(dim, 1e300), hi(dim, -1e300);
   for (const auto &d : demos)
      for (std::size_t i = 0; i < d.size(); ++i)
         for (std::size_t k = 0; k < dim; ++k) {
            lo[k] = std::min(lo[k], d.at(i, k));
            hi[k] = std::max(hi[k], d.at(i, k));
         }
   double s = 0.0;
   for (std::size_t k = 0; k < dim; ++k)
      s += (hi[k] - lo[k]) * (hi[k] - lo[k]);
   return std::sqrt(s);
}

struct Fitted {
   std::unique_ptr<host::SkillInstance> skill;
   nlohmann::json                       config;
};

inline Fitted
fit_skill(const std::string &id, const std::string &config, const std::vector<Demo> &demos) {
   Fitted f;
   auto   skill = registry().create(id, config);
   f.config = nlohmann::json::parse(host::fit(*skill, to_host(demos)));
   f.skill = registry().create(id, f.config.dump());
   return f;
}

inline std::vector<double> eval(host::SkillInstance       &s,
                                const std::vector<double> &state,
                                double                     phase,
                                double                     t = 0.0,
                                double                     dt = 0.01) {
   std::vector<double> out(std::size_t(s.info().output_size()));
   if (s.evaluate(state.data(), int(state.size()), phase, t, dt, out.data(), int(out.size())) !=
       SEGUE_OK)
      throw std::runtime_error(std::string("evaluate failed: ") + s.last_error());
   return out;
}

// Euclidean DS rollout with RK4 (a new run: the skill is reset first); returns the path.
inline std::vector<std::vector<double>>
rollout(host::SkillInstance &s, std::vector<double> x, double horizon, double dt = 0.01) {
   if (s.reset() != SEGUE_OK)
      throw std::runtime_error(std::string("reset failed: ") + s.last_error());
   std::vector<std::vector<double>> path{x};
   const std::size_t                n = x.size();
   for (double t = 0.0; t < horizon; t += dt) {
      const auto add = [&](const std::vector<double> &a, const std::vector<double> &b, double h) {
         std::vector<double> r(n);
         for (std::size_t i = 0; i < n; ++i)
            r[i] = a[i] + h * b[i];
         return r;
      };
      const auto k1 = eval(s, x, 0.0), k2 = eval(s, add(x, k1, dt / 2), 0.0),
                 k3 = eval(s, add(x, k2, dt / 2), 0.0), k4 = eval(s, add(x, k3, dt), 0.0);
      for (std::size_t i = 0; i < n; ++i)
         x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      path.push_back(x);
   }
   return path;
}

inline double distance(const std::vector<double> &a, const double *b) {
   double s = 0.0;
   for (std::size_t i = 0; i < a.size(); ++i)
      s += (a[i] - b[i]) * (a[i] - b[i]);
   return std::sqrt(s);
}

struct DsReport {
   double workspace = 0, reproduction = 0, final_demo_starts = 0, final_random_starts = 0,
          lyapunov_max_rate = 0;
   int lyapunov_violations = 0, grid_points = 0;
};

// ds_lpv on one family: spatial reproduction error (mean over demo samples of the distance to
// the reproduced path, / workspace), final distances after 5 x the demo duration (/ workspace),
// and Vdot = 2 (x - x*)^T P xdot on a dense grid.
// `config`: extra fit keys merged over {"dim": d} (exploration from skills_report --ds-config).
inline DsReport measure_ds(const std::string    &shape,
                           const FamilyOptions  &o,
                           unsigned              seed = 7,
                           const nlohmann::json &config = nlohmann::json::object()) {
   const auto     demos = make_family(shape, o);
   const auto     dim = demos[0].dim;
   DsReport       r;
   nlohmann::json c = config;
   c["dim"] = dim;
   const Fitted f = fit_skill("segue.ds_lpv", c.dump(), demos);
   r.workspace = workspace_size(demos);
   const auto   attractor = f.config["model"]["attractor"].get<std::vector<double>>();
   const auto   P = f.config["model"]["P"].get<std::vector<double>>();
   const double T = o.duration * 1.2;
   double       sum = 0.0;
   std::size_t  count = 0;
   for (const auto &d : demos) {
      std::vector<double> x0(d.values.begin(), d.values.begin() + long(dim));
      const auto          path = rollout(*f.skill, x0, 5.0 * T);
      for (std::size_t i = 0; i < d.size(); ++i) {
         double best = 1e300;
         for (const auto &p : path)
            best = std::min(best, distance(p, &d.values[i * dim]));
         sum += best;
         ++count;
      }
      r.final_demo_starts =
          std::max(r.final_demo_starts, distance(path.back(), attractor.data()) / r.workspace);
   }
   r.reproduction = sum / double(count) / r.workspace;
   std::mt19937                           rng(seed);
   std::uniform_real_distribution<double> u(-0.75, 0.75);
   for (int n = 0; n < 20; ++n) {
      std::vector<double> x0(dim);
      for (std::size_t k = 0; k < dim; ++k)
         x0[k] = attractor[k] + u(rng) * r.workspace;
      const auto path = rollout(*f.skill, x0, 5.0 * T);
      r.final_random_starts =
          std::max(r.final_random_starts, distance(path.back(), attractor.data()) / r.workspace);
   }
   const int per_axis = dim == 2 ? 101 : 31;
   r.lyapunov_max_rate = -1e300;
   for (int i = 0; i < per_axis * per_axis * (dim == 3 ? per_axis : 1); ++i) {
      std::vector<double> x(dim), e(dim);
      int                 rest = i;
      for (std::size_t k = 0; k < dim; ++k) {
         x[k] =
             attractor[k] + r.workspace * (-1.0 + 2.0 * double(rest % per_axis) / (per_axis - 1));
         rest /= per_axis;
         e[k] = x[k] - attractor[k];
      }
      double norm = 0.0;
      for (double v : e)
         norm += v * v;
      if (norm < 1e-18)
         continue;
      const auto v = eval(*f.skill, x, 0.0);
      double     vdot = 0.0, V = 0.0;
      for (std::size_t a = 0; a < dim; ++a)
         for (std::size_t b = 0; b < dim; ++b) {
            vdot += 2.0 * e[a] * P[a * dim + b] * v[b];
            V += e[a] * P[a * dim + b] * e[b];
         }
      ++r.grid_points;
      if (!(vdot < 0.0))
         ++r.lyapunov_violations;
      r.lyapunov_max_rate = std::max(r.lyapunov_max_rate, vdot / V);
   }
   return r;
}

struct VmpReport {
   double range = 0, reproduction = 0, reproduction_timed = 0, adaptation = 0;
};

// vmp on one family: reproduction with each demo's start and goal, mean over the demo's samples
// of the distance to the reproduced path (spatial, / range; `reproduction_timed`: to the point at
// the sample's normalised time, which includes the demos' time warps), and the adaptation error
// at a new start, goal and via-point.
inline VmpReport measure_vmp(const std::string &shape, const FamilyOptions &o) {
   const auto demos = make_family(shape, o);
   const auto dim = demos[0].dim;
   VmpReport  r;
   r.range = workspace_size(demos);
   const Fitted f = fit_skill("segue.vmp", "{\"dim\": " + std::to_string(dim) + "}", demos);
   double       sum = 0.0, sum_timed = 0.0;
   std::size_t  count = 0;
   for (const auto &d : demos) {
      nlohmann::json c = f.config;
      c["start"] = std::vector<double>(d.values.begin(), d.values.begin() + long(dim));
      c["goal"] = std::vector<double>(d.values.end() - long(dim), d.values.end());
      auto                             s = registry().create("segue.vmp", c.dump());
      std::vector<std::vector<double>> path;
      for (int j = 0; j <= 2000; ++j)
         path.push_back(eval(*s, std::vector<double>(dim, 0.0), j / 2000.0));
      for (std::size_t i = 0; i < d.size(); ++i) {
         const double phase = (d.time[i] - d.time.front()) / (d.time.back() - d.time.front());
         sum_timed += distance(eval(*s, std::vector<double>(dim, 0.0), phase), &d.values[i * dim]);
         double best = 1e300;
         for (const auto &p : path)
            best = std::min(best, distance(p, &d.values[i * dim]));
         sum += best;
         ++count;
      }
   }
   r.reproduction = sum / double(count) / r.range;
   r.reproduction_timed = sum_timed / double(count) / r.range;
   nlohmann::json      c = f.config;
   std::vector<double> start(dim, 0.3), goal(dim, -0.2), via(dim, 0.7);
   c["start"] = start;
   c["goal"] = goal;
   c["via_points"] = {{{"phase", 0.4}, {"point", via}}};
   auto s = registry().create("segue.vmp", c.dump());
   r.adaptation = std::max({distance(eval(*s, std::vector<double>(dim), 0.0), start.data()),
                            distance(eval(*s, std::vector<double>(dim), 1.0), goal.data()),
                            distance(eval(*s, std::vector<double>(dim), 0.4), via.data())});
   return r;
}

struct DmpReport {
   double size = 0, reproduction = 0, reproduction_timed = 0, goal_convergence = 0, start_error = 0,
          duration_error = 0;
};

// dmp on one family, fitted with `config` (merged over {"dim": d}): reproduction with each demo's
// own start, goal and duration (mean over the demo's samples of the distance to the DMP path,
// spatial, and to the point at the sample's time, timed; / workspace size); convergence to a new
// goal (start (-1, 0, ...), goal (0.3, 0.5, 0.7), tau 1.5 s, horizon 3, a 1 kHz loop): final
// distance / range at 3 tau; the error at the new start at phase 0; and duration adaptation: the
// largest distance between the tau = 1.5 s and tau = 3 s instances at equal t / tau.
inline DmpReport measure_dmp(const std::string    &shape,
                             const FamilyOptions  &o,
                             const nlohmann::json &config = nlohmann::json::object()) {
   const auto     demos = make_family(shape, o);
   const auto     D = demos[0].dim;
   nlohmann::json fc = config;
   fc["dim"] = D;
   const Fitted f = fit_skill("segue.dmp", fc.dump(), demos);
   DmpReport    r;
   r.size = workspace_size(demos);
   std::size_t count = 0;
   for (const auto &d : demos) {
      auto c = f.config;
      c["start"] = std::vector<double>(d.values.begin(), d.values.begin() + long(D));
      c["goal"] = std::vector<double>(d.values.end() - long(D), d.values.end());
      c["duration"] = d.time.back() - d.time.front();
      auto                             s = registry().create("segue.dmp", c.dump());
      std::vector<std::vector<double>> path;
      for (std::size_t i = 0; i <= 2000; ++i)
         path.push_back(eval(*s, std::vector<double>(D, 0.0), double(i) / 2000.0));
      for (std::size_t i = 0; i < d.size(); ++i) {
         const double phase = (d.time[i] - d.time.front()) / (d.time.back() - d.time.front());
         r.reproduction_timed +=
             distance(eval(*s, std::vector<double>(D, 0.0), phase), &d.values[i * D]);
         double best = 1e300;
         for (const auto &p : path)
            best = std::min(best, distance(p, &d.values[i * D]));
         r.reproduction += best;
         ++count;
      }
   }
   r.reproduction /= double(count) * r.size;
   r.reproduction_timed /= double(count) * r.size;

   auto                c = f.config;
   std::vector<double> goal(D), start(D, 0.0);
   for (std::size_t k = 0; k < D; ++k)
      goal[k] = 0.3 + 0.2 * double(k);
   start[0] = -1.0;
   c["start"] = start;
   c["goal"] = goal;
   c["duration"] = 1.5;
   c["horizon"] = 3.0;
   auto   s = registry().create("segue.dmp", c.dump());
   double range = 0.0;
   for (std::size_t k = 0; k < D; ++k)
      range += (goal[k] - start[k]) * (goal[k] - start[k]);
   range = std::sqrt(range);
   std::vector<double> y;
   for (int i = 0; i <= 3000; ++i) // a 1 kHz loop over 3 tau
      y = eval(*s, std::vector<double>(D, 0.0), i / 3000.0, i * 0.0015, 0.0015);
   r.goal_convergence = distance(goal, y.data()) / range;
   r.start_error = distance(start, eval(*s, std::vector<double>(D, 0.0), 0.0).data());
   c["duration"] = 3.0;
   auto slow = registry().create("segue.dmp", c.dump());
   for (int i = 0; i <= 1000; ++i) // equal t / tau is equal phase (same horizon)
      r.duration_error = std::max(
          r.duration_error, distance(eval(*slow, std::vector<double>(D, 0.0), i / 1000.0),
                                     eval(*s, std::vector<double>(D, 0.0), i / 1000.0).data()));
   return r;
}

// Rotation angle of a (x) b^-1, by atan2 (acos loses everything below ~1e-8 rad).
inline double quaternion_angle(const std::vector<double> &a, const double *b) {
   const double w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
   const double x = -a[0] * b[1] + a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
   const double y = -a[0] * b[2] + a[1] * b[3] + a[2] * b[0] - a[3] * b[1];
   const double z = -a[0] * b[3] - a[1] * b[2] + a[2] * b[1] + a[3] * b[0];
   return 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
}

struct DmpQuaternionReport {
   double range = 0, reproduction_timed = 0, goal_convergence = 0;
};

// The quaternion dmp on the orientation family of a 3-D shape (make_quaternion_family, goal a
// rotation of 0.6 rad about y): reproduction with each demo's own start, goal and duration
// (mean angle to the demo at the same time / largest start-goal angle), and the final angle to
// a new goal from a new start at 3 tau / their angle.
inline DmpQuaternionReport measure_dmp_quaternion(const std::string   &shape,
                                                  const FamilyOptions &o) {
   const std::array<double, 4> goal{std::cos(0.3), 0.0, std::sin(0.3), 0.0};
   const auto                  demos = make_quaternion_family(shape, o, goal);
   const Fitted        f = fit_skill("segue.dmp", R"({"geometry": "unit_quaternion"})", demos);
   DmpQuaternionReport r;
   std::size_t         count = 0;
   const std::vector<double> id{1, 0, 0, 0};
   for (const auto &d : demos) {
      auto                      c = f.config;
      const std::vector<double> q0(d.values.begin(), d.values.begin() + 4),
          q1(d.values.end() - 4, d.values.end());
      c["start"] = q0;
      c["goal"] = q1;
      c["duration"] = d.time.back() - d.time.front();
      r.range = std::max(r.range, quaternion_angle(q0, q1.data()));
      auto s = registry().create("segue.dmp", c.dump());
      for (std::size_t i = 0; i < d.size(); ++i) {
         const double phase = (d.time[i] - d.time.front()) / (d.time.back() - d.time.front());
         r.reproduction_timed += quaternion_angle(eval(*s, id, phase), &d.values[4 * i]);
         ++count;
      }
   }
   r.reproduction_timed /= double(count) * r.range;
   auto                      c = f.config;
   const std::vector<double> start{0.0, 1.0, 0.0, 0.0}, end{0.5, 0.5, 0.5, 0.5};
   c["start"] = start;
   c["goal"] = end;
   c["horizon"] = 3.0;
   auto s = registry().create("segue.dmp", c.dump());
   r.goal_convergence =
       quaternion_angle(eval(*s, id, 1.0), end.data()) / quaternion_angle(start, end.data());
   return r;
}

// Median evaluate time in microseconds; `around(true)` / `around(false)` is called just before /
// after the timed calls (e.g. to count heap allocations during them only).
inline void no_hook(bool) {}
template <class Hook = void (*)(bool)>
double median_evaluate_us(host::SkillInstance       &s,
                          const std::vector<double> &state,
                          int                        calls = 20001,
                          Hook                       around = no_hook) {
   std::vector<double> out(std::size_t(s.info().output_size()));
   std::vector<double> times(std::size_t(calls), 0.0);
   around(true);
   for (int i = 0; i < calls; ++i) {
      const double phase = double(i % 1000) / 999.0;
      const auto   t0 = std::chrono::steady_clock::now();
      (void)s.evaluate(state.data(), int(state.size()), phase, phase, 0.01, out.data(),
                       int(out.size()));
      times[std::size_t(i)] =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
   }
   around(false);
   std::nth_element(times.begin(), times.begin() + long(times.size() / 2), times.end());
   return times[times.size() / 2];
}

} // namespace segue::skills_test

namespace segue::skills_test {

// Issue 19's measures of a velocity-level DS skill (`id`: segue.ds_lpv, segue.ds_diffeo) on one
// family. Rollouts (RK4, dt 0.005 s) from each demo's start for 5x its duration: spatial error =
// mean over the demo's samples of the distance to the nearest rollout point, timed error = to the
// rollout at the sample's time stamp (from the demo's start), both / workspace diagonal;
// convergence: 20 seeded random starts uniform in the bounding box scaled 1.5x about its centre,
// for 5x the longest duration, converged when within 1e-3 of the workspace of the attractor.
struct DsRow {
   double size = 0, spatial = 0, timed = 0, worst_spatial = 0, worst_final = 0, fit_seconds = 0;
   double timed_own = -1; // timed error with each demo's own "duration" (ds_diffeo); -1: n/a
   int    converged = 0, starts = 20;
   Fitted fitted;
};

inline DsRow measure_velocity_ds(const std::string       &id,
                                 const std::vector<Demo> &demos,
                                 nlohmann::json           config,
                                 unsigned                 seed = 7) {
   const std::size_t dim = demos[0].dim;
   DsRow             r;
   config["dim"] = dim;
   const auto t0 = std::chrono::steady_clock::now();
   r.fitted = fit_skill(id, config.dump(), demos);
   r.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
   r.size = workspace_size(demos);
   const auto          attractor = r.fitted.config["model"]["attractor"].get<std::vector<double>>();
   const double        dt = 0.005;
   double              spatial = 0.0, timed = 0.0, longest = 0.0;
   std::size_t         count = 0;
   std::vector<double> lo(dim, 1e300), hi(dim, -1e300);
   for (const auto &d : demos) {
      const double T = d.time.back() - d.time.front();
      longest = std::max(longest, T);
      std::vector<double> x0(d.values.begin(), d.values.begin() + long(dim));
      const auto          path = rollout(*r.fitted.skill, x0, 5.0 * T, dt);
      double              sum = 0.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
         double best = 1e300;
         for (const auto &p : path)
            best = std::min(best, distance(p, &d.values[i * dim]));
         sum += best;
         const double        t = (d.time[i] - d.time.front()) / dt;
         const std::size_t   j = std::min(std::size_t(t), path.size() - 2);
         const double        w = std::min(t - double(j), 1.0);
         std::vector<double> at(dim);
         for (std::size_t k = 0; k < dim; ++k) {
            at[k] = (1.0 - w) * path[j][k] + w * path[j + 1][k];
            lo[k] = std::min(lo[k], d.at(i, k));
            hi[k] = std::max(hi[k], d.at(i, k));
         }
         timed += distance(at, &d.values[i * dim]);
      }
      spatial += sum;
      count += d.size();
      r.worst_spatial = std::max(r.worst_spatial, sum / double(d.size()) / r.size);
   }
   r.spatial = spatial / double(count) / r.size;
   r.timed = timed / double(count) / r.size;
   if (r.fitted.config["model"].contains("duration")) { // time scaling to each demo's duration
      double own = 0.0;
      for (const auto &d : demos) {
         const double   T = d.time.back() - d.time.front();
         nlohmann::json c = r.fitted.config;
         c["duration"] = T;
         auto                s = registry().create(id, c.dump());
         std::vector<double> x0(d.values.begin(), d.values.begin() + long(dim));
         const auto          path = rollout(*s, x0, 1.01 * T, dt);
         for (std::size_t i = 0; i < d.size(); ++i) {
            const double        t = (d.time[i] - d.time.front()) / dt;
            const std::size_t   j = std::min(std::size_t(t), path.size() - 2);
            const double        w = std::min(t - double(j), 1.0);
            std::vector<double> at(dim);
            for (std::size_t k = 0; k < dim; ++k)
               at[k] = (1.0 - w) * path[j][k] + w * path[j + 1][k];
            own += distance(at, &d.values[i * dim]);
         }
      }
      r.timed_own = own / double(count) / r.size;
   }
   std::mt19937                           rng(seed);
   std::uniform_real_distribution<double> u(-0.75, 0.75);
   for (int n = 0; n < r.starts; ++n) {
      std::vector<double> x0(dim);
      for (std::size_t k = 0; k < dim; ++k)
         x0[k] = 0.5 * (lo[k] + hi[k]) + u(rng) * (hi[k] - lo[k]);
      const auto   path = rollout(*r.fitted.skill, x0, 5.0 * longest, 0.01);
      const double final = distance(path.back(), attractor.data()) / r.size;
      r.worst_final = std::max(r.worst_final, final);
      r.converged += final <= 1e-3 ? 1 : 0;
   }
   return r;
}

// segue.ds_linear (configured, not learned) as the baseline: the closed loop x <- desired at
// 100 Hz with the attractor at the demos' mean end and the gain that leaves 1 % of the start
// distance after the mean duration; spatial and timed errors as measure_velocity_ds.
inline DsRow measure_linear(const std::vector<Demo> &demos) {
   const std::size_t   dim = demos[0].dim;
   DsRow               r;
   std::vector<double> end(dim, 0.0);
   double              mean_T = 0.0;
   for (const auto &d : demos) {
      mean_T += (d.time.back() - d.time.front()) / double(demos.size());
      for (std::size_t k = 0; k < dim; ++k)
         end[k] += d.values[(d.size() - 1) * dim + k] / double(demos.size());
   }
   const double   dt = 0.01, gain = 1.0 - std::pow(0.01, dt / mean_T);
   nlohmann::json c{{"attractor", end}, {"gain", gain}, {"orientation", {1.0, 0.0, 0.0, 0.0}}};
   auto           s = registry().create("segue.ds_linear", c.dump());
   const auto     step = [&](const std::vector<double> &x, double t) { // position channel only
      std::vector<double> state = x;
      state.insert(state.end(), {1.0, 0.0, 0.0, 0.0});
      auto out = eval(*s, state, 0.0, t, dt);
      out.resize(dim);
      return out;
   };
   r.size = workspace_size(demos);
   double      spatial = 0.0, timed = 0.0;
   std::size_t count = 0;
   for (const auto &d : demos) {
      const double                     T = d.time.back() - d.time.front();
      std::vector<std::vector<double>> path{
          std::vector<double>(d.values.begin(), d.values.begin() + long(dim))};
      for (double t = 0.0; t < 5.0 * T; t += dt)
         path.push_back(step(path.back(), t));
      double demo_sum = 0.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
         double best = 1e300;
         for (const auto &p : path)
            best = std::min(best, distance(p, &d.values[i * dim]));
         spatial += best;
         demo_sum += best;
         const double        t = (d.time[i] - d.time.front()) / dt;
         const std::size_t   j = std::min(std::size_t(t), path.size() - 2);
         const double        w = std::min(t - double(j), 1.0);
         std::vector<double> at(dim);
         for (std::size_t k = 0; k < dim; ++k)
            at[k] = (1.0 - w) * path[j][k] + w * path[j + 1][k];
         timed += distance(at, &d.values[i * dim]);
         ++count;
      }
      r.worst_spatial = std::max(r.worst_spatial, demo_sum / double(d.size()) / r.size);
   }
   r.spatial = spatial / double(count) / r.size;
   r.timed = timed / double(count) / r.size;
   r.converged = r.starts; // linear: converges from everywhere
   return r;
}

} // namespace segue::skills_test
