// segue.dmp: discrete dynamic movement primitive (Ijspeert et al., Neural Computation 2013) on R^n.
//   tau z' = alpha_z (beta_z (g - y) - z) + f(x),   tau y' = z,   tau x' = -alpha_x x,  x(0) = 1
//   f(x) = (sum_i psi_i w_i / sum_i psi_i) x a,  psi_i = exp(-h_i (x - c_i)^2)
// with the amplitude a = g - y0 ("goal_offset"), 1 ("none"), or 1 plus the moving-target term
// -alpha_z beta_z (g - y0) x of Hoffmann et al. 2009 ("hoffmann").
// Target level: the output is y(t) at t = phase * horizon * tau. The DMP is a fixed ODE once the
// config (start, goal, duration) is known, so create() integrates it once in normalised time
// u = t / tau (RK4 on the sub-step grid, x(u) analytic) into a rollout table (y, dy/du, d2y/du2 at
// up to 2049 grid points); evaluate() is a quintic Hermite interpolation in that table: O(dim),
// allocation-free, independent of the order of the phases (a backward jump costs the same).
// Learning: locally weighted regression per basis and dimension (ridge-regularised), pooled over
// all demonstrations, each with its own tau, y0 and g.
// Orientation (Ude et al., ICRA 2014), "geometry": "unit_quaternion":
//   tau eta' = alpha_z (beta_z 2 log(g (x) q^-1) - eta) + f(x),  q <- Exp(eta dt / tau) (x) q
// with the same closed-form canonical phase x(u) (so a position and an orientation DMP evaluated
// at the same host phase share x exactly), integrated by symplectic Euler on the same grid; the
// table holds q, eta and eta', interpolated as q = Exp(r(u)) (x) q_i with r quintic Hermite.
// Opt-in "phase_stopping" (Ijspeert 2013's phase stopping, as a time scaling): the DMP keeps its own
// time u, advanced by (dt / tau) / (1 + phase_stopping e^2) per call with e the tracking error, and
// ignores the host's phase (own_clock).
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>
#include <segue/plugin/fit.hpp>
#include <segue/plugin/quaternion.hpp>

#include "dmp/lwr.hpp"
#include "support/config_readers.hpp"
#include "support/demonstrations.hpp"
#include "support/model_tag.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr const char *dmp_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.dmp config",
  "type": "object",
  "properties": {
    "geometry": {"enum": ["euclidean", "unit_quaternion"], "default": "euclidean"},
    "dim": {"type": "integer", "minimum": 1, "maximum": 64,
            "description": "dimension; optional when a model is given"},
    "duration": {"type": "number", "exclusiveMinimum": 0,
                 "description": "tau [s]; default the model's (mean demo duration) or 1"},
    "horizon": {"type": "number", "minimum": 1, "maximum": 10, "default": 1,
                "description": "phase 0..1 covers t in [0, horizon * tau] (e.g. 3 to settle)"},
    "substep": {"type": "number", "minimum": 1e-4, "maximum": 0.05, "default": 0.002,
                "description": "integration sub-step h as a fraction of tau"},
    "kernels": {"type": "integer", "minimum": 2, "maximum": 200, "default": 30},
    "alpha_z": {"type": "number", "exclusiveMinimum": 0, "default": 25},
    "beta_z": {"type": "number", "exclusiveMinimum": 0, "description": "default alpha_z / 4"},
    "alpha_x": {"type": "number", "exclusiveMinimum": 0, "description": "default alpha_z / 3"},
    "ridge": {"type": "number", "minimum": 0, "default": 1e-6},
    "samples": {"type": "integer", "minimum": 10, "maximum": 100000, "default": 200,
                "description": "resampled points per demonstration when fitting"},
    "smoothing": {"type": "integer", "minimum": 0, "maximum": 50, "default": 3,
                  "description": "moving-average half-width (samples) before differentiating"},
    "scaling": {"enum": ["hoffmann", "goal_offset", "none"], "default": "hoffmann",
                "description": "forcing amplitude: x (g - y0) (Ijspeert 2013), x (no scaling), or x with the moving target -alpha_z beta_z (g - y0) x (Hoffmann 2009)"},
    "start": {"type": "array", "items": {"type": "number"},
              "description": "y0 (default: the model's mean start, or zeros)"},
    "goal": {"type": "array", "items": {"type": "number"},
             "description": "g (default: the model's mean goal, or zeros)"},
    "phase_stopping": {"type": "number", "exclusiveMinimum": 0,
                       "description": "opt-in: the DMP runs on its own clock, slowed by the tracking error e (the measured point's distance from the previous output; quaternions: the angle): du = (dt / tau) / (1 + phase_stopping * e^2); the host's phase is ignored"},
    "model": {"type": "object", "description": "learned model (from segue fit)"}
  },
  "examples": [
    {"dim": 2, "duration": 1.5, "horizon": 3, "start": [0.0, 0.0], "goal": [0.4, -0.2]},
    {"geometry": "unit_quaternion", "horizon": 3, "start": [1.0, 0.0, 0.0, 0.0],
     "goal": [0.0, 0.0, 0.0, 1.0]}
  ],
  "additionalProperties": false
})json";

