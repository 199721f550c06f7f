// segue.ds_diffeo: a learned diffeomorphic DS (docs/skills.md). A diffeomorphism Phi of R^d
// (a composition of compactly supported bumps, each invertible by construction) maps the
// demonstrations onto straight lines into y* = Phi(x*); the latent system
//   ydot = -s(ln |y - y*|) (y - y*),   s > 0 (a learned speed profile)
// is exactly stable, and the skill is its pull-back xdot = J_Phi(x)^-1 ydot. Then
// V(x) = |Phi(x) - y*|^2 has Vdot = -2 s V < 0 everywhere but at x*, and since Phi is a global
// diffeomorphism V is radially unbounded with its only zero at x*: globally asymptotically stable,
// whatever shape the demonstrations have (loops, hooks, overshoots: V is not quadratic in x).
// Output: a velocity (SEGUE_LEVEL_VELOCITY), saturated at max_speed (a positive scaling).
// Orientation: the same DS on xi = Log(q (x) q*^-1), w = J_l(xi) xidot (as segue.ds_lpv).
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>
#include <segue/plugin/fit.hpp>
#include <segue/plugin/quaternion.hpp>

#include "ds_diffeo/diffeo.hpp"
#include "support/config_readers.hpp"
#include "support/demonstrations.hpp"
#include "support/model_tag.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr const char *ds_diffeo_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.ds_diffeo config",
  "type": "object",
  "properties": {
    "geometry": {"enum": ["euclidean", "unit_quaternion"], "default": "euclidean"},
    "dim": {"type": "integer", "minimum": 2, "maximum": 3,
            "description": "2 or 3 (euclidean); optional when a model is given"},
    "attractor": {"type": "array", "items": {"type": "number"},
                  "description": "moves the attractor: position (dim) or unit quaternion (w, x, y, z); default the model's"},
    "rotation": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4,
                 "description": "rotates the DS frame (unit quaternion w, x, y, z; dim 2: about z)"},
    "max_speed": {"type": "number", "exclusiveMinimum": 0,
                  "description": "speed saturation (m/s or rad/s); default the model's"},
    "duration": {"type": "number", "exclusiveMinimum": 0,
                 "description": "time scaling: the motion takes this long instead of the demonstrations' mean duration (the velocity is scaled by model duration / duration); default the model's"},
    "bumps": {"type": "integer", "minimum": 1, "maximum": 1000, "default": 200,
              "description": "fit: the most bumps of the diffeomorphism (the count is chosen by validation)"},
    "goals": {"enum": ["common", "mean"], "default": "common",
              "description": "fit: demonstrations whose ends spread more than goal_tolerance are an error ('common') or fitted to one attractor at their mean end with a warning ('mean')"},
    "goal_tolerance": {"type": "number", "exclusiveMinimum": 0, "default": 0.1,
                       "description": "fit: the largest distance between two demonstrations' ends, as a fraction of the workspace diagonal"},
    "seed": {"type": "integer", "minimum": 0, "default": 1},
    "fit_version": {"enum": [1, 2], "default": 2,
                    "description": "fit: 1 reproduces the fits before the timed-error change byte for byte (profile in the latent radius, linearly interpolated, no compression limit, 20 random starts in 3x the box; the key is not written to the output); 2 the current fit"},
    "det_floor": {"type": "number", "minimum": 0, "exclusiveMaximum": 1, "default": 0.002,
                  "description": "fit: the smallest determinant of the diffeomorphism's Jacobian allowed on a grid over 3x the bounding box and at the samples (limits the compression that slows the saturated DS far from the data); 0: no limit"},
    "model": {"type": "object", "description": "learned model (from segue fit)"}
  },
  "examples": [
    {"dim": 2, "bumps": 200},
    {"geometry": "unit_quaternion", "attractor": [1.0, 0.0, 0.0, 0.0]}
  ],
  "additionalProperties": false
})json";

using namespace segue::quaternion;
using segue::ds_diffeo::Bump;
using segue::ds_diffeo::Diffeo;
using segue::ds_diffeo::Point;
using segue::ds_diffeo::SpeedProfile;
namespace support = segue::plugin_support;

