// segue.ds_lpv: a learned LPV dynamical system with a quadratic Lyapunov function (P-QLF LPV-DS,
// Figueroa & Billard 2018), fitted without an SDP solver (docs/skills.md):
//   xdot = R * sum_k gamma_k(xi) A_k xi,   xi = R^T (x - p),   A_k^T P + P A_k < 0 for every k
// so V(x) = xi^T P xi decreases along every trajectory for any convex weights gamma (GMM
// posteriors on position): globally asymptotically stable at p by construction. The output is
// a velocity (SEGUE_LEVEL_VELOCITY), saturated at max_speed (a positive scaling keeps Vdot < 0).
// Orientation variant: the same DS in the tangent space at the attractor q*,
// xi = Log(q (x) q*^-1) (world-frame rotation vector), angular velocity w = J_l(xi) * xidot.
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>
#include <segue/plugin/fit.hpp>
#include <segue/plugin/quaternion.hpp>

#include "ds_lpv/gmm.hpp"
#include "ds_lpv/lyapunov.hpp"
#include "support/config_readers.hpp"
#include "support/demonstrations.hpp"
#include "support/model_tag.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr const char *ds_lpv_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.ds_lpv config",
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
    "components": {"type": "integer", "minimum": 1, "maximum": 32,
                   "description": "fit: GMM components; default chosen in 1..10 by the rollout error on the demonstrations"},
    "seed": {"type": "integer", "minimum": 0, "default": 1},
    "goals": {"enum": ["common", "mean"], "default": "common",
              "description": "fit: demonstrations whose ends spread more than goal_tolerance are an error ('common') or fitted to one attractor at their mean end with a warning ('mean')"},
    "goal_tolerance": {"type": "number", "exclusiveMinimum": 0, "default": 0.1,
                       "description": "fit: the largest distance between two demonstrations' ends, as a fraction of the workspace diagonal"},
    "rate": {"type": "number", "exclusiveMinimum": 0,
             "description": "fit: guaranteed decay rate of V in 1/s (default 1 / demo duration)"},
    "model": {"type": "object", "description": "learned model (from segue fit)"}
  },
  "examples": [
    {"dim": 2, "attractor": [0.5, 0.2], "max_speed": 1.0},
    {"geometry": "unit_quaternion", "attractor": [1.0, 0.0, 0.0, 0.0]}
  ],
  "additionalProperties": false
})json";

using namespace segue::quaternion;

std::array<double, 9> rotation_matrix(const Quaternion &q) noexcept {
   const double w = q[0], x = q[1], y = q[2], z = q[3];
   return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
           2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
           2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

struct Model {
   std::size_t         dim = 0, components = 0;
   std::vector<double> attractor;          // position (dim) or quaternion (4)
   std::vector<double> P;                  // dim x dim, row-major
   std::vector<double> priors;             // K
   std::vector<double> means, covariances; // K x dim, K x dim x dim
   std::vector<double> A;                  // K x dim x dim
   double              max_speed = 0.0;    // 0: none
};

using segue::ds_lpv::fit_dynamics;
using segue::ds_lpv::fit_gmm;
using segue::ds_lpv::fit_lyapunov;
using segue::ds_lpv::Gmm;
using segue::ds_lpv::Matrix;
using segue::ds_lpv::posteriors;
using segue::ds_lpv::Vector;
namespace support = segue::plugin_support;

Matrix as_matrix(const double *data, std::size_t d) {
   Matrix m(d, d);
   for (std::size_t r = 0; r < d; ++r)
      for (std::size_t c = 0; c < d; ++c)
         m(Eigen::Index(r), Eigen::Index(c)) = data[r * d + c];
   return m;
}
std::vector<double> flatten(const Matrix &m) {
   std::vector<double> out;
   for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c)
         out.push_back(m(r, c));
   return out;
}

// The LPV flow in the model frame, xidot = sum_k gamma_k(xi) A_k xi, in fixed 3-stride tables
// (sized once; velocity() allocates nothing). Shared by evaluate() and the fit's validation
// rollouts, so a candidate model is judged by exactly the runtime formula.
struct Flow {
   std::size_t         d = 0, K = 0;
   std::vector<double> means, inverse_cov, A, log_norm; // 3 / 9 stride per component
   std::vector<double> log_gamma;                       // velocity()'s buffer