using namespace segue::quaternion;
namespace support = segue::plugin_support;

class Dmp final : public segue::Skill, public segue::Fittable {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.dmp",
       "Dynamic movement primitive",
       "1.0.0",
       "Segue",
       "Discrete DMP (Ijspeert 2013): desired point y(t) at t = phase * horizon * tau, integrated "
       "internally; learned LWR forcing term, goal and duration adaptation.",
       dmp_schema,
       ""};
   static constexpr segue_channel_t channels[] = {segue::channel(
       "trajectory", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit Dmp(std::string_view config_json) : config_text_(config_json) {
      configure(config_json);
      resolve_channel(0, quaternion_ ? SEGUE_GEOMETRY_UNIT_QUATERNION : SEGUE_GEOMETRY_EUCLIDEAN,
                      static_cast<uint32_t>(dim_));
   }

   segue_status_t evaluate(const segue::State &state,
                           double              phase,
                           std::span<double>   out,
                           segue::ErrorSink &) override {
      const double u = stopping_ > 0.0 ? own_clock(state) : std::clamp(phase, 0.0, 1.0) * horizon_;
      at(u, out);
      if (stopping_ > 0.0) {
         std::copy(out.begin(), out.begin() + std::ptrdiff_t(previous_.size()), previous_.begin());
         has_previous_ = true;
      }
      return SEGUE_OK;
   }

   // Phase stopping (docs/skills.md, segue.dmp): the DMP's time u (in units of tau) advances by
   // (dt / tau) / (1 + phase_stopping e^2) per call, e the distance from the measured point to the
   // previous output (quaternions: the rotation angle between them); 0 on the first call after
   // create or reset. The whole system is slowed (its time scaled): the path stays the rollout's.
   double own_clock(const segue::State &state) noexcept {
      double e2 = 0.0;
      if (has_previous_ && state.values.size() >= previous_.size()) {
         if (!quaternion_) {
            for (std::size_t k = 0; k < previous_.size(); ++k) {
               const double d = state.values[k] - previous_[k];
               e2 += d * d;
            }
         } else {
            double d = 0.0;
            for (std::size_t k = 0; k < 4; ++k)
               d += state.values[k] * previous_[k];
            const double angle = 2.0 * std::acos(std::min(1.0, std::abs(d)));
            e2 = angle * angle;
         }
      }
      const double dt = state.dt > 0.0 && std::isfinite(state.dt) ? state.dt : 0.0;
      const double step = dt / tau_ / (1.0 + stopping_ * (std::isfinite(e2) ? e2 : 1e300));
      clock_ = std::min(horizon_, clock_ + step);
      return clock_;
   }

   // The rollout table at u: row i is u = i * du_; the quintic Hermite basis on s in [0, 1].
   void at(double u, std::span<double> out) const noexcept {
      const double cell = u / du_;
      std::size_t  i = std::min(std::size_t(cell), rows_ - 2);
      const double s = std::clamp(cell - double(i), 0.0, 1.0);
      const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
      const double h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
                   h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
                   h2 = 0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
                   h3 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5, h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
                   h5 = 0.5 * (s3 - 2.0 * s4 + s5);
      const double      c1 = h1 * du_, c2 = h2 * du_ * du_, c4 = h4 * du_, c5 = h5 * du_ * du_;
      const std::size_t F = dof_, W = row_width_;
      const double     *a = &table_[i * W], *b = &table_[(i + 1) * W];
      if (!quaternion_) { // row: y (F), dy/du (F), d2y/du2 (F)
         for (std::size_t k = 0; k < F; ++k)
            out[k] = h0 * a[k] + c1 * a[F + k] + c2 * a[2 * F + k] + h3 * b[k] + c4 * b[F + k] +
                     c5 * b[2 * F + k];
         return;
      }
      // Row: q (4), eta (3), deta/du (3), r = 2 log(q_{i+1} (x) q_i^-1) (3).
      std::array<double, 3> r{};
      for (std::size_t k = 0; k < 3; ++k)
         r[k] = c1 * a[4 + k] + c2 * a[7 + k] + h3 * a[10 + k] + c4 * b[4 + k] + c5 * b[7 + k];
      const Quaternion q = normalized(multiply(rotation_exp(r), {a[0], a[1], a[2], a[3]}));
      std::copy(q.begin(), q.end(), out.begin());
   }

   // Without phase_stopping the output is a function of the phase; with it, the clock restarts.
   void reset() override {
      clock_ = 0.0;
      has_previous_ = false;
   }

   const void *extension(std::string_view id) const noexcept override {
      return id == SEGUE_FIT_EXTENSION_ID ? segue::fit_extension() : nullptr;
   }

   // A DMP starts and ends at rest (ydot = 0 at x = 1 and at the goal): a demonstration whose
   // mean speed over its first or last 5 % (the displacement over that window, so sample noise
   // does not count) is above 5 % of its top speed is reproduced from and to rest anyway, so the
   // fit says so (one warning per demonstration and end). Y: the resampled rows, V: velocities.
   void rest_warnings(const segue::Demonstration &demo,
                      const std::vector<double>  &Y,
                      const std::vector<double>  &V,
                      double                      dt,
                      std::vector<std::string>   &warnings) const {
      const std::size_t n = samples_, F = dof_, D = dim_, m = std::max<std::size_t>(3, n / 20);
      double            top = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
         double s = 0.0;
         for (std::size_t d = 0; d < F; ++d)
            s += V[j * F + d] * V[j * F + d];
         top = std::max(top, std::sqrt(s));
      }
      for (const bool at_start : {true, false}) {
         const std::size_t a = at_start ? 0 : n - 1 - m, b = at_start ? m : n - 1;
         double            step = 0.0;
         if (quaternion_) {
            const auto r = rotation_log(multiply(row(Y, b), conjugate(row(Y, a))));
            step = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
         } else {
            for (std::size_t d = 0; d < D; ++d)
               step += (Y[b * D + d] - Y[a * D + d]) * (Y[b * D + d] - Y[a * D + d]);
            step = std::sqrt(step);
         }
         const double v = step / (double(m) * dt);
         if (top > 0.0 && v > 0.05 * top) {
            char text[256];
            std::snprintf(text, sizeof text,
                          "demos[%zu]: does not %s at rest (mean speed %.3g over its %s 5 %%, "
                          "%.0f %% of its top speed); the DMP %s at rest, so its reproduction "
                          "differs there",
                          demo.index, at_start ? "start" : "end", v, at_start ? "first" : "last",
                          100.0 * v / top, at_start ? "starts" : "ends");
            warnings.emplace_back(text);
         }
      }
   }

   std::string fit(std::span<const segue::Demonstration> demos) override {
      const std::size_t        n = samples_, K = kernels_, D = dim_, F = dof_;
      segue::dmp::Lwr          lwr(F, K);
      std::vector<double>      start_sum(D, 0.0), goal_sum(D, 0.0);
      double                   tau_sum = 0.0;
      std::vector<double>      Y(n * D), V(n * F), A(n * F), psi(K);
      Quaternion               reference{1.0, 0.0, 0.0, 0.0};
      std::vector<std::string> warnings;
      for (const auto &demo : demos) {
         if (demo.size() < 2 * K)
            throw segue::DemonstrationError::at(
                demo.index, std::to_string(demo.size()) + " samples, the DMP needs at least " +
                                std::to_string(2 * K) + " (two per kernel; lower 'kernels')");
         const double tau = demo.duration();
         if (!(tau > 0.0))
            throw segue::DemonstrationError::at(demo.index, "zero duration");
         if (quaternion_)
            support::check_unit_quaternions(demo, "trajectory");
         resample(demo, Y);
         const double dt = tau / double(n - 1);
         if (quaternion_)
            angular_velocity(Y, dt, V);
         else
            derivative(Y, dt, V, D);
         derivative(V, dt, A, F);
         rest_warnings(demo, Y, V, dt, warnings);
         // Per dof: the error to the goal at j (g - y, or 2 log(g (x) q_j^-1)).
         const auto error = [&](std::size_t j, std::size_t d) {
            if (!quaternion_)
               return Y[(n - 1) * D + d] - Y[j * D + d];
            return rotation_log(multiply(row(Y, n - 1), conjugate(row(Y, j))))[d];
         };
         for (std::size_t j = 0; j < n; ++j) {
            const double x = std::exp(-alpha_x_ * double(j) / double(n - 1));
            segue::dmp::basis(x, centers_, widths_, psi);
            for (std::size_t d = 0; d < F; ++d) {
               // Hoffmann: the moving-target term is part of the system, not of f.
               const double drift =
                   scaling_ == Scaling::hoffmann ? alpha_z_ * beta_z_ * error(0, d) * x : 0.0;
               const double f = tau * tau * A[j * F + d] -
                                alpha_z_ * (beta_z_ * error(j, d) - tau * V[j * F + d]) + drift;
               const double s = x * (scaling_ == Scaling::goal_offset ? error(0, d) : 1.0);
               lwr.add(d, psi, s, f);
            }
            lwr.add_basis(psi);
         }
         if (quaternion_ && demo.index == demos[0].index)
            reference = row(Y, 0);
         for (std::size_t d = 0; d < D; ++d) { // quaternions: signs aligned with demos[0]
            const double s0 = quaternion_ && dot(row(Y, 0), reference) < 0.0 ? -1.0 : 1.0;
            const double s1 = quaternion_ && dot(row(Y, n - 1), reference) < 0.0 ? -1.0 : 1.0;
            start_sum[d] += s0 * Y[d];
            goal_sum[d] += s1 * Y[(n - 1) * D + d];
         }
         tau_sum += tau;
      }
      const double   count = double(demos.size());
      nlohmann::json weights = nlohmann::json::array();
      for (std::size_t d = 0; d < F; ++d)
         weights.push_back(lwr.weights(d, ridge_));
      std::vector<double> start(D), goal(D);
      for (std::size_t d = 0; d < D; ++d) {
         start[d] = start_sum[d] / count;
         goal[d] = goal_sum[d] / count;
      }
      if (quaternion_) {
         const Quaternion q0 = normalized({start[0], start[1], start[2], start[3]}),
                          q1 = normalized({goal[0], goal[1], goal[2], goal[3]});
         start.assign(q0.begin(), q0.end());
         goal.assign(q1.begin(), q1.end());
      }
      nlohmann::json model;
      model["format"] = "segue.dmp/1";
      model["geometry"] = quaternion_ ? "unit_quaternion" : "euclidean";
      model["dim"] = D;
      model["kernels"] = K;
      model["alpha_z"] = alpha_z_;
      model["beta_z"] = beta_z_;
      model["alpha_x"] = alpha_x_;
      model["centers"] = centers_;
      model["widths"] = widths_;
      model["weights"] = weights;
      model["start"] = start;
      model["goal"] = goal;
      model["duration"] = tau_sum / count;
      if (!warnings.empty())
         model["fit_warnings"] = warnings;

      nlohmann::json config = nlohmann::json::parse(config_text_);
      config["model"] = model;
      // Hyper-parameters now live in the model; explicit start/goal/duration stay (adaptation).
      for (const char *key : {"kernels", "alpha_z", "beta_z", "alpha_x"})
         config.erase(key);
      std::string text = config.dump();
      configure(text); // throws ConfigError (the model is unusable): the old model stays
      // The fit quality (docs/abi.md section 9): each demo reproduced with its own start and goal.
      std::vector<std::unique_ptr<Dmp>> replay;
      for (const auto &demo : demos) {
         nlohmann::json c = config;
         const auto     first = demo.sample(0), last = demo.sample(demo.size() - 1);
         c["start"] = std::vector<double>(first.begin(), first.end());
         c["goal"] = std::vector<double>(last.begin(), last.end());
         c["duration"] = demo.duration();
         c.erase("phase_stopping"); // the fit quality is the rollout's, on the demo's clock
         replay.push_back(std::make_unique<Dmp>(c.dump()));
      }
      const std::size_t width = quaternion_ ? 4 : dim_;
      config["model"]["fit_quality"] = support::trajectory_quality(
          demos, dim_, quaternion_, 1.0 / config.value("horizon", 1.0),
          [&](std::size_t n, double phase, double *out) {
             segue::ErrorSink sink(nullptr);
             (void)replay[n]->evaluate(segue::State{{}, 0.0, 0.01}, phase,
                                       std::span<double>(out, width), sink);
          });
      text = config.dump();
      configure(text);
      config_text_ = text;
      return text;
   }

 private:
   enum class Scaling { goal_offset, none, hoffmann };

   // The geometry and the settings of integration and fitting.
   struct Settings {
      bool        quaternion = false;
      std::size_t dim = 0, samples = 200, smoothing = 3;
      double      horizon = 1.0, substep = 0.002, ridge = 1e-6, stopping = 0.0;
      Scaling     scaling = Scaling::hoffmann;
   };
   // The learned system (or the untrained one): gains, kernels, weights, tau, y0 and g.
   struct System {
      std::size_t         kernels = 0;
      double              alpha_z = 25.0, beta_z = 0.0, alpha_x = 0.0, tau = 1.0;
      std::vector<double> centers, widths, weights, start, goal;
   };

   // Parses and checks the whole config first, then commits: a failed fit keeps the old model.
   void configure(std::string_view text) {
      const nlohmann::json  json = segue::config::Object::parse(text);
      segue::config::Object config(json, "");
      Settings              st = read_settings(config);
      System                sys;
      if (config.has("model")) {
         for (const char *key : {"kernels", "alpha_z", "beta_z", "alpha_x"})
            if (config.has(key))
               throw segue::ConfigError(key, "fixed by the learned model; remove it (or edit "
                                             "model." +
                                                 std::string(key) + ")");
         sys = read_model(config.object("model"), st);
      } else {
         sys = untrained_system(config, st);
      }
      if (config.has("duration"))
         sys.tau = support::positive(config, "duration");
      if (config.has("start"))
         sys.start = support::point(config, "start", st.dim, st.quaternion);
      if (config.has("goal"))
         sys.goal = support::point(config, "goal", st.dim, st.quaternion);
      config.ignore("model");
      config.finish();
      commit(st, std::move(sys));
   }

   static Settings read_settings(segue::config::Object &config) {
      Settings st;
      st.quaternion = support::unit_quaternion_geometry(config);
      st.dim = st.quaternion ? 4 : 0;
      if (config.has("dim")) {
         st.dim = std::size_t(support::integer_in(config, "dim", 1, 1, 64));
         if (st.quaternion && st.dim != 4)
            throw segue::ConfigError("dim",
                                     "a unit quaternion has dim 4, got " + std::to_string(st.dim));
      }
      st.horizon = support::number_in(config, "horizon", 1.0, 1.0, 10.0);
      st.substep = support::number_in(config, "substep", 0.002, 1e-4, 0.05);
      st.ridge = support::number_in(config, "ridge", 1e-6, 0.0, 1e300);
      st.samples = std::size_t(support::integer_in(config, "samples", 200, 10, 100000));
      st.smoothing = std::size_t(support::integer_in(config, "smoothing", 3, 0, 50));
      if (config.has("phase_stopping")) {
         st.stopping = config.number("phase_stopping");
         if (!(st.stopping > 0.0) || !std::isfinite(st.stopping))
            throw segue::ConfigError("phase_stopping",
                                     "expected a finite number > 0 (1 / squared distance)");
      }
      // Default hoffmann: g - y0 scaling is ill-posed where a dimension's g - y0 is near zero
      // (docs/skills.md, "scaling").
      if (config.has("scaling")) {
         const std::string m = config.string("scaling");
         if (m == "none")
            st.scaling = Scaling::none;
         else if (m == "goal_offset")
            st.scaling = Scaling::goal_offset;
         else if (m != "hoffmann")
            throw segue::ConfigError("scaling", "expected \"goal_offset\", \"none\" or "
                                                "\"hoffmann\", got \"" +
                                                    m + "\"");
      }
      return st;
   }

   // A learned model: fixes dim (when the config has none), the gains and the kernels.
   static System read_model(segue::config::Object model, Settings &st) {
      support::check_model_tag(model, "segue.dmp/1", "format");
      const std::string mg = model.has("geometry") ? model.string("geometry") : "euclidean";
      if ((mg == "unit_quaternion") != st.quaternion)
         throw segue::ConfigError("model.geometry",
                                  "the model was learned for " + mg + ", but geometry is " +
                                      (st.quaternion ? "unit_quaternion" : "euclidean"));
      const long md = support::integer_in(model, "dim", 1, 1, 64);
      if (st.dim != 0 && std::size_t(md) != st.dim)
         throw segue::ConfigError("model.dim", "the model was learned for dim " +
                                                   std::to_string(md) + ", but dim is " +
                                                   std::to_string(st.dim));
      st.dim = std::size_t(md);
      System sys;
      sys.kernels = std::size_t(support::integer_in(model, "kernels", 30, 2, 200));
      sys.alpha_z = support::positive(model, "alpha_z");
      sys.beta_z = support::positive(model, "beta_z");
      sys.alpha_x = support::positive(model, "alpha_x");
      sys.tau = support::positive(model, "duration");
      sys.centers = model.vector("centers", sys.kernels);
      sys.widths = model.vector("widths", sys.kernels);
      for (std::size_t k = 0; k < sys.kernels; ++k)
         if (!std::isfinite(sys.centers[k]) || !(sys.widths[k] > 0.0) ||
             !std::isfinite(sys.widths[k]))
            throw segue::ConfigError("model.widths[" + std::to_string(k) + "]",
                                     "expected a finite width > 0 and a finite centre");
      sys.weights = read_weights(model, st.quaternion ? 3 : st.dim, sys.kernels);
      sys.start = support::point(model, "start", st.dim, st.quaternion);
      sys.goal = support::point(model, "goal", st.dim, st.quaternion);
      model.ignore("fit_warnings");
      model.ignore("fit_quality");
      model.finish();
      return sys;
   }

   // "weights": one array of K finite weights per dof, dof-major.
   static std::vector<double>
   read_weights(segue::config::Object &model, std::size_t dof, std::size_t kernels) {
      const auto &wj = model.at("weights");
      if (!wj.is_array() || wj.size() != dof)
         throw segue::ConfigError("model.weights", "expected " + std::to_string(dof) +
                                                       " arrays of " + std::to_string(kernels) +
                                                       " weights (one per dimension)");
      std::vector<double> weights;
      for (std::size_t d = 0; d < dof; ++d) {
         const std::string key = "model.weights[" + std::to_string(d) + "]";
         const auto        row = segue::config::Object::to_vector(wj[d], key, kernels);
         for (double w : row)
            if (!std::isfinite(w))
               throw segue::ConfigError(key, "not finite (the fit diverged; raise 'ridge')");
         weights.insert(weights.end(), row.begin(), row.end());
      }
      return weights;
   }

   // No model: the config's gains and kernels (defaults alpha_z = 25, beta_z = alpha_z / 4,
   // alpha_x = alpha_z / 3), zero weights, start and goal at the origin (identity quaternion).
   static System untrained_system(segue::config::Object &config, const Settings &st) {
      if (st.dim == 0)
         throw segue::ConfigError("dim", "missing: give dim (or a learned model)");
      System sys;
      sys.kernels = std::size_t(support::integer_in(config, "kernels", 30, 2, 200));
      sys.alpha_z = config.has("alpha_z") ? support::positive(config, "alpha_z") : 25.0;
      sys.beta_z = config.has("beta_z") ? support::positive(config, "beta_z") : sys.alpha_z / 4.0;
      sys.alpha_x =
          config.has("alpha_x") ? support::positive(config, "alpha_x") : sys.alpha_z / 3.0;
      sys.centers = segue::dmp::default_centers(sys.kernels, sys.alpha_x);
      sys.widths = segue::dmp::default_widths(sys.centers);
      sys.weights.assign((st.quaternion ? 3 : st.dim) * sys.kernels, 0.0);
      sys.start.assign(st.dim, 0.0);
      sys.goal.assign(st.dim, 0.0);
      if (st.quaternion)
         sys.start[0] = sys.goal[0] = 1.0;
      return sys;
   }

   void commit(const Settings &st, System sys) {
      quaternion_ = st.quaternion;
      dim_ = st.dim;
      dof_ = st.quaternion ? 3 : st.dim;
      kernels_ = sys.kernels;
      alpha_z_ = sys.alpha_z;
      beta_z_ = sys.beta_z;
      alpha_x_ = sys.alpha_x;
      tau_ = sys.tau;
      horizon_ = st.horizon;
      stopping_ = st.stopping;
      previous_.assign(st.dim, 0.0);
      clock_ = 0.0;
      has_previous_ = false;
      h_ = st.substep;
      ridge_ = st.ridge;
      samples_ = st.samples;
      smoothing_ = st.smoothing;
      scaling_ = st.scaling;
      centers_ = std::move(sys.centers);
      widths_ = std::move(sys.widths);
      weights_ = std::move(sys.weights);
      y0_ = std::move(sys.start);
      g_ = std::move(sys.goal);
      // Forcing amplitude per dof: g - y0 (quaternion: 2 log(g (x) q0^-1)), or 1.
      scale_.assign(dof_, 1.0);
      const std::array<double, 3> offset =
          quaternion_ ? rotation_log(multiply(as_quaternion(g_), conjugate(as_quaternion(y0_))))
                      : std::array<double, 3>{};
      drift_.assign(dof_, 0.0);
      for (std::size_t i = 0; i < dof_; ++i) {
         const double a = quaternion_ ? offset[i] : g_[i] - y0_[i];
         if (scaling_ == Scaling::goal_offset)
            scale_[i] = a;
         else if (scaling_ == Scaling::hoffmann)
            drift_[i] = alpha_z_ * beta_z_ * a;
      }
      y_.assign(dim_, 0.0);
      z_.assign(dof_, 0.0);
      k_y_.assign(4 * dof_, 0.0);
      k_z_.assign(4 * dof_, 0.0);
      y_mid_.assign(dim_, 0.0);
      z_mid_.assign(dof_, 0.0);
      forcing_.assign(dof_, 0.0);
      build_table();
   }

   // Integrates the DMP over u in [0, horizon] on the sub-step grid and keeps every stride-th
   // point (at most 2049 rows) with its first and second derivatives in u.
   void build_table() {
      // cells x stride sub-steps of h <= substep; rows_ = cells + 1 <= 2049.
      const std::size_t wanted =
          std::max<std::size_t>(1, std::size_t(std::ceil(horizon_ / h_ - 1e-9)));
      const std::size_t stride = (wanted + 2047) / 2048;
      const std::size_t cells = (wanted + stride - 1) / stride, steps = cells * stride;
      const double      h = horizon_ / double(steps);
      rows_ = cells + 1;
      row_width_ = quaternion_ ? 13 : 3 * dof_;
      table_.assign(rows_ * row_width_, 0.0);
      std::copy(y0_.begin(), y0_.end(), y_.begin());
      std::fill(z_.begin(), z_.end(), 0.0);
      std::size_t row = 0;
      const auto  store = [&](double u) {
         double *r = &table_[row * row_width_];
         derivatives(u, y_, z_, 0); // k_y_ = dy/du (quaternion: eta), k_z_ = dz/du
         if (!quaternion_) {
            for (std::size_t k = 0; k < dof_; ++k) {
               r[k] = y_[k];
               r[dof_ + k] = z_[k];
               r[2 * dof_ + k] = k_z_[k];
            }
         } else {
            for (std::size_t k = 0; k < 4; ++k)
               r[k] = y_[k];
            for (std::size_t k = 0; k < 3; ++k) {
               r[4 + k] = z_[k];
               r[7 + k] = k_z_[k];
            }
            if (row > 0) { // r of the previous row: the rotation from it to this one
               double          *p = &table_[(row - 1) * row_width_];
               const Quaternion a{p[0], p[1], p[2], p[3]}, b{r[0], r[1], r[2], r[3]};
               const Quaternion ab = multiply(b, conjugate(a));
               const auto       rv = rotation_log(ab);
               for (std::size_t k = 0; k < 3; ++k)
                  p[10 + k] = rv[k];
            }
         }
         ++row;
      };
      store(0.0);
      du_ = h * double(stride);
      for (std::size_t n = 0; n < steps; ++n) {
         advance(double(n) * h, h, y_, z_, y_, z_);
         if ((n + 1) % stride == 0)
            store(double(n + 1) * h);
      }
   }

   // f(x) per dimension into forcing_ (including Hoffmann's moving-target term).
   void forcing(double x) noexcept {
      double sum = 0.0;
      std::fill(forcing_.begin(), forcing_.end(), 0.0);
      for (std::size_t k = 0; k < kernels_; ++k) {
         const double d = x - centers_[k];
         const double p = std::exp(-widths_[k] * d * d);
         sum += p;
         for (std::size_t i = 0; i < dof_; ++i)
            forcing_[i] += p * weights_[i * kernels_ + k];
      }
      const double scale = sum > 1e-200 ? x / sum : 0.0;
      for (std::size_t i = 0; i < dof_; ++i)
         forcing_[i] = forcing_[i] * scale * scale_[i] - drift_[i] * x;
   }

   // The error to the goal per dof: g - y, or 2 log(g (x) q^-1).
   std::array<double, 3> goal_error(const std::vector<double> &y) const noexcept {
      if (quaternion_)
         return rotation_log(multiply(as_quaternion(g_), conjugate(as_quaternion(y))));
      return {};
   }

   // Derivatives in u = t / tau of (y, z) into slot `s` of k_y_, k_z_ (quaternion: k_y_ = eta).
   void derivatives(double                     u,
                    const std::vector<double> &y,
                    const std::vector<double> &z,
                    std::size_t                s) noexcept {
      forcing(std::exp(-alpha_x_ * u));
      const std::array<double, 3> e = goal_error(y);
      for (std::size_t i = 0; i < dof_; ++i) {
         const double err = quaternion_ ? e[i] : g_[i] - y[i];
         k_y_[s * dof_ + i] = z[i];
         k_z_[s * dof_ + i] = alpha_z_ * (beta_z_ * err - z[i]) + forcing_[i];
      }
   }

   // One step of length du from (y, z) at u into (y_next, z_next); may alias.
   void advance(double                     u,
                double                     du,
                const std::vector<double> &y,
                const std::vector<double> &z,
                std::vector<double>       &y_next,
                std::vector<double>       &z_next) noexcept {
      if (!quaternion_) {
         rk4(u, du, y, z, y_next, z_next);
         return;
      }
      // Symplectic Euler: eta first, then q <- Exp(eta du) (x) q.
      derivatives(u, y, z, 0);
      const Quaternion      q = as_quaternion(y);
      std::array<double, 3> r{};
      for (std::size_t i = 0; i < 3; ++i) {
         z_next[i] = z[i] + du * k_z_[i];
         r[i] = z_next[i] * du;
      }
      const Quaternion next = normalized(multiply(rotation_exp(r), q));
      for (std::size_t i = 0; i < 4; ++i)
         y_next[i] = next[i];
   }

   // One RK4 step of length du from (y, z) at u into (y_next, z_next); may alias.
   void rk4(double                     u,
            double                     du,
            const std::vector<double> &y,
            const std::vector<double> &z,
            std::vector<double>       &y_next,
            std::vector<double>       &z_next) noexcept {
      const std::size_t n = dof_;
      derivatives(u, y, z, 0);
      const double c[3] = {0.5 * du, 0.5 * du, du};
      for (std::size_t s = 1; s < 4; ++s) {
         for (std::size_t i = 0; i < n; ++i) {
            y_mid_[i] = y[i] + c[s - 1] * k_y_[(s - 1) * n + i];
            z_mid_[i] = z[i] + c[s - 1] * k_z_[(s - 1) * n + i];
         }
         derivatives(u + c[s - 1], y_mid_, z_mid_, s);
      }
      for (std::size_t i = 0; i < n; ++i) {
         const auto sum = [&](const std::vector<double> &k) {
            return k[i] + 2.0 * k[n + i] + 2.0 * k[2 * n + i] + k[3 * n + i];
         };
         y_next[i] = y[i] + du / 6.0 * sum(k_y_);
         z_next[i] = z[i] + du / 6.0 * sum(k_z_);
      }
   }

   // The demonstration on samples_ points uniform in time, smoothed (endpoints kept: the
   // demonstration must start and end at rest). Row-major into Y.
   void resample(const segue::Demonstration &demo, std::vector<double> &Y) const {
      const std::size_t n = samples_, D = dim_;
      // Quaternions: each interpolated pair's second sample made sign-continuous with the first,
      // then every row with the previous one, normalised.
      std::vector<double> raw =
          support::resample_uniform(demo, support::rows_of(demo, D), D, n, quaternion_);
      if (quaternion_)
         for (std::size_t j = 0; j < n; ++j) {
            if (j > 0 && dot(row(raw, j), row(raw, j - 1)) < 0.0)
               for (std::size_t d = 0; d < 4; ++d)
                  raw[j * 4 + d] = -raw[j * 4 + d];
            const Quaternion q = normalized(row(raw, j));
            std::copy(q.begin(), q.end(), raw.begin() + long(4 * j));
         }
      for (std::size_t j = 0; j < n; ++j) {
         const std::size_t w = std::min({smoothing_, j, n - 1 - j}); // symmetric, shrinks at ends
         for (std::size_t d = 0; d < D; ++d) {
            double s = 0.0;
            for (std::size_t i = j - w; i <= j + w; ++i)
               s += raw[i * D + d];
            Y[j * D + d] = s / double(2 * w + 1);
         }
         if (quaternion_) {
            const Quaternion q = normalized(row(Y, j));
            std::copy(q.begin(), q.end(), Y.begin() + long(4 * j));
         }
      }
   }

   // Central differences (one-sided at the ends), row-major, `w` columns.
   static void
   derivative(const std::vector<double> &Y, double dt, std::vector<double> &out, std::size_t w) {
      const std::size_t n = Y.size() / w;
      for (std::size_t j = 0; j < n; ++j) {
         const std::size_t a = j == 0 ? 0 : j - 1, b = j + 1 == n ? j : j + 1;
         for (std::size_t d = 0; d < w; ++d)
            out[j * w + d] = (Y[b * w + d] - Y[a * w + d]) / (double(b - a) * dt);
      }
   }
   // World-frame angular velocity of the quaternion rows: 2 log(q_b (x) q_a^-1) / (t_b - t_a).
   static void angular_velocity(const std::vector<double> &Y, double dt, std::vector<double> &out) {
      const std::size_t n = Y.size() / 4;
      for (std::size_t j = 0; j < n; ++j) {
         const std::size_t a = j == 0 ? 0 : j - 1, b = j + 1 == n ? j : j + 1;
         const auto        r = rotation_log(multiply(row(Y, b), conjugate(row(Y, a))));
         for (std::size_t d = 0; d < 3; ++d)
            out[j * 3 + d] = r[d] / (double(b - a) * dt);
      }
   }
   static Quaternion row(const std::vector<double> &Y, std::size_t j) noexcept {
      return {Y[4 * j], Y[4 * j + 1], Y[4 * j + 2], Y[4 * j + 3]};
   }
   static Quaternion as_quaternion(const std::vector<double> &v) noexcept {
      return {v[0], v[1], v[2], v[3]};
   }
   static Quaternion as_quaternion(std::span<const double> v) noexcept {
      return {v[0], v[1], v[2], v[3]};
   }
   static double dot(const Quaternion &a, const Quaternion &b) noexcept {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
   }

   std::string         config_text_;
   std::size_t         dim_ = 0, kernels_ = 0, samples_ = 200, smoothing_ = 3;
   double              alpha_z_ = 25.0, beta_z_ = 6.25, alpha_x_ = 25.0 / 3.0, tau_ = 1.0;
   bool                quaternion_ = false;
   Scaling             scaling_ = Scaling::hoffmann;
   std::size_t         dof_ = 0; // forcing dimensions: dim, or 3 (quaternion)
   std::vector<double> scale_;   // forcing amplitude per dof
   std::vector<double> drift_;   // Hoffmann: alpha_z beta_z (g - y0) per dof
   double              horizon_ = 1.0, h_ = 0.002, ridge_ = 1e-6; // h_: sub-step in u = t / tau
   std::vector<double> centers_, widths_, weights_; // weights_: dimension-major, K per dimension
   std::vector<double> y0_, g_;
   // The rollout table (rows_ x row_width_, row i at u = i * du_) and the integrator's scratch.
   std::vector<double> table_;
   std::size_t         rows_ = 0, row_width_ = 0;
   double              du_ = 1.0;
   std::vector<double> y_, z_, k_y_, k_z_, y_mid_, z_mid_, forcing_;
   // Phase stopping (config "phase_stopping"): the coefficient (0: off), the DMP's own time u and
   // the previous output.
   double              stopping_ = 0.0, clock_ = 0.0;
   std::vector<double> previous_;
   bool                has_previous_ = false;
};

} // namespace

SEGUE_EXPORT_SKILLS(Dmp);