std::array<double, 9> rotation_matrix(const Quaternion &q) noexcept {
   const double w = q[0], x = q[1], y = q[2], z = q[3];
   return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
           2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
           2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

struct Model {
   std::size_t         dim = 0;
   std::vector<double> attractor; // position (dim) or quaternion (4)
   Diffeo              diffeo;
   SpeedProfile        speed;
   Point               rotation{};      // latent w: ydot = s (-(y - y*) + w x (y - y*)); 2-D: w_z
   double              duration = 0.0;  // the demos' mean duration (0: not recorded)
   double              max_speed = 0.0; // 0: none
};

// The pulled-back flow in the model frame, in fixed 3-stride tables (sized once; velocity()
// allocates nothing). Shared by evaluate() and the fit's validation rollouts.
struct Flow {
   std::size_t         d = 2, N = 0;
   std::vector<double> centre, vector, inv_r2; // 3 per bump, 1 per bump
   Point               latent{};               // y* = Phi(0)
   Point               w{};                    // latent rotation
   std::vector<double> log_radius, rate, pace; // pace = 1 / rate (harmonic interpolation)
   bool                harmonic = false, from_start = false;

   Flow() = default;
   explicit Flow(const Model &m) : d(m.dim), N(m.diffeo.bumps.size()) {
      for (const Bump &b : m.diffeo.bumps) {
         centre.insert(centre.end(), b.centre.begin(), b.centre.end());
         vector.insert(vector.end(), b.vector.begin(), b.vector.end());
         inv_r2.push_back(1.0 / (b.radius * b.radius));
      }
      latent = m.diffeo.apply(Point{});
      w = m.rotation;
      log_radius = m.speed.log_radius;
      rate = m.speed.rate;
      harmonic = m.speed.harmonic;
      from_start = m.speed.from_start;
      for (const double r : rate)
         pace.push_back(1.0 / r);
   }

   double rate_at(double q) const noexcept {
      if (q <= log_radius.front())
         return rate.front();
      if (q >= log_radius.back())
         return rate.back();
      std::size_t b = 1;
      while (log_radius[b] < q) // a few dozen entries: a linear scan is as fast as bisection
         ++b;
      const double w = (q - log_radius[b - 1]) / (log_radius[b] - log_radius[b - 1]);
      if (harmonic)
         return 1.0 / (pace[b - 1] + w * (pace[b] - pace[b - 1]));
      return rate[b - 1] + w * (rate[b] - rate[b - 1]);
   }

   // False if the Jacobian is numerically singular or the result not finite.
   // `time_scale` > 0 multiplies the rate (a positive scaling: the same paths, faster or slower).
   // `origin` (from_start profiles): ln of the latent radius where the run started, set by the
   // first call after it was made NaN (the run's first state); the rate is looked up at
   // ln r - origin. Any origin gives a rate > 0: the stability argument does not depend on it.
   bool velocity(const Point &x, Point &xdot, double time_scale, double &origin) const noexcept {
      Point                 y = x;
      std::array<double, 9> J{1, 0, 0, 0, 1, 0, 0, 0, 1};
      for (std::size_t n = 0; n < N; ++n) {
         const double *c = &centre[3 * n];
         const double  e0 = y[0] - c[0], e1 = y[1] - c[1], e2 = d == 3 ? y[2] - c[2] : 0.0;
         const double  s2 = (e0 * e0 + e1 * e1 + e2 * e2) * inv_r2[n];
         if (s2 >= 1.0)
            continue;
         const double  w = 1.0 - s2, k = w * w * w, g = -6.0 * w * w * inv_r2[n];
         const double *v = &vector[3 * n];
         const double  e[3] = {e0, e1, e2};
         double        gJ[3] = {0.0, 0.0, 0.0};
         for (std::size_t col = 0; col < d; ++col)
            for (std::size_t r = 0; r < d; ++r)
               gJ[col] += g * e[r] * J[r * 3 + col];
         for (std::size_t r = 0; r < d; ++r) {
            y[r] += k * v[r];
            for (std::size_t col = 0; col < d; ++col)
               J[r * 3 + col] += v[r] * gJ[col];
         }
      }
      Point  e{};
      double r2 = 0.0;
      for (std::size_t i = 0; i < d; ++i) {
         e[i] = y[i] - latent[i];
         r2 += e[i] * e[i];
      }
      xdot = {0.0, 0.0, 0.0};
      if (r2 == 0.0)
         return true;
      double q = 0.5 * std::log(r2);
      if (from_start) {
         if (std::isnan(origin))
            origin = q;
         q -= origin;
      }
      const double s = time_scale * rate_at(q);
      const Point  ydot{s * (-e[0] + w[1] * e[2] - w[2] * e[1]),
                       s * (-e[1] + w[2] * e[0] - w[0] * e[2]),
                       s * (-e[2] + w[0] * e[1] - w[1] * e[0])};
      if (d == 2) { // Cramer
         const double det = J[0] * J[4] - J[1] * J[3];
         if (!(std::abs(det) > 1e-300))
            return false;
         xdot[0] = (J[4] * ydot[0] - J[1] * ydot[1]) / det;
         xdot[1] = (J[0] * ydot[1] - J[3] * ydot[0]) / det;
      } else {
         const double a = J[0], b = J[1], c = J[2], p = J[3], q = J[4], r = J[5], u = J[6],
                      v = J[7], w = J[8];
         const double A = q * w - r * v, B = r * u - p * w, C = p * v - q * u;
         const double det = a * A + b * B + c * C;
         if (!(std::abs(det) > 1e-300))
            return false;
         xdot[0] = (A * ydot[0] + (c * v - b * w) * ydot[1] + (b * r - c * q) * ydot[2]) / det;
         xdot[1] = (B * ydot[0] + (a * w - c * u) * ydot[1] + (c * p - a * r) * ydot[2]) / det;
         xdot[2] = (C * ydot[0] + (b * u - a * v) * ydot[1] + (a * q - b * p) * ydot[2]) / det;
      }
      return std::isfinite(xdot[0]) && std::isfinite(xdot[1]) && std::isfinite(xdot[2]);
   }
};

// Fit quality on the demonstrations (model frame): RK4 rollouts of the runtime flow
// (speed-saturated) from every demo start for 5x its duration. Spatial error: mean over the demo's
// samples of the distance to the nearest rollout point; timed: to the rollout at the sample's
// time; both / workspace size (bounding-box diagonal of every sample). Convergence: 20 seeded
// random starts uniform in the bounding box scaled 1.5x about its centre, for 5x the longest
// demo; converged when within 1e-3 of the size. A candidate whose spatial error is already at
// least `cutoff` (the best score so far) skips the random starts (it cannot win).
struct Quality {
   double      size = 0.0, spatial = 0.0, timed = 0.0, worst = 0.0, worst_final = 0.0;
   std::size_t worst_demo = 0, converged = 0, starts = 40;
   std::size_t margin = 0; // random starts within 1e-4 of the size (10x the target): the
                           // fit's selection asks this, so that other starts converge too
   bool robust() const noexcept { return !failed && margin == starts; }
   bool failed = false; // a rollout left the flow's domain
};

Quality assess(const Flow                            &flow,
               double                                 max_speed,
               const std::vector<std::vector<Point>> &paths,
               std::span<const segue::Demonstration>  demos,
               unsigned                               seed,
               double                                 cutoff,
               bool                                   legacy) {
   const std::size_t d = flow.d;
   Quality           q;
   q.starts = legacy ? 20 : 40;
   Point  lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
   double longest = 0.0;
   for (const auto &p : paths)
      for (const auto &x : p)
         for (std::size_t c = 0; c < d; ++c) {
            lo[c] = std::min(lo[c], x[c]);
            hi[c] = std::max(hi[c], x[c]);
         }
   for (std::size_t c = 0; c < d; ++c)
      q.size += (hi[c] - lo[c]) * (hi[c] - lo[c]);
   q.size = std::max(std::sqrt(q.size), 1e-12);
   for (const auto &demo : demos)
      longest = std::max(longest, demo.duration());
   double     origin = std::numeric_limits<double>::quiet_NaN();
   const auto field = [&](const Point &x, Point &v) {
      if (!flow.velocity(x, v, 1.0, origin))
         return false;
      double speed = 0.0;
      for (std::size_t c = 0; c < d; ++c)
         speed += v[c] * v[c];
      speed = std::sqrt(speed);
      if (max_speed > 0.0 && speed > max_speed)
         for (std::size_t c = 0; c < d; ++c)
            v[c] *= max_speed / speed;
      return true;
   };
   const std::size_t  steps = 1000;
   std::vector<Point> path(steps + 1);
   const auto         rollout = [&](Point x, double horizon) {
      const double dt = horizon / double(steps);
      Point        k1, k2, k3, k4, y;
      origin = std::numeric_limits<double>::quiet_NaN(); // a new run
      path[0] = x;
      for (std::size_t n = 1; n <= steps; ++n) {
         const auto at = [&](const Point &k, double h) {
            for (std::size_t c = 0; c < 3; ++c)
               y[c] = x[c] + h * k[c];
            return y;
         };
         if (!field(x, k1) || !field(at(k1, 0.5 * dt), k2) || !field(at(k2, 0.5 * dt), k3) ||
             !field(at(k3, dt), k4)) {
            q.failed = true;
            for (; n <= steps; ++n)
               path[n] = x;
            return dt;
         }
         for (std::size_t c = 0; c < 3; ++c)
            x[c] += dt / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
         path[n] = x;
      }
      return dt;
   };
   const auto distance = [&](const Point &a, const Point &b) {
      double s = 0.0;
      for (std::size_t c = 0; c < d; ++c)
         s += (a[c] - b[c]) * (a[c] - b[c]);
      return std::sqrt(s);
   };
   std::size_t count = 0;
   for (std::size_t n = 0; n < paths.size(); ++n) {
      const auto  &p = paths[n];
      const double T = demos[n].duration();
      const double dt = rollout(p.front(), 5.0 * T);
      double       sum = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
         double best = 1e300;
         for (const auto &y : path)
            best = std::min(best, distance(p[i], y));
         sum += best;
         const double t = (demos[n].time[i] - demos[n].time.front()) / dt;
         const auto   j = std::min(std::size_t(t), steps - 1);
         const double w = std::min(t - double(j), 1.0);
         Point        at{};
         for (std::size_t c = 0; c < 3; ++c)
            at[c] = (1.0 - w) * path[j][c] + w * path[j + 1][c];
         q.timed += distance(p[i], at);
      }
      q.spatial += sum;
      count += p.size();
      const double mean = sum / double(p.size()) / q.size;
      if (mean > q.worst) {
         q.worst = mean;
         q.worst_demo = demos[n].index;
      }
   }
   q.spatial /= double(count) * q.size;
   q.timed /= double(count) * q.size;
   if (q.spatial >= cutoff) // cannot win the validation: the random starts are not needed
      return q;
   std::mt19937                           rng(seed + 4242u);
   std::uniform_real_distribution<double> u(-0.75, 0.75);
   for (std::size_t n = 0; n < q.starts; ++n) {
      Point x0{};
      for (std::size_t c = 0; c < d; ++c)
         x0[c] = 0.5 * (lo[c] + hi[c]) + u(rng) * (n < 20 && !legacy ? 1.0 : 2.0) * (hi[c] - lo[c]);
      rollout(x0, 5.0 * longest);
      const double final = distance(path.back(), Point{}) / q.size;
      q.worst_final = std::max(q.worst_final, final);
      q.converged += final <= 1e-3 ? 1 : 0;
      q.margin += final <= (legacy ? 1e-3 : 1e-4) ? 1 : 0;
   }
   return q;
}