   explicit Flow(const Model &m) : d(m.dim), K(m.components) {
      means.assign(K * 3, 0.0);
      inverse_cov.assign(K * 9, 0.0);
      A.assign(K * 9, 0.0);
      log_norm.assign(K, 0.0);
      log_gamma.assign(K, 0.0);
      for (std::size_t k = 0; k < K; ++k) {
         const Matrix       S = as_matrix(&m.covariances[k * d * d], d);
         Eigen::LLT<Matrix> llt(S);
         const Matrix       Si = llt.solve(Matrix::Identity(Eigen::Index(d), Eigen::Index(d)));
         const Matrix       L = llt.matrixL();
         log_norm[k] = std::log(m.priors[k]) - L.diagonal().array().log().sum();
         for (std::size_t i = 0; i < d; ++i) {
            means[k * 3 + i] = m.means[k * d + i];
            for (std::size_t j = 0; j < d; ++j) {
               inverse_cov[k * 9 + i * 3 + j] = Si(Eigen::Index(i), Eigen::Index(j));
               A[k * 9 + i * 3 + j] = m.A[k * d * d + i * d + j];
            }
         }
      }
   }
   Flow() = default;

   // False when xi is too far out for the mixture weights (every log-weight -inf or NaN).
   bool velocity(const std::array<double, 3> &xi, std::array<double, 3> &xidot) noexcept {
      double top = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < K; ++k) { // gamma_k by log-sum-exp
         const double *S = &inverse_cov[k * 9];
         double        e[3], quad = 0.0;
         for (std::size_t i = 0; i < d; ++i)
            e[i] = xi[i] - means[k * 3 + i];
         for (std::size_t i = 0; i < d; ++i)
            for (std::size_t j = 0; j < d; ++j)
               quad += e[i] * S[i * 3 + j] * e[j];
         log_gamma[k] = log_norm[k] - 0.5 * quad;
         top = std::max(top, log_gamma[k]);
      }
      if (!std::isfinite(top))
         return false;
      double sum = 0.0;
      for (std::size_t k = 0; k < K; ++k)
         sum += (log_gamma[k] = std::exp(log_gamma[k] - top));
      xidot = {0.0, 0.0, 0.0};
      for (std::size_t k = 0; k < K; ++k) {
         const double  g = log_gamma[k] / sum;
         const double *Ak = &A[k * 9];
         for (std::size_t i = 0; i < d; ++i)
            for (std::size_t j = 0; j < d; ++j)
               xidot[i] += g * Ak[i * 3 + j] * xi[j];
      }
      return true;
   }
};

