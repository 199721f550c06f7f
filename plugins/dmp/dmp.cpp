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
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>
#include <segue/plugin/fit.hpp>
#include <segue/plugin/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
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

   segue_status_t evaluate(const segue::State &,
                           double            phase,
                           std::span<double> out,
                           segue::ErrorSink &) override {
      // Row i of the table is u = i * du_; the quintic Hermite basis on s in [0, 1].
      const double u = std::clamp(phase, 0.0, 1.0) * horizon_;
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
         return SEGUE_OK;
      }
      // Row: q (4), eta (3), deta/du (3), r = 2 log(q_{i+1} (x) q_i^-1) (3).
      std::array<double, 3> r{};
      for (std::size_t k = 0; k < 3; ++k)
         r[k] = c1 * a[4 + k] + c2 * a[7 + k] + h3 * a[10 + k] + c4 * b[4 + k] + c5 * b[7 + k];
      const Quaternion q = normalized(multiply(rotation_exp(r), {a[0], a[1], a[2], a[3]}));
      std::copy(q.begin(), q.end(), out.begin());
      return SEGUE_OK;
   }

   void reset() override {} // stateless: the output is a function of the phase

   const void *extension(std::string_view id) const noexcept override {
      return id == SEGUE_FIT_EXTENSION_ID ? segue::fit_extension() : nullptr;
   }

   std::string fit(std::span<const segue::Demonstration> demos) override {
      const std::size_t   n = samples_, K = kernels_, D = dim_, F = dof_;
      std::vector<double> num(F * K, 0.0), den(F * K, 0.0), psi_sum(K, 0.0);
      std::vector<double> start_sum(D, 0.0), goal_sum(D, 0.0);
      double              tau_sum = 0.0;
      std::vector<double> Y(n * D), V(n * F), A(n * F), psi(K);
      Quaternion          reference{1.0, 0.0, 0.0, 0.0};
      for (const auto &demo : demos) {
         if (demo.size() < 2 * K)
            throw segue::DemonstrationError::at(
                demo.index, std::to_string(demo.size()) + " samples, the DMP needs at least " +
                                std::to_string(2 * K) + " (two per kernel; lower 'kernels')");
         const double tau = demo.duration();
         if (!(tau > 0.0))
            throw segue::DemonstrationError::at(demo.index, "zero duration");
         check_quaternions(demo);
         resample(demo, Y);
         const double dt = tau / double(n - 1);
         if (quaternion_)
            angular_velocity(Y, dt, V);
         else
            derivative(Y, dt, V, D);
         derivative(V, dt, A, F);
         // Per dof: the error to the goal at j (g - y, or 2 log(g (x) q_j^-1)).
         const auto error = [&](std::size_t j, std::size_t d) {
            if (!quaternion_)
               return Y[(n - 1) * D + d] - Y[j * D + d];
            return rotation_log(multiply(row(Y, n - 1), conjugate(row(Y, j))))[d];
         };
         for (std::size_t j = 0; j < n; ++j) {
            const double x = std::exp(-alpha_x_ * double(j) / double(n - 1));
            basis(x, psi);
            for (std::size_t d = 0; d < F; ++d) {
               // Hoffmann: the moving-target term is part of the system, not of f.
               const double drift =
                   scaling_ == Scaling::hoffmann ? alpha_z_ * beta_z_ * error(0, d) * x : 0.0;
               const double f = tau * tau * A[j * F + d] -
                                alpha_z_ * (beta_z_ * error(j, d) - tau * V[j * F + d]) + drift;
               const double s = x * (scaling_ == Scaling::goal_offset ? error(0, d) : 1.0);
               for (std::size_t k = 0; k < K; ++k) {
                  num[d * K + k] += psi[k] * s * f;
                  den[d * K + k] += psi[k] * s * s;
               }
            }
            for (std::size_t k = 0; k < K; ++k)
               psi_sum[k] += psi[k];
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
      for (std::size_t d = 0; d < F; ++d) {
         std::vector<double> w(K);
         for (std::size_t k = 0; k < K; ++k) // eq. LWR: w = s^T Psi f / (s^T Psi s + lambda)
            w[k] = num[d * K + k] / (den[d * K + k] + ridge_ * psi_sum[k]);
         weights.push_back(w);
      }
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

      nlohmann::json config = nlohmann::json::parse(config_text_);
      config["model"] = model;
      // Hyper-parameters now live in the model; explicit start/goal/duration stay (adaptation).
      for (const char *key : {"kernels", "alpha_z", "beta_z", "alpha_x"})
         config.erase(key);
      const std::string text = config.dump();
      configure(text); // throws ConfigError (non-finite weights...): the old model stays
      config_text_ = text;
      return text;
   }

 private:
   void configure(std::string_view text) {
      const nlohmann::json  json = segue::config::Object::parse(text);
      segue::config::Object config(json, "");

      bool quaternion = false;
      if (config.has("geometry")) {
         const std::string g = config.string("geometry");
         if (g == "unit_quaternion")
            quaternion = true;
         else if (g != "euclidean")
            throw segue::ConfigError(
                "geometry", "expected \"euclidean\" or \"unit_quaternion\", got \"" + g + "\"");
      }
      std::size_t dim = quaternion ? 4 : 0;
      if (config.has("dim")) {
         dim = std::size_t(integer_in(config, "dim", 1, 1, 64));
         if (quaternion && dim != 4)
            throw segue::ConfigError("dim",
                                     "a unit quaternion has dim 4, got " + std::to_string(dim));
      }
      const double      horizon = number_in(config, "horizon", 1.0, 1.0, 10.0);
      const double      substep = number_in(config, "substep", 0.002, 1e-4, 0.05);
      const double      ridge = number_in(config, "ridge", 1e-6, 0.0, 1e300);
      const std::size_t samples = std::size_t(integer_in(config, "samples", 200, 10, 100000));
      const std::size_t smoothing = std::size_t(integer_in(config, "smoothing", 3, 0, 50));
      // Default hoffmann: g - y0 scaling is ill-posed where a dimension's g - y0 is near zero
      // (docs/skills.md, "scaling").
      Scaling scaling = Scaling::hoffmann;
      if (config.has("scaling")) {
         const std::string m = config.string("scaling");
         if (m == "none")
            scaling = Scaling::none;
         else if (m == "goal_offset")
            scaling = Scaling::goal_offset;
         else if (m != "hoffmann")
            throw segue::ConfigError("scaling", "expected \"goal_offset\", \"none\" or "
                                                "\"hoffmann\", got \"" +
                                                    m + "\"");
      }

      std::size_t         kernels = 0;
      double              alpha_z = 25.0, beta_z = 0.0, alpha_x = 0.0, tau = 1.0;
      std::vector<double> centers, widths, weights, start, goal;
      if (config.has("model")) {
         for (const char *key : {"kernels", "alpha_z", "beta_z", "alpha_x"})
            if (config.has(key))
               throw segue::ConfigError(key, "fixed by the learned model; remove it (or edit "
                                             "model." +
                                                 std::string(key) + ")");
         segue::config::Object model = config.object("model");
         const std::string     format = model.string("format");
         if (format != "segue.dmp/1")
            throw segue::ConfigError("model.format", "expected \"segue.dmp/1\", got \"" + format +
                                                         "\" (a model of another skill?)");
         const std::string mg = model.has("geometry") ? model.string("geometry") : "euclidean";
         if ((mg == "unit_quaternion") != quaternion)
            throw segue::ConfigError("model.geometry",
                                     "the model was learned for " + mg + ", but geometry is " +
                                         (quaternion ? "unit_quaternion" : "euclidean"));
         const long md = integer_in(model, "dim", 1, 1, 64);
         if (dim != 0 && std::size_t(md) != dim)
            throw segue::ConfigError("model.dim", "the model was learned for dim " +
                                                      std::to_string(md) + ", but dim is " +
                                                      std::to_string(dim));
         dim = std::size_t(md);
         kernels = std::size_t(integer_in(model, "kernels", 30, 2, 200));
         alpha_z = positive(model, "alpha_z");
         beta_z = positive(model, "beta_z");
         alpha_x = positive(model, "alpha_x");
         tau = positive(model, "duration");
         centers = model.vector("centers", kernels);
         widths = model.vector("widths", kernels);
         for (std::size_t k = 0; k < kernels; ++k)
            if (!std::isfinite(centers[k]) || !(widths[k] > 0.0) || !std::isfinite(widths[k]))
               throw segue::ConfigError("model.widths[" + std::to_string(k) + "]",
                                        "expected a finite width > 0 and a finite centre");
         const std::size_t dof = quaternion ? 3 : dim;
         const auto       &wj = model.at("weights");
         if (!wj.is_array() || wj.size() != dof)
            throw segue::ConfigError("model.weights", "expected " + std::to_string(dof) +
                                                          " arrays of " + std::to_string(kernels) +
                                                          " weights (one per dimension)");
         for (std::size_t d = 0; d < dof; ++d) {
            const std::string key = "model.weights[" + std::to_string(d) + "]";
            const auto        row = segue::config::Object::to_vector(wj[d], key, kernels);
            for (double w : row)
               if (!std::isfinite(w))
                  throw segue::ConfigError(key, "not finite (the fit diverged; raise 'ridge')");
            weights.insert(weights.end(), row.begin(), row.end());
         }
         start = point(model, "start", dim, quaternion);
         goal = point(model, "goal", dim, quaternion);
         model.finish();
      } else {
         if (dim == 0)
            throw segue::ConfigError("dim", "missing: give dim (or a learned model)");
         kernels = std::size_t(integer_in(config, "kernels", 30, 2, 200));
         alpha_z = config.has("alpha_z") ? positive(config, "alpha_z") : 25.0;
         beta_z = config.has("beta_z") ? positive(config, "beta_z") : alpha_z / 4.0;
         alpha_x = config.has("alpha_x") ? positive(config, "alpha_x") : alpha_z / 3.0;
         // c_i = exp(-alpha_x (i - 1) / (N - 1)), h_i = 1 / (c_{i+1} - c_i)^2.
         for (std::size_t k = 0; k < kernels; ++k)
            centers.push_back(std::exp(-alpha_x * double(k) / double(kernels - 1)));
         for (std::size_t k = 0; k + 1 < kernels; ++k)
            widths.push_back(1.0 / ((centers[k + 1] - centers[k]) * (centers[k + 1] - centers[k])));
         widths.push_back(widths.back());
         weights.assign((quaternion ? 3 : dim) * kernels, 0.0);
         start.assign(dim, 0.0);
         goal.assign(dim, 0.0);
         if (quaternion)
            start[0] = goal[0] = 1.0;
      }
      if (config.has("duration"))
         tau = positive(config, "duration");
      if (config.has("start"))
         start = point(config, "start", dim, quaternion);
      if (config.has("goal"))
         goal = point(config, "goal", dim, quaternion);
      config.ignore("model");
      config.finish();

      // Commit.
      quaternion_ = quaternion;
      dim_ = dim;
      dof_ = quaternion ? 3 : dim;
      kernels_ = kernels;
      alpha_z_ = alpha_z;
      beta_z_ = beta_z;
      alpha_x_ = alpha_x;
      tau_ = tau;
      horizon_ = horizon;
      h_ = substep;
      ridge_ = ridge;
      samples_ = samples;
      smoothing_ = smoothing;
      scaling_ = scaling;
      centers_ = centers;
      widths_ = widths;
      weights_ = weights;
      y0_ = start;
      g_ = goal;
      // Forcing amplitude per dof: g - y0 (quaternion: 2 log(g (x) q0^-1)), or 1.
      scale_.assign(dof_, 1.0);
      const std::array<double, 3> offset =
          quaternion_ ? rotation_log(multiply(as_quaternion(goal), conjugate(as_quaternion(start))))
                      : std::array<double, 3>{};
      drift_.assign(dof_, 0.0);
      for (std::size_t i = 0; i < dof_; ++i) {
         const double a = quaternion_ ? offset[i] : goal[i] - start[i];
         if (scaling_ == Scaling::goal_offset)
            scale_[i] = a;
         else if (scaling_ == Scaling::hoffmann)
            drift_[i] = alpha_z_ * beta_z_ * a;
      }
      y_.assign(dim, 0.0);
      z_.assign(dof_, 0.0);
      k_y_.assign(4 * dof_, 0.0);
      k_z_.assign(4 * dof_, 0.0);
      y_mid_.assign(dim, 0.0);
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

   // psi_i(x) into `psi`.
   void basis(double x, std::vector<double> &psi) const noexcept {
      for (std::size_t k = 0; k < kernels_; ++k) {
         const double d = x - centers_[k];
         psi[k] = std::exp(-widths_[k] * d * d);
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
      const std::size_t   n = samples_, D = dim_;
      std::vector<double> raw(n * D);
      const double        t0 = demo.time.front(), T = demo.duration();
      std::size_t         seg = 0;
      for (std::size_t j = 0; j < n; ++j) {
         const double t = t0 + T * double(j) / double(n - 1);
         while (seg + 2 < demo.size() && demo.time[seg + 1] < t)
            ++seg;
         const double a =
             std::clamp((t - demo.time[seg]) / (demo.time[seg + 1] - demo.time[seg]), 0.0, 1.0);
         // Quaternions: the second sample's sign made continuous with the first.
         const double sign = quaternion_ && dot(as_quaternion(demo.sample(seg)),
                                                as_quaternion(demo.sample(seg + 1))) < 0.0
                                 ? -1.0
                                 : 1.0;
         for (std::size_t d = 0; d < D; ++d)
            raw[j * D + d] = (1.0 - a) * demo.sample(seg)[d] + a * sign * demo.sample(seg + 1)[d];
         if (quaternion_) {
            if (j > 0 && dot(row(raw, j), row(raw, j - 1)) < 0.0)
               for (std::size_t d = 0; d < 4; ++d)
                  raw[j * 4 + d] = -raw[j * 4 + d];
            const Quaternion q = normalized(row(raw, j));
            std::copy(q.begin(), q.end(), raw.begin() + long(4 * j));
         }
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

   void check_quaternions(const segue::Demonstration &demo) const {
      if (!quaternion_)
         return;
      for (std::size_t i = 0; i < demo.size(); ++i) {
         const auto   q = demo.sample(i);
         const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
         if (std::abs(n - 1.0) > 1e-3)
            throw segue::DemonstrationError::at(demo.index, i, "trajectory",
                                                "not a unit quaternion (norm " + std::to_string(n) +
                                                    ", expected 1 +- 1e-3)");
      }
   }

   static std::vector<double>
   point(segue::config::Object &o, const char *key, std::size_t dim, bool quaternion) {
      std::vector<double> p = o.vector(key, dim);
      if (quaternion) {
         const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]);
         if (std::abs(n - 1.0) > 1e-6)
            throw segue::ConfigError(o.key(key), "expected a unit quaternion (w, x, y, z), norm " +
                                                     std::to_string(n));
         for (double &v : p)
            v /= n;
      }
      return p;
   }

   static long
   integer_in(segue::config::Object &o, const char *key, long fallback, long lo, long hi) {
      if (!o.has(key)) {
         o.ignore(key);
         return fallback;
      }
      const long v = o.integer(key);
      if (v < lo || v > hi)
         throw segue::ConfigError(o.key(key), "expected an integer in [" + std::to_string(lo) +
                                                  ", " + std::to_string(hi) + "], got " +
                                                  std::to_string(v));
      return v;
   }
   static double
   number_in(segue::config::Object &o, const char *key, double fallback, double lo, double hi) {
      if (!o.has(key)) {
         o.ignore(key);
         return fallback;
      }
      const double v = o.number(key);
      if (!(v >= lo && v <= hi))
         throw segue::ConfigError(o.key(key), "expected a number in [" + std::to_string(lo) + ", " +
                                                  std::to_string(hi) + "]");
      return v;
   }
   static double positive(segue::config::Object &o, const char *key) {
      const double v = o.number(key);
      if (!(v > 0.0) || !std::isfinite(v))
         throw segue::ConfigError(o.key(key), "expected a finite number > 0");
      return v;
   }

   std::string config_text_;
   std::size_t dim_ = 0, kernels_ = 0, samples_ = 200, smoothing_ = 3;
   double      alpha_z_ = 25.0, beta_z_ = 6.25, alpha_x_ = 25.0 / 3.0, tau_ = 1.0;
   bool        quaternion_ = false;
   enum class Scaling { goal_offset, none, hoffmann };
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
};

} // namespace

SEGUE_EXPORT_SKILLS(Dmp);