class DsDiffeo final : public segue::Skill, public segue::Fittable {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.ds_diffeo",
       "Learned diffeomorphic DS",
       "1.0.0",
       "Segue",
       "Dynamical system xdot = J_Phi(x)^-1 ydot pulled back from the exactly stable latent system "
       "ydot = -s (y - y*) through a learned diffeomorphism Phi (compactly supported bumps), so "
       "it follows demonstrations that loop or move away from the target first; globally "
       "asymptotically stable; learned speed profile; position (R^2, R^3) or unit-quaternion "
       "orientation; velocity output.",
       ds_diffeo_schema,
       ""};
   static constexpr segue_channel_t channels[] = {segue::channel(
       "state", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_VELOCITY)};

   explicit DsDiffeo(std::string_view config_json) : config_text_(config_json) {
      configure(config_json);
      resolve_channel(0, quaternion_ ? SEGUE_GEOMETRY_UNIT_QUATERNION : SEGUE_GEOMETRY_EUCLIDEAN,
                      quaternion_ ? 4u : static_cast<uint32_t>(d_));
   }

   segue_status_t evaluate(const segue::State &state,
                           double,
                           std::span<double> out,
                           segue::ErrorSink &err) override {
      const auto in = input(state, 0);
      Point      world{}, xi{}, v{};
      if (quaternion_) {
         Quaternion   q{in[0], in[1], in[2], in[3]};
         const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
         if (!(n > 1e-9) || !std::isfinite(n))
            return err.fail(SEGUE_ERR_INVALID_ARGUMENT,
                            "segue.ds_diffeo: the orientation state is not a quaternion (norm %g)",
                            n);
         for (double &c : q)
            c /= n;
         world = rotation_log(multiply(q, target_conj_));
      } else {
         for (std::size_t i = 0; i < d_; ++i)
            world[i] = in[i] - attractor_[i];
      }
      for (std::size_t r = 0; r < d_; ++r) { // xi = R^T world
         xi[r] = 0.0;
         for (std::size_t c = 0; c < d_; ++c)
            xi[r] += R_[c * 3 + r] * world[c];
      }
      Point xidot{};
      if (!flow_.velocity(xi, xidot, time_scale_, origin_))
         return err.fail(SEGUE_ERR_NUMERICAL,
                         "segue.ds_diffeo: the diffeomorphism's Jacobian is singular at the "
                         "state (numerically)");
      for (std::size_t r = 0; r < d_; ++r) { // back to the world frame
         v[r] = 0.0;
         for (std::size_t c = 0; c < d_; ++c)
            v[r] += R_[r * 3 + c] * xidot[c];
      }
      if (quaternion_) { // w = J_l(xi) xidot
         const double th2 = world[0] * world[0] + world[1] * world[1] + world[2] * world[2];
         const double th = std::sqrt(th2);
         double       a = 0.5, b = 1.0 / 6.0;
         if (th > 1e-6) {
            a = (1.0 - std::cos(th)) / th2;
            b = (th - std::sin(th)) / (th2 * th);
         }
         const auto cross = [](const Point &p, const Point &q) {
            return Point{p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                         p[0] * q[1] - p[1] * q[0]};
         };
         const auto c1 = cross(world, v), c2 = cross(world, c1);
         for (std::size_t i = 0; i < 3; ++i)
            v[i] += a * c1[i] + b * c2[i];
      }
      double speed = 0.0;
      for (std::size_t i = 0; i < d_; ++i)
         speed += v[i] * v[i];
      speed = std::sqrt(speed);
      if (!std::isfinite(speed))
         return err.fail(SEGUE_ERR_NUMERICAL,
                         "segue.ds_diffeo: state out of range (speed overflow)");
      const double scale = (max_speed_ > 0.0 && speed > max_speed_) ? max_speed_ / speed : 1.0;
      for (std::size_t i = 0; i < d_; ++i)
         out[i] = v[i] * scale;
      return SEGUE_OK;
   }

   // A new run: a from_start speed profile measures progress from the next evaluate's state.
   void reset() override { origin_ = std::numeric_limits<double>::quiet_NaN(); }

   const void *extension(std::string_view id) const noexcept override {
      return id == SEGUE_FIT_EXTENSION_ID ? segue::fit_extension() : nullptr;
   }

   std::string fit(std::span<const segue::Demonstration> demos) override {
      std::vector<std::string> warnings;
      const Samples            data = model_frame_samples(demos, warnings);
      const std::size_t        d = d_;
      // Candidates: the latent start radius L (1, 2, 4 x the mean start distance, capped at the
      // workspace's extent) and the first n bumps for n in N/4, N/2, 3N/4, N; the bump fit on
      // at most ~2500 samples (evenly strided per demo), each with its latent target. The
      // candidate with the smallest spatial error among those that converge from every demo
      // and random start wins (assess()).
      const std::size_t stride = std::max<std::size_t>(1, data.total / 2500);
      const bool        legacy = fit_version_ == 1;
      Model             best;
      Quality           best_quality;
      double            best_score = std::numeric_limits<double>::infinity(), last_radius = -1.0;
      for (const double factor : {1.0, 2.0, 4.0}) {
         const auto latent = segue::ds_diffeo::choose_latent(d, data.paths, factor);
         if (latent.radius <= last_radius * (1.0 + 1e-9))
            break; // capped: the same candidate again
         last_radius = latent.radius;
         std::vector<Point> sources, targets;
         for (const auto &p : data.paths) {
            const auto t = segue::ds_diffeo::latent_targets(d, p, latent);
            for (std::size_t i = 0; i < p.size(); i += stride) {
               sources.push_back(p[i]);
               targets.push_back(t[i]);
            }
            for (int k = 0; k < 20; ++k) { // the start weighs 20 samples: it sets the timing
               sources.push_back(p.front());
               targets.push_back(t.front());
            }
            sources.push_back(p.back());
            targets.push_back(t.back());
         }
         segue::ds_diffeo::FitOptions options;
         options.max_bumps = bumps_;
         options.size = data.size;
         options.seed = seed_;
         options.probes = probe_grid(data);
         options.det_floor = d == 2 && !legacy ? det_floor_ : 0.0;
         const Diffeo full = segue::ds_diffeo::fit_diffeo(d, sources, targets, options);
         for (const std::size_t quarter : {1, 2, 3, 4}) {
            const std::size_t n = std::max<std::size_t>(1, full.bumps.size() * quarter / 4);
            if (quarter < 4 && n == full.bumps.size())
               continue;
            Model m;
            m.dim = d;
            m.diffeo.dim = d;
            m.diffeo.bumps.assign(full.bumps.begin(), full.bumps.begin() + long(n));
            m.max_speed = 3.0 * data.max_speed;
            m.rotation = latent.rotation;
            // The speed profile timed from each demo's own start first; if it does not converge
            // from every start, the profile in the latent radius (the earlier fits'). The speed
            // profile scales the latent velocity only: the paths, so the spatial error, are the
            // same for both.
            m.speed = learn_speed(m.diffeo, data, demos, !legacy);
            Quality q = assess(Flow(m), m.max_speed, data.paths, demos, seed_, best_score, legacy);
            if (!legacy && !q.robust() && !q.failed && q.spatial < best_score) {
               Model radius = m;
               radius.speed = learn_speed(m.diffeo, data, demos, false);
               const Quality r = assess(Flow(radius), radius.max_speed, data.paths, demos, seed_,
                                        best_score, false);
               if (r.margin > q.margin) {
                  m = std::move(radius);
                  q = r;
               }
            }
            const double score = q.spatial + (q.robust() ? 0.0 : 1e3) + 1e-4 * double(n) / 200;
            if (score < best_score) {
               best_score = score;
               best = std::move(m);
               best_quality = q;
            }
         }
      }
      // The winner's other profile, kept if it also converges from every start and times the
      // demos better (neither profile times every shape best).
      if (!legacy && best_quality.robust()) {
         Model other = best;
         other.speed = learn_speed(best.diffeo, data, demos, !best.speed.from_start);
         const Quality q = assess(Flow(other), other.max_speed, data.paths, demos, seed_,
                                  std::numeric_limits<double>::infinity(), false);
         if (q.robust() && q.timed < best_quality.timed) {
            best = std::move(other);
            best_quality = q;
         }
      }
      nlohmann::json config = nlohmann::json::parse(config_text_);
      if (legacy) // as the files written by that fit, which had no such key
         config.erase("fit_version");
      config["model"] = model_json(best, data, best_quality, warnings);
      const std::string text = config.dump();
      configure(text); // re-checks invertibility; throws ConfigError (-> NUMERICAL) otherwise
      config_text_ = text;
      return text;
   }

 private:
   // The demonstrations in the model frame (attractor at the origin).
   struct Samples {
      std::vector<std::vector<Point>> paths;
      Quaternion                      goal{1.0, 0.0, 0.0, 0.0}; // orientation: first demo's end
      Point                           end{};                    // position: the mean end
      double                          duration = 0.0;           // mean
      double                          size = 0.0;               // bounding-box diagonal
      std::size_t                     total = 0;
      double                          max_speed = 0.0;
   };
   Samples model_frame_samples(std::span<const segue::Demonstration> demos,
                               std::vector<std::string>             &warnings) const {
      const std::size_t d = d_;
      Samples           out;
      for (const auto &demo : demos) {
         out.duration += demo.duration() / double(demos.size());
         out.total += demo.size();
         if (quaternion_) {
            support::check_unit_quaternions(demo, "state");
         } else {
            const auto last = demo.sample(demo.size() - 1);
            for (std::size_t i = 0; i < d; ++i)
               out.end[i] += last[i] / double(demos.size());
         }
      }
      if (quaternion_) {
         const auto last = demos[0].sample(demos[0].size() - 1);
         out.goal = {last[0], last[1], last[2], last[3]};
      }
      Point lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (const auto &demo : demos) {
         std::vector<Point> xs(demo.size());
         for (std::size_t i = 0; i < demo.size(); ++i) {
            const auto s = demo.sample(i);
            if (quaternion_)
               xs[i] = rotation_log(multiply({s[0], s[1], s[2], s[3]}, conjugate(out.goal)));
            else
               for (std::size_t c = 0; c < d; ++c)
                  xs[i][c] = s[c] - out.end[c];
            for (std::size_t c = 0; c < d; ++c) {
               lo[c] = std::min(lo[c], xs[i][c]);
               hi[c] = std::max(hi[c], xs[i][c]);
            }
         }
         for (std::size_t i = 0; i < demo.size(); ++i) {
            const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == demo.size() ? i : i + 1;
            double            speed = 0.0;
            for (std::size_t c = 0; c < d; ++c) {
               const double v = (xs[b][c] - xs[a][c]) / (demo.time[b] - demo.time[a]);
               speed += v * v;
            }
            out.max_speed = std::max(out.max_speed, std::sqrt(speed));
         }
         out.paths.push_back(std::move(xs));
      }
      for (std::size_t c = 0; c < d; ++c)
         out.size += (hi[c] - lo[c]) * (hi[c] - lo[c]);
      out.size = std::max(std::sqrt(out.size), 1e-12);
      // One attractor for all: the ends must agree (or the user chose their mean).
      std::vector<Point> ends;
      for (const auto &p : out.paths)
         ends.push_back(p.back());
      const std::string spread =
          support::goal_spread_problem(ends, d, out.size, goal_tolerance_, quaternion_, demos);
      if (!spread.empty()) {
         if (!mean_goal_)
            throw segue::DemonstrationError(
                spread + "; fit each goal's demonstrations separately, or set \"goals\": "
                         "\"mean\" to fit one attractor at their mean end");
         warnings.push_back(spread + "; fitted one attractor at their mean end (\"goals\": "
                                     "\"mean\")");
      }
      return out;
   }

   // The compression limit's probe points: a grid over the bounding box scaled 3x about its
   // centre (where the fit's random starts begin; 40^2 in 2-D, 14^3 in 3-D) and every demo sample
   // (strided to ~2500).
   std::vector<Point> probe_grid(const Samples &data) const {
      const std::size_t  d = d_;
      Point              lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      std::vector<Point> out;
      const std::size_t  stride = std::max<std::size_t>(1, data.total / 2500);
      for (const auto &p : data.paths)
         for (std::size_t i = 0; i < p.size(); ++i) {
            for (std::size_t c = 0; c < d; ++c) {
               lo[c] = std::min(lo[c], p[i][c]);
               hi[c] = std::max(hi[c], p[i][c]);
            }
            if (i % stride == 0)
               out.push_back(p[i]);
         }
      const int n = d == 2 ? 40 : 14;
      for (int a = 0; a < n; ++a)
         for (int b = 0; b < n; ++b)
            for (int e = 0; e < (d == 3 ? n : 1); ++e) {
               const int idx[3] = {a, b, e};
               Point     x{};
               for (std::size_t c = 0; c < d; ++c)
                  x[c] = 0.5 * (lo[c] + hi[c]) +
                         (idx[c] / double(n - 1) - 0.5) * 3.0 * (hi[c] - lo[c]);
               out.push_back(x);
            }
      return out;
   }

   // The speed profile of a diffeomorphism: latent radii of every demo sample over time.
   static SpeedProfile learn_speed(const Diffeo                         &diffeo,
                                   const Samples                        &data,
                                   std::span<const segue::Demonstration> demos,
                                   bool                                  from_start) {
      const Point                      latent = diffeo.apply(Point{});
      std::vector<std::vector<double>> times, radii;
      for (std::size_t n = 0; n < data.paths.size(); ++n) {
         std::vector<double> r;
         for (const auto &x : data.paths[n]) {
            const Point y = diffeo.apply(x);
            double      s = 0.0;
            for (std::size_t c = 0; c < diffeo.dim; ++c)
               s += (y[c] - latent[c]) * (y[c] - latent[c]);
            r.push_back(std::sqrt(s));
         }
         radii.push_back(std::move(r));
         times.emplace_back(demos[n].time.begin(), demos[n].time.end());
      }
      return segue::ds_diffeo::fit_speed(times, radii, data.duration, from_start);
   }

   nlohmann::json model_json(const Model                    &m,
                             const Samples                  &data,
                             const Quality                  &q,
                             const std::vector<std::string> &warnings) const {
      const std::size_t d = d_;
      nlohmann::json    model;
      model["type"] = "segue.ds_diffeo/1";
      model["geometry"] = quaternion_ ? "unit_quaternion" : "euclidean";
      model["dim"] = quaternion_ ? 4 : d;
      model["attractor"] = quaternion_
                               ? std::vector<double>(data.goal.begin(), data.goal.end())
                               : std::vector<double>(data.end.begin(), data.end.begin() + long(d));
      model["max_speed"] = m.max_speed;
      model["duration"] = data.duration;
      nlohmann::json centres = nlohmann::json::array(), vectors = nlohmann::json::array(),
                     radii = nlohmann::json::array();
      for (const Bump &b : m.diffeo.bumps) {
         centres.push_back(std::vector<double>(b.centre.begin(), b.centre.begin() + long(d)));
         vectors.push_back(std::vector<double>(b.vector.begin(), b.vector.begin() + long(d)));
         radii.push_back(b.radius);
      }
      model["centres"] = centres;
      model["vectors"] = vectors;
      model["radii"] = radii;
      model["speed"] = {{"log_radius", m.speed.log_radius}, {"rate", m.speed.rate}};
      if (m.speed.harmonic)
         model["speed"]["interpolation"] = "harmonic";
      if (m.speed.from_start)
         model["speed"]["progress"] = "from_start";
      model["latent_rotation"] = d == 2 ? std::vector<double>{m.rotation[2]}
                                        : std::vector<double>(m.rotation.begin(), m.rotation.end());
      model["fit_quality"] = {
          {"reproduction_percent", 100.0 * q.spatial},
          {"timed_percent", 100.0 * q.timed},
          {"worst_demo", q.worst_demo},
          {"worst_demo_reproduction_percent", 100.0 * q.worst},
          {"random_starts", q.starts},
          {"random_starts_converged", q.converged},
          {"worst_final_distance_percent", 100.0 * q.worst_final},
          {"measure", "rollouts from each demo start for 5x its duration: mean distance of its "
                      "samples to the rollout (spatial) and to the rollout at the same time "
                      "(timed), % of the workspace diagonal; random starts in 1.5x the bounding "
                      "box, converged within 1e-3 of the workspace in 5x the longest duration"}};
      if (!warnings.empty())
         model["fit_warnings"] = warnings;
      return model;
   }

   void configure(std::string_view text) {
      const nlohmann::json  json = segue::config::Object::parse(text);
      segue::config::Object config(json, "");
      const bool            quaternion = support::unit_quaternion_geometry(config);
      std::size_t           d = support::ds_dim(config, quaternion);
      const auto            bumps = std::size_t(support::integer_in(config, "bumps", 200, 1, 1000));
      const unsigned        seed = unsigned(support::integer_in(config, "seed", 1, 0, 1L << 31));
      bool                  mean_goal = false;
      if (config.has("goals")) {
         const std::string g = config.string("goals");
         if (g != "common" && g != "mean")
            throw segue::ConfigError("goals", "expected \"common\" or \"mean\", got \"" + g + "\"");
         mean_goal = g == "mean";
      }
      const double tolerance = support::number_in(config, "goal_tolerance", 0.1, 1e-9, 1e9);
      const double det_floor = support::number_in(config, "det_floor", 0.002, 0.0, 0.5);
      const auto   fit_version = int(support::integer_in(config, "fit_version", 2, 1, 2));
      const Model  m = config.has("model") ? read_model(config.object("model"), quaternion, d)
                                           : untrained_model(quaternion, d);
      d = m.dim;
      const Frame frame = read_frame(config, m, quaternion);
      config.ignore("model");
      config.finish();

      quaternion_ = quaternion;
      d_ = d;
      bumps_ = bumps;
      seed_ = seed;
      mean_goal_ = mean_goal;
      goal_tolerance_ = tolerance;
      det_floor_ = det_floor;
      fit_version_ = fit_version;
      max_speed_ = frame.max_speed;
      time_scale_ = frame.duration > 0.0 && m.duration > 0.0 ? m.duration / frame.duration : 1.0;
      R_ = frame.R;
      attractor_.fill(0.0);
      for (std::size_t i = 0; i < frame.attractor.size() && i < 4; ++i)
         attractor_[i] = frame.attractor[i];
      target_conj_ = conjugate({attractor_[0], attractor_[1], attractor_[2], attractor_[3]});
      flow_ = Flow(m);
      origin_ = std::numeric_limits<double>::quiet_NaN();
   }

   // Untrained: Phi = identity, xdot = -(x - x*).
   static Model untrained_model(bool quaternion, std::size_t d) {
      if (d == 0)
         throw segue::ConfigError("dim", "missing: give dim 2 or 3 (or a learned model)");
      Model m;
      m.dim = d;
      m.diffeo.dim = d;
      m.attractor.assign(quaternion ? 4 : d, 0.0);
      if (quaternion)
         m.attractor[0] = 1.0;
      m.speed.log_radius = {0.0};
      m.speed.rate = {1.0};
      return m;
   }

   struct Frame {
      std::vector<double>   attractor;
      std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};
      double                max_speed = 0.0;
      double                duration = 0.0; // 0: the model's
   };
   static Frame read_frame(segue::config::Object &config, const Model &m, bool quaternion) {
      const std::size_t d = m.dim;
      Frame             f{m.attractor, {1, 0, 0, 0, 1, 0, 0, 0, 1}, m.max_speed};
      if (config.has("attractor")) {
         f.attractor = config.vector("attractor", quaternion ? 4 : d);
         if (quaternion)
            support::normalize_unit(f.attractor, "attractor");
      }
      if (config.has("rotation")) {
         std::vector<double> q = config.vector("rotation", 4);
         support::normalize_unit(q, "rotation");
         if (d == 2 && (std::abs(q[1]) > 1e-9 || std::abs(q[2]) > 1e-9))
            throw segue::ConfigError("rotation", "a 2-D DS rotates about z only: x and y must be "
                                                 "0");
         f.R = rotation_matrix({q[0], q[1], q[2], q[3]});
         if (d == 2)
            f.R = {f.R[0], f.R[1], 0, f.R[3], f.R[4], 0, 0, 0, 1};
      }
      if (config.has("max_speed")) {
         f.max_speed = config.number("max_speed");
         if (!(f.max_speed > 0.0))
            throw segue::ConfigError("max_speed", "expected a number > 0");
      }
      if (config.has("duration")) {
         f.duration = config.number("duration");
         if (!(f.duration > 0.0) || !std::isfinite(f.duration))
            throw segue::ConfigError("duration", "expected a number > 0 (s)");
      }
      return f;
   }

   // Reads and checks a model: sizes, every bump invertible (|v| slope / radius < 1), the speed
   // profile positive on a strictly increasing grid. A model that passes is a stable DS.
   static Model read_model(segue::config::Object model, bool quaternion, std::size_t dim) {
      support::check_model_tag(model, "segue.ds_diffeo/1", "type");
      const std::string g = model.string("geometry");
      if ((g == "unit_quaternion") != quaternion)
         throw segue::ConfigError("model.geometry",
                                  "the model was learned for " + g + ", but geometry is " +
                                      (quaternion ? "unit_quaternion" : "euclidean"));
      const long md = model.integer("dim");
      const long expected = quaternion ? 4 : long(dim);
      if (dim != 0 && md != expected)
         throw segue::ConfigError("model.dim", "the model was learned for dim " +
                                                   std::to_string(md) + ", but dim is " +
                                                   std::to_string(expected));
      if (quaternion ? md != 4 : (md != 2 && md != 3))
         throw segue::ConfigError("model.dim", "invalid dimension " + std::to_string(md));
      Model m;
      m.dim = quaternion ? 3 : std::size_t(md);
      m.diffeo.dim = m.dim;
      m.attractor = model.vector("attractor", quaternion ? 4 : m.dim);
      if (quaternion)
         support::normalize_unit(m.attractor, "model.attractor");
      m.max_speed = model.number("max_speed", 0.0);
      m.duration = model.number("duration", 0.0);
      if (!(m.duration >= 0.0) || !std::isfinite(m.duration))
         throw segue::ConfigError("model.duration", "expected a number >= 0 (s)");
      if (!(m.max_speed >= 0.0))
         throw segue::ConfigError("model.max_speed", "expected a number >= 0");
      const std::vector<double> radii = model.vector("radii");
      const auto                rows = [&](const char *key) {
         const auto &v = model.at(key);
         if (!v.is_array() || v.size() != radii.size())
            throw segue::ConfigError(std::string("model.") + key,
                                                    "expected " + std::to_string(radii.size()) +
                                                        " arrays (one per bump, as many as model.radii)");
         std::vector<Point> out;
         for (std::size_t k = 0; k < radii.size(); ++k) {
            const auto row = segue::config::Object::to_vector(
                               v[k], std::string("model.") + key + "[" + std::to_string(k) + "]", m.dim);
            Point p{};
            std::copy(row.begin(), row.end(), p.begin());
            out.push_back(p);
         }
         return out;
      };
      const auto centres = rows("centres"), vectors = rows("vectors");
      for (std::size_t k = 0; k < radii.size(); ++k) {
         const Bump b{centres[k], vectors[k], radii[k]};
         if (!(radii[k] > 0.0) || !std::isfinite(radii[k]))
            throw segue::ConfigError("model.radii[" + std::to_string(k) + "]",
                                     "expected a finite number > 0");
         const double stiffness = segue::ds_diffeo::bump_stiffness(b);
         if (!(stiffness < 1.0))
            throw segue::ConfigError("model.vectors[" + std::to_string(k) + "]",
                                     "the bump is not invertible (|vector| * " +
                                         std::to_string(segue::ds_diffeo::bump_slope) +
                                         " / radius = " + std::to_string(stiffness) +
                                         ", must be < 1): the DS would not be stable");
         m.diffeo.bumps.push_back(b);
      }
      const auto w = model.vector("latent_rotation", m.dim == 2 ? 1 : 3);
      if (m.dim == 2)
         m.rotation = {0.0, 0.0, w[0]};
      else
         m.rotation = {w[0], w[1], w[2]};
      segue::config::Object speed = model.object("speed");
      m.speed.log_radius = speed.vector("log_radius");
      m.speed.rate = speed.vector("rate", m.speed.log_radius.size());
      if (speed.has("interpolation")) { // absent in model files written before it (linear)
         const std::string how = speed.string("interpolation");
         if (how != "linear" && how != "harmonic")
            throw segue::ConfigError("model.speed.interpolation",
                                     "expected \"linear\" or \"harmonic\", got \"" + how + "\"");
         m.speed.harmonic = how == "harmonic";
      }
      if (speed.has("progress")) { // absent in model files written before it (the radius)
         const std::string how = speed.string("progress");
         if (how != "radius" && how != "from_start")
            throw segue::ConfigError("model.speed.progress",
                                     "expected \"radius\" or \"from_start\", got \"" + how + "\"");
         m.speed.from_start = how == "from_start";
      }
      speed.finish();
      if (m.speed.log_radius.empty())
         throw segue::ConfigError("model.speed.log_radius", "expected at least one entry");
      for (std::size_t k = 0; k < m.speed.rate.size(); ++k) {
         if (!(m.speed.rate[k] > 0.0) || !std::isfinite(m.speed.rate[k]))
            throw segue::ConfigError("model.speed.rate[" + std::to_string(k) + "]",
                                     "expected a finite rate > 0 (1/s)");
         if (k > 0 && !(m.speed.log_radius[k] > m.speed.log_radius[k - 1]))
            throw segue::ConfigError("model.speed.log_radius[" + std::to_string(k) + "]",
                                     "expected strictly increasing values");
      }
      model.ignore("fit_quality");
      model.ignore("fit_warnings");
      model.finish();
      return m;
   }

   std::string           config_text_;
   bool                  quaternion_ = false, mean_goal_ = false;
   std::size_t           d_ = 0, bumps_ = 200;
   unsigned              seed_ = 1;
   double                goal_tolerance_ = 0.1, max_speed_ = 0.0, time_scale_ = 1.0;
   double                det_floor_ = 0.002;
   int                   fit_version_ = 2;
   std::array<double, 9> R_{};
   std::array<double, 4> attractor_{};
   Quaternion            target_conj_{1.0, 0.0, 0.0, 0.0};
   Flow                  flow_;
   double                origin_ = std::numeric_limits<double>::quiet_NaN(); // see Flow::velocity
};

} // namespace

SEGUE_EXPORT_SKILLS(DsDiffeo);