// Validation of a candidate model on its own demonstrations (model frame): RK4 rollouts of the
// runtime flow (speed-saturated) from every demo start for 5x the longest demo, scored by the
// mean distance of the demo samples to the rollout path / workspace size; a candidate that does
// not reach 1e-4 of the size from every demo start and from 10 random starts (uniform in
// +- 0.75 x size) is ranked after every one that does.
struct Validation {
   double      reproduction = 0.0, score = 0.0, final_demo = 0.0, final_random = 0.0;
   double      worst = 0.0; // the worst demo's reproduction (/ size)
   std::size_t worst_demo = 0, random_converged = 0, random_starts = 10;
};
Validation validate(const Model                                           &m,
                    const std::vector<std::vector<std::array<double, 3>>> &paths,
                    std::span<const segue::Demonstration>                  demos,
                    unsigned                                               seed) {
   Flow              flow(m);
   const std::size_t d = m.dim;
   double            size = 0.0, longest = 0.0;
   {
      std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (const auto &p : paths)
         for (const auto &x : p)
            for (std::size_t c = 0; c < d; ++c) {
               lo[c] = std::min(lo[c], x[c]);
               hi[c] = std::max(hi[c], x[c]);
            }
      for (std::size_t c = 0; c < d; ++c)
         size += (hi[c] - lo[c]) * (hi[c] - lo[c]);
      size = std::max(std::sqrt(size), 1e-12);
      for (const auto &demo : demos)
         longest = std::max(longest, demo.duration());
   }
   const std::size_t steps = 1000;
   const double      dt = 5.0 * longest / double(steps);
   const auto        field = [&](const std::array<double, 3> &x, std::array<double, 3> &v) {
      if (!flow.velocity(x, v))
         return false;
      double speed = 0.0;
      for (std::size_t c = 0; c < d; ++c)
         speed += v[c] * v[c];
      speed = std::sqrt(speed);
      if (m.max_speed > 0.0 && speed > m.max_speed)
         for (std::size_t c = 0; c < d; ++c)
            v[c] *= m.max_speed / speed;
      return std::isfinite(speed);
   };
   // The rollout from x0 into `path`; false if it failed or ended farther than 1e-4 x size.
   std::vector<std::array<double, 3>> path(steps + 1);
   double                             last_final = 0.0;
   const auto                         rollout = [&](std::array<double, 3> x) {
      std::array<double, 3> k1, k2, k3, k4, y;
      path[0] = x;
      for (std::size_t n = 1; n <= steps; ++n) {
         const auto at = [&](const std::array<double, 3> &k, double h) {
            for (std::size_t c = 0; c < 3; ++c)
               y[c] = x[c] + h * k[c];
            return y;
         };
         if (!field(x, k1) || !field(at(k1, 0.5 * dt), k2) || !field(at(k2, 0.5 * dt), k3) ||
             !field(at(k3, dt), k4))
            return false;
         for (std::size_t c = 0; c < 3; ++c)
            x[c] += dt / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
         path[n] = x;
      }
      double r = 0.0;
      for (std::size_t c = 0; c < d; ++c)
         r += x[c] * x[c];
      last_final = std::sqrt(r) / size;
      return std::sqrt(r) <= 1e-4 * size;
   };
   Validation  v;
   bool        converged = true;
   std::size_t count = 0;
   for (std::size_t n = 0; n < paths.size(); ++n) {
      const auto &p = paths[n];
      converged = rollout(p.front()) && converged;
      v.final_demo = std::max(v.final_demo, last_final);
      double sum = 0.0;
      for (const auto &x : p) {
         double best = 1e300;
         for (const auto &y : path) {
            double e = 0.0;
            for (std::size_t c = 0; c < d; ++c)
               e += (x[c] - y[c]) * (x[c] - y[c]);
            best = std::min(best, e);
         }
         sum += std::sqrt(best);
         ++count;
      }
      v.reproduction += sum;
      if (sum / double(p.size()) / size > v.worst) {
         v.worst = sum / double(p.size()) / size;
         v.worst_demo = demos[n].index;
      }
   }
   v.reproduction /= double(count) * size;
   std::mt19937                           rng(seed + 12345u);
   std::uniform_real_distribution<double> u(-0.75, 0.75);
   for (int n = 0; n < 10; ++n) {
      std::array<double, 3> x0{};
      for (std::size_t c = 0; c < d; ++c)
         x0[c] = u(rng) * size;
      const bool reached = rollout(x0);
      converged = reached && converged;
      v.random_converged += reached ? 1 : 0;
      v.final_random = std::max(v.final_random, last_final);
   }
   v.score = v.reproduction + (converged ? 0.0 : 1e3);
   return v;
}

class DsLpv final : public segue::Skill, public segue::Fittable {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.ds_lpv",
       "Learned stable LPV-DS",
       "1.0.0",
       "Segue",
       "LPV dynamical system xdot = sum_k gamma_k(x) A_k (x - x*) with a quadratic Lyapunov "
       "function, learned from demonstrations (segue.fit/1); globally asymptotically stable; "
       "position (R^2, R^3) or unit-quaternion orientation; velocity output.",
       ds_lpv_schema,
       ""};
   static constexpr segue_channel_t channels[] = {segue::channel(
       "state", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_VELOCITY)};

   explicit DsLpv(std::string_view config_json) : config_text_(config_json) {
      configure(config_json);
      resolve_channel(0, quaternion_ ? SEGUE_GEOMETRY_UNIT_QUATERNION : SEGUE_GEOMETRY_EUCLIDEAN,
                      quaternion_ ? 4u : static_cast<uint32_t>(d_));
   }

   segue_status_t evaluate(const segue::State &state,
                           double,
                           std::span<double> out,
                           segue::ErrorSink &err) override {
      const auto            in = input(state, 0);
      std::array<double, 3> world{}, xi{}, v{};
      if (quaternion_) {
         Quaternion   q{in[0], in[1], in[2], in[3]};
         const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
         if (!(n > 1e-9) || !std::isfinite(n))
            return err.fail(SEGUE_ERR_INVALID_ARGUMENT,
                            "segue.ds_lpv: the orientation state is not a quaternion (norm %g)", n);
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
      std::array<double, 3> xidot{};
      if (!flow_.velocity(xi, xidot))
         return err.fail(SEGUE_ERR_NUMERICAL,
                         "segue.ds_lpv: state too far out (%g) for the mixture weights", xi[0]);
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
         const auto cross = [](const std::array<double, 3> &p, const std::array<double, 3> &q) {
            return std::array<double, 3>{p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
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
         return err.fail(SEGUE_ERR_NUMERICAL, "segue.ds_lpv: state out of range (speed overflow)");
      const double scale = (max_speed_ > 0.0 && speed > max_speed_) ? max_speed_ / speed : 1.0;
      for (std::size_t i = 0; i < d_; ++i)
         out[i] = v[i] * scale;
      return SEGUE_OK;
   }

   const void *extension(std::string_view id) const noexcept override {
      return id == SEGUE_FIT_EXTENSION_ID ? segue::fit_extension() : nullptr;
   }

   std::string fit(std::span<const segue::Demonstration> demos) override {
      std::vector<std::string>       warnings;
      const Samples                  data = model_frame_samples(demos, warnings);
      const std::vector<std::size_t> candidates = candidate_components(demos, data.total);
      // Keep at most ~3000 samples (evenly strided) for speed.
      const std::size_t stride = std::max<std::size_t>(1, data.total / 3000);
      Matrix            Xs((data.total + stride - 1) / stride, d_), Xds(Xs.rows(), d_);
      for (Eigen::Index i = 0; i < Xs.rows(); ++i) {
         Xs.row(i) = data.X.row(i * Eigen::Index(stride));
         Xds.row(i) = data.Xdot.row(i * Eigen::Index(stride));
      }
      const double   eps = 0.5 * (rate_ > 0.0 ? rate_ : 1.0 / data.duration);
      Validation     validation;
      const Model    best = best_model(data, Xs, Xds, candidates, eps, demos, validation);
      nlohmann::json config = nlohmann::json::parse(config_text_);
      config["model"] = model_json(best, data, eps, validation, warnings);
      const std::string text = config.dump();
      configure(text); // re-checks stability; throws ConfigError (-> NUMERICAL) otherwise
      config_text_ = text;
      return text;
   }

 private:
   // The demonstrations in the model frame (attractor at the origin): per demo its path, and
   // every sample with its velocity (central differences) as rows of X and Xdot.
   struct Samples {
      std::vector<std::vector<std::array<double, 3>>> paths;
      Quaternion            goal{1.0, 0.0, 0.0, 0.0}; // orientation: the first demo's last sample
      std::array<double, 3> end{};                    // position: the mean last sample
      double                duration = 0.0;           // mean
      std::size_t           total = 0;
      Matrix                X, Xdot;
      double                max_speed = 0.0;
   };
   Samples model_frame_samples(std::span<const segue::Demonstration> demos,
                               std::vector<std::string>             &warnings) const {
      const std::size_t d = d_;
      Samples           out;
      for (const auto &demo : demos) {
         out.duration += demo.duration() / double(demos.size());
         out.total += demo.size();
         const auto last = demo.sample(demo.size() - 1);
         if (quaternion_) {
            support::check_unit_quaternions(demo, "state");
            if (demo.index == demos[0].index)
               out.goal = {last[0], last[1], last[2], last[3]};
         } else {
            for (std::size_t i = 0; i < d; ++i)
               out.end[i] += last[i] / double(demos.size());
         }
      }
      out.X.resize(Eigen::Index(out.total), Eigen::Index(d));
      out.Xdot.resize(Eigen::Index(out.total), Eigen::Index(d));
      Eigen::Index row = 0;
      for (const auto &demo : demos) {
         std::vector<std::array<double, 3>> xs(demo.size());
         for (std::size_t i = 0; i < demo.size(); ++i) {
            const auto s = demo.sample(i);
            if (quaternion_)
               xs[i] = rotation_log(multiply({s[0], s[1], s[2], s[3]}, conjugate(out.goal)));
            else
               for (std::size_t c = 0; c < d; ++c)
                  xs[i][c] = s[c] - out.end[c];
         }
         out.paths.push_back(xs);
         for (std::size_t i = 0; i < demo.size(); ++i) {
            const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == demo.size() ? i : i + 1;
            const double      dt = demo.time[b] - demo.time[a];
            double            speed = 0.0;
            for (std::size_t c = 0; c < d; ++c) {
               out.X(row, Eigen::Index(c)) = xs[i][c];
               out.Xdot(row, Eigen::Index(c)) = (xs[b][c] - xs[a][c]) / dt;
               speed += out.Xdot(row, Eigen::Index(c)) * out.Xdot(row, Eigen::Index(c));
            }
            out.max_speed = std::max(out.max_speed, std::sqrt(speed));
            ++row;
         }
      }
      // One attractor for all: the ends must agree (or the user chose their mean).
      std::array<double, 3>              lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      std::vector<std::array<double, 3>> ends;
      for (const auto &p : out.paths) {
         ends.push_back(p.back());
         for (const auto &x : p)
            for (std::size_t c = 0; c < d; ++c) {
               lo[c] = std::min(lo[c], x[c]);
               hi[c] = std::max(hi[c], x[c]);
            }
      }
      double size = 0.0;
      for (std::size_t c = 0; c < d; ++c)
         size += (hi[c] - lo[c]) * (hi[c] - lo[c]);
      const std::string spread = support::goal_spread_problem(
          ends, d, std::max(std::sqrt(size), 1e-12), goal_tolerance_, quaternion_, demos);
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

   // Candidate numbers of components: the configured one, or 1..10 (as many as the samples
   // allow), each judged by its rollout error on the demonstrations (validate()).
   std::vector<std::size_t> candidate_components(std::span<const segue::Demonstration> demos,
                                                 std::size_t total) const {
      const std::size_t        d = d_;
      std::vector<std::size_t> candidates;
      for (std::size_t k = components_ > 0 ? components_ : 1;
           k <= (components_ > 0 ? components_ : 10); ++k)
         if (total >= 2 * k * (d + 1))
            candidates.push_back(k);
      if (candidates.empty())
         throw segue::DemonstrationError::at(
             demos[0].index, std::to_string(total) +
                                 " samples in all demonstrations, the model "
                                 "needs at least " +
                                 std::to_string(2 * (components_ > 0 ? components_ : 1) * (d + 1)) +
                                 " (2 (dim + 1) per component)");
      return candidates;
   }

   // One GMM per candidate K on the samples Xs, plus the background component (far field): mean
   // at the attractor, covariance (4 x size)^2 I, prior 1e-3, A = -kappa I (stable in any
   // metric). Where the data components have a weight it has almost none; far from the
   // demonstrations it takes over and goes straight to the attractor (instead of the slow spiral
   // a learned rotational A_k would extrapolate).
   std::vector<Gmm> mixtures(const Matrix &Xs, const std::vector<std::size_t> &candidates) const {
      const std::size_t d = d_;
      double            size = 0.0;
      for (Eigen::Index c = 0; c < Eigen::Index(d); ++c) {
         const double r = Xs.col(c).maxCoeff() - Xs.col(c).minCoeff();
         size += r * r;
      }
      size = std::sqrt(size) + 1e-12;
      std::vector<Gmm> gmms;
      for (const std::size_t K : candidates) {
         Gmm g = fit_gmm(Xs, K, seed_);
         g.priors.push_back(1e-3);
         g.means.push_back(Vector::Zero(Eigen::Index(d)));
         g.covariances.push_back(Matrix::Identity(Eigen::Index(d), Eigen::Index(d)) *
                                 (16.0 * size * size));
         gmms.push_back(g);
      }
      return gmms;
   }

   // Candidates: P from the CLF-DM cost or from the margin cost (fit_lyapunov), the fit's error
   // in the whitened (P) or the Euclidean metric, and K; the best validated one wins.
   Model best_model(const Samples                        &data,
                    const Matrix                         &Xs,
                    const Matrix                         &Xds,
                    const std::vector<std::size_t>       &candidates,
                    double                                eps,
                    std::span<const segue::Demonstration> demos,
                    Validation                           &best_validation) const {
      const std::size_t      d = d_;
      const double           kappa = 2.0 / data.duration; // the background's rate
      const std::vector<Gmm> gmms = mixtures(Xs, candidates);
      std::vector<Matrix>    Hs;
      for (const Gmm &g : gmms)
         Hs.push_back(posteriors(g, Xs));
      Model        best;
      double       best_score = std::numeric_limits<double>::infinity();
      const Matrix I = Matrix::Identity(Eigen::Index(d), Eigen::Index(d));
      for (const int p_cost : {0, 1}) {
         const Matrix                          P = fit_lyapunov(Xs, Xds, eps, p_cost);
         Eigen::SelfAdjointEigenSolver<Matrix> es(P);
         const Matrix P_half = es.operatorSqrt(), P_half_inv = es.operatorInverseSqrt();
         const Matrix Z = Xs * P_half, Zdot = Xds * P_half; // rows: (P^1/2 x)^T (P symmetric)
         for (const bool euclidean : {false, true}) {
            const Matrix metric = euclidean ? Matrix(P.inverse()) : I;
            for (std::size_t c = 0; c < candidates.size(); ++c) {
               const std::size_t K = candidates[c];
               const Gmm        &gmm = gmms[c];
               // The background's fixed part -kappa h_bg z moves to the target.
               const Matrix target =
                   Zdot +
                   kappa * (Z.array().colwise() * Hs[c].col(Eigen::Index(K)).array()).matrix();
               const std::vector<Matrix> At =
                   fit_dynamics(Z, target, Hs[c].leftCols(Eigen::Index(K)), metric, eps, 2000);
               Model m;
               m.dim = d;
               m.components = K + 1;
               m.P = flatten(P);
               m.max_speed = 1.5 * data.max_speed;
               for (std::size_t k = 0; k <= K; ++k) {
                  m.priors.push_back(gmm.priors[k]);
                  m.means.insert(m.means.end(), gmm.means[k].data(), gmm.means[k].data() + d);
                  const auto S = flatten(gmm.covariances[k]);
                  m.covariances.insert(m.covariances.end(), S.begin(), S.end());
                  const auto A = k < K ? flatten(P_half_inv * At[k] * P_half) // P^-1/2 A~_k P^1/2
                                       : flatten(-kappa * I);
                  m.A.insert(m.A.end(), A.begin(), A.end());
               }
               const Validation v = validate(m, data.paths, demos, seed_);
               if (v.score < best_score) {
                  best_score = v.score;
                  best_validation = v;
                  best = std::move(m);
               }
            }
         }
      }
      return best;
   }

   // The model file's "model" object (the tag under "type", as it always was).
   nlohmann::json model_json(const Model                    &best,
                             const Samples                  &data,
                             double                          eps,
                             const Validation               &v,
                             const std::vector<std::string> &warnings) const {
      const double      best_error = v.reproduction;
      const std::size_t d = d_;
      nlohmann::json    model;
      model["type"] = "segue.ds_lpv/1";
      model["geometry"] = quaternion_ ? "unit_quaternion" : "euclidean";
      model["dim"] = quaternion_ ? 4 : d;
      model["attractor"] = quaternion_
                               ? std::vector<double>(data.goal.begin(), data.goal.end())
                               : std::vector<double>(data.end.begin(), data.end.begin() + long(d));
      model["P"] = best.P;
      model["max_speed"] = best.max_speed;
      model["rate"] = 2.0 * eps;
      model["training_reproduction"] = best_error;
      nlohmann::json priors = nlohmann::json::array(), means = nlohmann::json::array(),
                     covs = nlohmann::json::array(), A = nlohmann::json::array();
      for (std::size_t k = 0; k < best.components; ++k) {
         priors.push_back(best.priors[k]);
         means.push_back(std::vector<double>(best.means.begin() + long(k * d),
                                             best.means.begin() + long((k + 1) * d)));
         covs.push_back(std::vector<double>(best.covariances.begin() + long(k * d * d),
                                            best.covariances.begin() + long((k + 1) * d * d)));
         A.push_back(std::vector<double>(best.A.begin() + long(k * d * d),
                                         best.A.begin() + long((k + 1) * d * d)));
      }
      model["priors"] = priors;
      model["means"] = means;
      model["covariances"] = covs;
      model["A"] = A;
      model["fit_quality"] = {
          {"reproduction_percent", 100.0 * v.reproduction},
          {"worst_demo", v.worst_demo},
          {"worst_demo_reproduction_percent", 100.0 * v.worst},
          {"random_starts", v.random_starts},
          {"random_starts_converged", v.random_converged},
          {"worst_final_distance_percent", 100.0 * std::max(v.final_demo, v.final_random)},
          {"measure", "rollouts from each demo start for 5x the longest duration: mean distance "
                      "of its samples to the rollout, % of the workspace diagonal; random starts "
                      "uniform in +-0.75 x the workspace about the attractor, converged within "
                      "1e-4 of the workspace"}};
      if (!warnings.empty())
         model["fit_warnings"] = warnings;
      return model;
   }

   // Parses and checks the whole config first, then commits: a failed fit keeps the old model.
   void configure(std::string_view text) {
      const nlohmann::json  json = segue::config::Object::parse(text);
      segue::config::Object config(json, "");
      const bool            quaternion = support::unit_quaternion_geometry(config);
      std::size_t           d = support::ds_dim(config, quaternion);
      const std::size_t     components =
          std::size_t(support::integer_in(config, "components", 0, 1, 32));
      const unsigned seed = unsigned(support::integer_in(config, "seed", 1, 0, 1L << 31));
      double         rate = 0.0;
      if (config.has("rate")) {
         rate = config.number("rate");
         if (!(rate > 0.0))
            throw segue::ConfigError("rate", "expected a number > 0 (1/s)");
      }
      bool mean_goal = false;
      if (config.has("goals")) {
         const std::string g = config.string("goals");
         if (g != "common" && g != "mean")
            throw segue::ConfigError("goals", "expected \"common\" or \"mean\", got \"" + g + "\"");
         mean_goal = g == "mean";
      }
      const double tolerance = support::number_in(config, "goal_tolerance", 0.1, 1e-9, 1e9);
      const Model  m = config.has("model") ? read_model(config.object("model"), quaternion, d)
                                           : untrained_model(quaternion, d);
      d = m.dim;
      const Frame frame = read_frame(config, m, quaternion);
      config.ignore("model");
      config.finish();
      mean_goal_ = mean_goal;
      goal_tolerance_ = tolerance;

      // Commit: runtime tables in a fixed 3-stride layout.
      quaternion_ = quaternion;
      d_ = d;
      K_ = m.components;
      components_ = components;
      seed_ = seed;
      rate_ = rate;
      max_speed_ = frame.max_speed;
      R_ = frame.R;
      attractor_.fill(0.0);
      for (std::size_t i = 0; i < frame.attractor.size() && i < 4; ++i)
         attractor_[i] = frame.attractor[i];
      target_conj_ = conjugate({attractor_[0], attractor_[1], attractor_[2], attractor_[3]});
      flow_ = Flow(m);
   }

   // Untrained: xdot = -(x - x*) (one component, P = I / d).
   static Model untrained_model(bool quaternion, std::size_t d) {
      if (d == 0)
         throw segue::ConfigError("dim", "missing: give dim 2 or 3 (or a learned model)");
      Model m;
      m.dim = d;
      m.components = 1;
      m.attractor.assign(quaternion ? 4 : d, 0.0);
      if (quaternion)
         m.attractor[0] = 1.0;
      m.P = flatten(Matrix::Identity(d, d) / double(d));
      m.priors = {1.0};
      m.means.assign(d, 0.0);
      m.covariances = flatten(Matrix::Identity(d, d));
      m.A = flatten(-Matrix::Identity(d, d));
      return m;
   }

   // Where the DS runs: the attractor, the frame's rotation (3-stride) and the speed limit, each
   // the model's unless the config moves it.
   struct Frame {
      std::vector<double>   attractor;
      std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};
      double                max_speed = 0.0;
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
         if (d == 2) // keep the 2 x 2 block in the 3-stride layout
            f.R = {f.R[0], f.R[1], 0, f.R[3], f.R[4], 0, 0, 0, 1};
      }
      if (config.has("max_speed")) {
         f.max_speed = config.number("max_speed");
         if (!(f.max_speed > 0.0))
            throw segue::ConfigError("max_speed", "expected a number > 0");
      }
      return f;
   }

   // Reads and checks a model: sizes, SPD covariances and P, and A_k^T P + P A_k < 0.
   static Model read_model(segue::config::Object model, bool quaternion, std::size_t dim) {
      support::check_model_tag(model, "segue.ds_lpv/1", "type");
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
      m.attractor = model.vector("attractor", quaternion ? 4 : m.dim);
      if (quaternion)
         support::normalize_unit(m.attractor, "model.attractor");
      m.P = model.vector("P", m.dim * m.dim);
      m.max_speed = model.number("max_speed", 0.0);
      if (m.max_speed < 0.0)
         throw segue::ConfigError("model.max_speed", "expected a number >= 0");
      model.ignore("rate");
      model.ignore("training_reproduction");
      model.ignore("fit_quality");
      model.ignore("fit_warnings");
      read_components(model, m);
      model.finish();
      check_stable(m);
      return m;
   }

   // The mixture and the A_k: priors, then one array per component of means, covariances, A.
   static void read_components(segue::config::Object &model, Model &m) {
      const std::size_t d = m.dim;
      m.priors = model.vector("priors");
      m.components = m.priors.size();
      if (m.components < 1 || m.components > 64)
         throw segue::ConfigError("model.priors", "expected 1 to 64 component weights");
      for (std::size_t k = 0; k < m.components; ++k)
         if (!(m.priors[k] > 0.0))
            throw segue::ConfigError("model.priors[" + std::to_string(k) + "]",
                                     "expected a weight > 0");
      const auto list = [&](const char *key, std::size_t per) {
         const auto &v = model.at(key);
         if (!v.is_array() || v.size() != m.components)
            throw segue::ConfigError(std::string("model.") + key,
                                     "expected " + std::to_string(m.components) +
                                         " arrays (one per component)");
         std::vector<double> out;
         for (std::size_t k = 0; k < m.components; ++k) {
            const auto row = segue::config::Object::to_vector(
                v[k], std::string("model.") + key + "[" + std::to_string(k) + "]", per);
            out.insert(out.end(), row.begin(), row.end());
         }
         return out;
      };
      m.means = list("means", d);
      m.covariances = list("covariances", d * d);
      m.A = list("A", d * d);
   }

   // SPD P and covariances, and A_k^T P + P A_k < 0 for every k (stable by construction).
   static void check_stable(const Model &m) {
      const std::size_t d = m.dim;
      const Matrix      P = as_matrix(m.P.data(), d);
      if ((P - P.transpose()).norm() > 1e-9 * (1.0 + P.norm()) ||
          Eigen::SelfAdjointEigenSolver<Matrix>(P).eigenvalues().minCoeff() <= 0.0)
         throw segue::ConfigError("model.P", "expected a symmetric positive definite matrix");
      for (std::size_t k = 0; k < m.components; ++k) {
         const Matrix S = as_matrix(&m.covariances[k * d * d], d);
         if ((S - S.transpose()).norm() > 1e-9 * (1.0 + S.norm()) ||
             Eigen::SelfAdjointEigenSolver<Matrix>(S).eigenvalues().minCoeff() <= 0.0)
            throw segue::ConfigError("model.covariances[" + std::to_string(k) + "]",
                                     "expected a symmetric positive definite matrix");
         const Matrix A = as_matrix(&m.A[k * d * d], d);
         const Matrix Q = A.transpose() * P + P * A;
         const double top = Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (Q + Q.transpose()))
                                .eigenvalues()
                                .maxCoeff();
         if (!(top < 0.0))
            throw segue::ConfigError("model.A[" + std::to_string(k) + "]",
                                     "not stable in the Lyapunov metric P (largest eigenvalue of "
                                     "A^T P + P A is " +
                                         std::to_string(top) + ", must be < 0)");
      }
   }

   std::string           config_text_;
   bool                  quaternion_ = false;
   std::size_t           d_ = 0, K_ = 0, components_ = 0; // 0: chosen by validation
   unsigned              seed_ = 1;
   double                rate_ = 0.0, max_speed_ = 0.0, goal_tolerance_ = 0.1;
   bool                  mean_goal_ = false;
   std::array<double, 9> R_{};
   std::array<double, 4> attractor_{};
   Quaternion            target_conj_{1.0, 0.0, 0.0, 0.0};
   Flow                  flow_; // runtime tables of the model
};

} // namespace

SEGUE_EXPORT_SKILLS(DsLpv);
