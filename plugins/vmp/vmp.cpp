// segue.vmp: via-point movement primitive (Zhou, Gao, Asfour, IROS 2019) on R^n or on unit
// quaternions. Time-driven: the output is the desired point y(x) at the canonical phase
// x = 1 - s (s the host's phase, t = s * duration):
//   y(x) = h(x) + f(x),   f(x) = Psi(x)^T w,   psi_k = exp(-(x - c_k)^2 / (2 sigma^2))
//   q(x) = h_q(x) (x) f_q(x)                   (orientation: SLERP elementary, composition)
// h passes through the virtual via-points y_hat = y* - f(x*) (q_hat = q* (x) f_q(x*)^-1), so the
// trajectory goes exactly through the start (x = 1), the goal (x = 0) and every via-point while
// keeping the learned shape f. Learning: ridge regression of the residual to the demo's own
// elementary trajectory, a Gaussian N(mean, covariance) over the weights across demonstrations.
// With "phase": "state" the skill keeps a phase of its own instead, the measured point projected
// onto the path (follow_state; docs/skills.md), and outputs the path ahead of it: on its own clock,
// at least one nominal step and at most phase_lead ahead (lead_target).
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>
#include <segue/plugin/fit.hpp>
#include <segue/plugin/quaternion.hpp>

#include "support/config_readers.hpp"
#include "support/demonstrations.hpp"
#include "support/model_tag.hpp"
#include "vmp/rbf.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr const char *vmp_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.vmp config",
  "type": "object",
  "properties": {
    "geometry": {"enum": ["euclidean", "unit_quaternion"], "default": "euclidean"},
    "dim": {"type": "integer", "minimum": 1, "maximum": 64,
            "description": "euclidean dimension; optional when a model is given"},
    "duration": {"type": "number", "exclusiveMinimum": 0,
                 "description": "T [s], t = s * T; default the model's (demo mean) or 1"},
    "kernels": {"type": "integer", "minimum": 2, "maximum": 200, "default": 20},
    "width": {"type": "number", "exclusiveMinimum": 0, "default": 0.05,
              "description": "RBF standard deviation in phase units"},
    "ridge": {"type": "number", "minimum": 0, "default": 1e-6},
    "samples": {"type": "integer", "minimum": 10, "maximum": 100000, "default": 200,
                "description": "resampled points per demonstration when fitting"},
    "elementary": {"enum": ["minimum_jerk", "linear"], "default": "minimum_jerk"},
    "start": {"type": "array", "items": {"type": "number"},
              "description": "new start (default: the model's mean start)"},
    "goal": {"type": "array", "items": {"type": "number"},
             "description": "new goal (default: the model's mean goal)"},
    "via_points": {"type": "array",
                   "items": {"type": "object",
                             "properties": {"phase": {"type": "number", "minimum": 0, "maximum": 1},
                                            "point": {"type": "array", "items": {"type": "number"}}},
                             "required": ["phase", "point"]}},
    "phase": {"enum": ["task", "state"], "default": "task",
              "description": "task: the point at the host's phase; state: the skill's own phase, the measured point projected onto the path (monotone, rate-limited), and the path ahead of it (one step, up to phase_lead while the hand lags)"},
    "phase_rate_limit": {"type": "number", "exclusiveMinimum": 0, "default": 2,
                         "description": "state phase: at most this many times the nominal rate 1/duration"},
    "phase_lead": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.1,
                   "description": "state phase: the output's phase runs on at the nominal rate while the hand lags, up to this far (in phase, units of duration) ahead of the hand's projection; at least one nominal step; 0: always one step"},
    "phase_still": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.15,
                    "description": "state phase: where the path moves slower than this fraction of its top speed it counts as standing still, and the phase passes over it"},
    "model": {"type": "object", "description": "learned model (from segue fit)"}
  },
  "examples": [
    {"dim": 3, "duration": 2.0, "start": [0.0, 0.0, 0.0], "goal": [0.3, 0.1, -0.2],
     "via_points": [{"phase": 0.5, "point": [0.2, 0.2, 0.0]}]},
    {"geometry": "unit_quaternion", "start": [1.0, 0.0, 0.0, 0.0], "goal": [0.0, 0.0, 0.0, 1.0]},
    {"dim": 2, "start": [0.0, 0.0], "goal": [1.0, 0.5], "phase": "state", "phase_rate_limit": 3.0},
    {"geometry": "unit_quaternion", "start": [1.0, 0.0, 0.0, 0.0], "goal": [0.0, 1.0, 0.0, 0.0],
     "phase": "state"}
  ],
  "additionalProperties": false
})json";

using namespace segue::quaternion;
namespace support = segue::plugin_support;

// A virtual via-point of the elementary trajectory at canonical phase x.
struct ViaPoint {
   double              x;
   std::vector<double> point; // euclidean: dim values; quaternion: 4
};

class Vmp final : public segue::Skill, public segue::Fittable {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.vmp",
       "Via-point movement primitive",
       "1.0.0",
       "Segue",
       "VMP: desired point y(x) = h(x) + f(x) at x = 1 - phase (orientation: h_q (x) f_q), with "
       "learned RBF shape f, passing exactly through start, goal and via-points.",
       vmp_schema,
       ""};
   static constexpr segue_channel_t channels[] = {segue::channel(
       "trajectory", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit Vmp(std::string_view config_json) : config_text_(config_json) {
      configure(config_json);
      resolve_channel(0, quaternion_ ? SEGUE_GEOMETRY_UNIT_QUATERNION : SEGUE_GEOMETRY_EUCLIDEAN,
                      static_cast<uint32_t>(dim_));
   }

   segue_status_t evaluate(const segue::State &state,
                           double              phase,
                           std::span<double>   out,
                           segue::ErrorSink &) override {
      if (!state_phase_) {
         point_at(phase, out.data());
         return SEGUE_OK;
      }
      // State phase: the host's phase is not used; the skill's own phase follows the measured
      // point, and the output is the path ahead of it (lead_target).
      const double nominal = state.dt > 0.0 && std::isfinite(state.dt) ? state.dt / duration_ : 0.0;
      follow_state(state.values.data(), rate_limit_ * nominal);
      lead_target(nominal);
      point_at(std::min(1.0, target_), out.data());
      return SEGUE_OK;
   }

   void reset() override {
      projected_ = phase_ = target_ = 0.0;
      has_previous_ = false;
   }

   const void *extension(std::string_view id) const noexcept override {
      return id == SEGUE_FIT_EXTENSION_ID ? segue::fit_extension() : nullptr;
   }

   std::string fit(std::span<const segue::Demonstration> demos) override {
      const std::size_t          n_samples = samples_;
      const std::size_t          D = components();
      const Eigen::VectorXd      xs = segue::vmp::canonical_grid(n_samples);
      const segue::vmp::RidgeFit solver(segue::vmp::design_matrix(xs, centers_, inv_two_sigma2_),
                                        ridge_);

      std::vector<Eigen::MatrixXd> weights; // per demo: K x D
      std::vector<double>          start_sum(D, 0.0), goal_sum(D, 0.0);
      double                       duration_sum = 0.0;
      Quaternion                   reference{1.0, 0.0, 0.0, 0.0};
      for (const auto &demo : demos) {
         if (demo.size() < kernels_)
            throw segue::DemonstrationError::at(
                demo.index, std::to_string(demo.size()) + " samples, the model needs at least " +
                                std::to_string(kernels_) + " (one per kernel; lower 'kernels')");
         if (quaternion_)
            support::check_unit_quaternions(demo, "trajectory");
         const Eigen::MatrixXd Y = resample(demo, n_samples); // n_samples x D
         if (demos.size() > 0 && demo.index == demos[0].index && quaternion_)
            reference = row_quaternion(Y, 0);
         Eigen::MatrixXd F(n_samples, D);
         const auto      y0 = Y.row(0), g = Y.row(n_samples - 1);
         for (std::size_t j = 0; j < n_samples; ++j) {
            const double m = blend(1.0 - xs[j]);
            if (!quaternion_) {
               F.row(j) = Y.row(j) - (y0 + m * (g - y0));
            } else {
               const Quaternion h =
                   slerp(row_quaternion(Y, 0), row_quaternion(Y, n_samples - 1), m);
               Quaternion fq = multiply(conjugate(h), row_quaternion(Y, j));
               if (fq[0] < 0.0)
                  for (double &v : fq)
                     v = -v;
               // Residual around the identity, so that zero weights mean "no shape".
               F.row(j) << fq[0] - 1.0, fq[1], fq[2], fq[3];
            }
         }
         weights.push_back(solver.solve(F));
         for (std::size_t d = 0; d < D; ++d) {
            double s = Y(0, Eigen::Index(d)), e = Y(Eigen::Index(n_samples - 1), Eigen::Index(d));
            if (quaternion_) { // align signs with the first demonstration
               const double sign_s = dot(row_quaternion(Y, 0), reference) < 0.0 ? -1.0 : 1.0;
               const double sign_e =
                   dot(row_quaternion(Y, n_samples - 1), reference) < 0.0 ? -1.0 : 1.0;
               s *= sign_s;
               e *= sign_e;
            }
            start_sum[d] += s;
            goal_sum[d] += e;
         }
         duration_sum += demo.duration();
      }
      const double                         n = double(demos.size());
      nlohmann::json                       model;
      const segue::vmp::WeightDistribution wd = segue::vmp::weight_distribution(weights);
      nlohmann::json mean_json = nlohmann::json::array(), cov_json = nlohmann::json::array();
      for (std::size_t d = 0; d < D; ++d) {
         const Eigen::MatrixXd &cov = wd.covariances[d];
         mean_json.push_back(std::vector<double>(wd.mean.col(Eigen::Index(d)).data(),
                                                 wd.mean.col(Eigen::Index(d)).data() + kernels_));
         std::vector<double> flat(kernels_ * kernels_);
         for (std::size_t r = 0; r < kernels_; ++r)
            for (std::size_t c = 0; c < kernels_; ++c)
               flat[r * kernels_ + c] = cov(Eigen::Index(r), Eigen::Index(c));
         cov_json.push_back(flat);
      }
      std::vector<double> start(D), goal(D);
      for (std::size_t d = 0; d < D; ++d) {
         start[d] = start_sum[d] / n;
         goal[d] = goal_sum[d] / n;
      }
      if (quaternion_) {
         start = as_vector(normalized(to_quaternion(start)));
         goal = as_vector(normalized(to_quaternion(goal)));
      }
      model["type"] = "segue.vmp/1";
      model["geometry"] = quaternion_ ? "unit_quaternion" : "euclidean";
      model["dim"] = dim_;
      model["kernels"] = kernels_;
      model["width"] = sigma_;
      model["centers"] = centers_;
      model["elementary"] = minimum_jerk_ ? "minimum_jerk" : "linear";
      model["duration"] = duration_sum / n;
      model["start"] = start;
      model["goal"] = goal;
      model["mean"] = mean_json;
      model["covariance"] = cov_json;

      nlohmann::json config = nlohmann::json::parse(config_text_);
      config["model"] = model;
      // Explicit start/goal/via-points/duration of the creation config are kept (adaptation).
      std::string text = config.dump();
      configure(text); // throws ConfigError (the model is unusable): the old model stays
      // The fit quality (docs/abi.md section 9): each demo reproduced with its own start and goal.
      std::vector<std::unique_ptr<Vmp>> replay;
      for (const auto &demo : demos) {
         nlohmann::json c = config;
         const auto     first = demo.sample(0), last = demo.sample(demo.size() - 1);
         c["start"] = std::vector<double>(first.begin(), first.end());
         c["goal"] = std::vector<double>(last.begin(), last.end());
         replay.push_back(std::make_unique<Vmp>(c.dump()));
      }
      config["model"]["fit_quality"] = support::trajectory_quality(
          demos, dim_, quaternion_, 1.0,
          [&](std::size_t n, double phase, double *out) { replay[n]->point_at(phase, out); });
      text = config.dump();
      configure(text);
      config_text_ = text;
      return text;
   }

 private:
   // The path point y(x) at x = 1 - phase (the task-phase output). O(K dim), no allocation.
   void point_at(double phase, double *out) const noexcept {
      const double x = 1.0 - phase;
      // Basis at x (K <= 200, on the stack-free preallocated buffer).
      for (std::size_t k = 0; k < kernels_; ++k) {
         const double d = x - centers_[k];
         psi_[k] = std::exp(-d * d * inv_two_sigma2_);
      }
      // Segment of the sorted virtual via-points (x descending) that holds x.
      std::size_t a = 0;
      while (a + 2 < virtual_.size() && x < virtual_[a + 1].x)
         ++a;
      const ViaPoint &pa = virtual_[a], &pb = virtual_[a + 1];
      const double    alpha = std::clamp((pa.x - x) / (pa.x - pb.x), 0.0, 1.0);
      const double    m = blend(alpha);
      if (!quaternion_) {
         for (std::size_t d = 0; d < dim_; ++d) {
            double f = 0.0;
            for (std::size_t k = 0; k < kernels_; ++k)
               f += psi_[k] * mean_[d * kernels_ + k];
            out[d] = pa.point[d] + m * (pb.point[d] - pa.point[d]) + f;
         }
         return;
      }
      const Quaternion h = slerp(to_quaternion(pa.point), to_quaternion(pb.point), m);
      const Quaternion q = normalized(multiply(h, shape_quaternion_from_psi()));
      for (std::size_t i = 0; i < 4; ++i)
         out[i] = q[i];
   }

   // Squared distance from the measured point v to the table row j (quaternions: to the nearer of
   // +-row, the rows being unit).
   double table_distance2(const double *v, std::size_t j) const noexcept {
      const std::size_t C = components();
      const double     *row = &table_[j * C];
      double            d2 = 0.0;
      if (!quaternion_) {
         for (std::size_t c = 0; c < C; ++c)
            d2 += (v[c] - row[c]) * (v[c] - row[c]);
         return d2;
      }
      double dot = 0.0, vv = 0.0;
      for (std::size_t c = 0; c < 4; ++c) {
         dot += v[c] * row[c];
         vv += v[c] * v[c];
      }
      return vv + 1.0 - 2.0 * std::abs(dot);
   }

   // Projection of v onto the table's segment (j, j + 1): the fraction t in [0, 1] of the nearest
   // point and its squared distance (the row points linearly interpolated; quaternions: v's sign
   // aligned with row j first).
   std::pair<double, double> segment_projection(const double *v, std::size_t j) const noexcept {
      const std::size_t C = components();
      const double     *a = &table_[j * C], *b = &table_[(j + 1) * C];
      double            sign = 1.0;
      if (quaternion_) {
         double dot = 0.0;
         for (std::size_t c = 0; c < 4; ++c)
            dot += v[c] * a[c];
         sign = dot < 0.0 ? -1.0 : 1.0;
      }
      double num = 0.0, den = 0.0;
      for (std::size_t c = 0; c < C; ++c) {
         num += (sign * v[c] - a[c]) * (b[c] - a[c]);
         den += (b[c] - a[c]) * (b[c] - a[c]);
      }
      double t = den > 0.0 ? num / den : 0.0;
      t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
      double d2 = 0.0;
      for (std::size_t c = 0; c < C; ++c) {
         const double e = sign * v[c] - (a[c] + t * (b[c] - a[c]));
         d2 += e * e;
      }
      return {t, d2};
   }

   // The state phase (docs/skills.md, segue.vmp): the nearest point of the path to v among the
   // phases [projected_, phase_ + max_step] (the window ahead: monotone, and the phase moves at
   // most max_step per call), not past phase_ while v moves against the path; then on across the
   // stretch after it where the path stands still (slower than phase_still of its top speed),
   // within the same limit. Bounded by the table size.
   void follow_state(const double *v, double max_step) noexcept {
      const double      limit = std::min(1.0, phase_ + std::max(0.0, max_step));
      const double      n = double(table_segments_);
      const std::size_t lo = std::size_t(std::floor(projected_ * n));
      const std::size_t hi = std::min(table_segments_, std::size_t(std::ceil(limit * n)));
      // Nearest row in the window, then the nearest point on the segments beside it.
      std::size_t best = lo;
      double      best_d2 = table_distance2(v, lo);
      for (std::size_t j = lo + 1; j <= hi; ++j) {
         const double d2 = table_distance2(v, j);
         if (d2 < best_d2) {
            best_d2 = d2;
            best = j;
         }
      }
      double u = double(best) / n, u_d2 = std::numeric_limits<double>::infinity();
      for (std::size_t j = best > lo ? best - 1 : best; j <= best && j < hi; ++j) {
         const auto [t, d2] = segment_projection(v, j);
         if (d2 < u_d2) {
            u_d2 = d2;
            u = (double(j) + t) / n;
         }
      }
      double projected = std::clamp(u, projected_, limit);
      // Not past the phase while the measured point moves against the path's direction from the
      // phase on (a path that retraces where the hand comes from, e.g. the next skill going back
      // along the current one's way, would otherwise run ahead of a hand that has not reached it).
      if (projected > phase_ && moves_against(v, phase_, projected))
         projected = std::max(projected_, phase_);
      for (std::size_t c = 0; c < components(); ++c)
         previous_[c] = v[c];
      has_previous_ = true;
      // Then on over the table segments where the path stands still, from the one holding it.
      double still = projected;
      for (std::size_t j = std::min(table_segments_ - 1, std::size_t(projected * n));
           j < hi && still_[j] != 0 && double(j + 1) / n <= limit; ++j)
         still = std::max(still, double(j + 1) / n);
      projected_ = projected;
      phase_ = std::clamp(std::max(still, projected), phase_, limit);
   }

   // The output's phase (docs/skills.md, segue.vmp, "State phase"): it runs on at the nominal rate
   // (one step per call) while it stays within [one step, phase_lead] ahead of the skill's phase.
   // A hand that keeps up keeps it one step ahead; a hand held back (by another skill's pull, say)
   // lets it run ahead, so this skill's pull grows until it moves the hand (up to phase_lead: a
   // hand held harder than that is waited for); a hand ahead pushes it on at the rate limit.
   // Monotone. phase_lead 0: always one step ahead of the skill's phase.
   void lead_target(double nominal) noexcept {
      target_ = std::clamp(target_ + nominal, phase_ + nominal, phase_ + std::max(nominal, lead_));
   }

   // The path at phase u, component c (the table rows linearly interpolated).
   double table_at(double u, std::size_t c) const noexcept {
      const double      n = double(table_segments_);
      const std::size_t j = std::min(table_segments_ - 1, std::size_t(u * n));
      const double      t = u * n - double(j);
      const std::size_t C = components();
      return table_[j * C + c] + t * (table_[(j + 1) * C + c] - table_[j * C + c]);
   }

   // Whether the measured point's step since the previous call, v - previous_, points against the
   // path's displacement from phase a to phase b (quaternions: both signs aligned with the path).
   bool moves_against(const double *v, double a, double b) const noexcept {
      if (!has_previous_)
         return false;
      const std::size_t C = components();
      double            sv = 1.0, sp = 1.0;
      if (quaternion_) {
         double dv = 0.0, dp = 0.0;
         for (std::size_t c = 0; c < 4; ++c) {
            dv += v[c] * table_at(a, c);
            dp += previous_[c] * table_at(a, c);
         }
         sv = dv < 0.0 ? -1.0 : 1.0;
         sp = dp < 0.0 ? -1.0 : 1.0;
      }
      double dot = 0.0;
      for (std::size_t c = 0; c < C; ++c)
         dot += (sv * v[c] - sp * previous_[c]) * (table_at(b, c) - table_at(a, c));
      return dot < 0.0;
   }

   // Squared distance between table rows i and j (quaternions: sign-invariant).
   double row_distance2(std::size_t i, std::size_t j) const noexcept {
      const std::size_t C = components();
      const double     *a = &table_[i * C], *b = &table_[j * C];
      double            minus = 0.0, plus = 0.0;
      for (std::size_t c = 0; c < C; ++c) {
         minus += (a[c] - b[c]) * (a[c] - b[c]);
         plus += (a[c] + b[c]) * (a[c] + b[c]);
      }
      return quaternion_ ? std::min(minus, plus) : minus;
   }

   // The geometry and the fit's settings; a learned model fixes dim, kernels and width.
   struct Settings {
      bool        quaternion = false, minimum_jerk = true, state_phase = false;
      std::size_t dim = 0, kernels = 20, samples = 200;
      double      sigma = 0.05, ridge = 1e-6, rate_limit = 2.0, still = 0.15, lead = 0.1;
   };
   // The learned shape (or the untrained one) and the defaults it gives duration, start and goal.
   struct Shape {
      std::vector<double> centers, mean, start, goal;
      double              duration = 1.0;
   };
   using Vias = std::vector<std::pair<double, std::vector<double>>>; // (x, point)

   // Parses and checks the whole config first, then commits: a failed fit keeps the old model.
   void configure(std::string_view text) {
      const nlohmann::json  json = segue::config::Object::parse(text);
      segue::config::Object config(json, "");
      Settings              st = read_settings(config);
      Shape                 shape = config.has("model")
                                        ? read_model(config.object("model"), config.has("elementary"), st)
                                        : untrained_shape(st);
      bool                  explicit_duration = false;
      if (config.has("duration")) {
         shape.duration = config.number("duration");
         explicit_duration = true;
         if (!(shape.duration > 0.0))
            throw segue::ConfigError("duration", "expected a number > 0 (seconds)");
      }
      if (config.has("start"))
         shape.start = support::point(config, "start", st.dim, st.quaternion);
      if (config.has("goal"))
         shape.goal = support::point(config, "goal", st.dim, st.quaternion);
      const Vias vias = read_via_points(config, st);
      config.ignore("model");
      config.finish();
      commit(st, std::move(shape), explicit_duration, vias);
   }

   static Settings read_settings(segue::config::Object &config) {
      Settings st;
      st.quaternion = support::unit_quaternion_geometry(config);
      st.dim = st.quaternion ? 4 : 0;
      if (config.has("dim")) {
         const long d = config.integer("dim");
         if (d < 1 || d > 64)
            throw segue::ConfigError("dim",
                                     "expected an integer in [1, 64], got " + std::to_string(d));
         if (st.quaternion && d != 4)
            throw segue::ConfigError("dim",
                                     "a unit quaternion has dim 4, got " + std::to_string(d));
         st.dim = std::size_t(d);
      }
      st.kernels = std::size_t(support::integer_in(config, "kernels", 20, 2, 200));
      st.sigma = config.number("width", 0.05);
      if (!(st.sigma > 0.0))
         throw segue::ConfigError("width", "expected a number > 0");
      st.ridge = config.number("ridge", 1e-6);
      if (!(st.ridge >= 0.0))
         throw segue::ConfigError("ridge", "expected a number >= 0");
      st.samples = std::size_t(support::integer_in(config, "samples", 200, 10, 100000));
      if (config.has("elementary")) {
         const std::string e = config.string("elementary");
         if (e == "linear")
            st.minimum_jerk = false;
         else if (e != "minimum_jerk")
            throw segue::ConfigError("elementary",
                                     "expected \"minimum_jerk\" or \"linear\", got \"" + e + "\"");
      }
      if (config.has("phase")) {
         const std::string p = config.string("phase");
         if (p == "state")
            st.state_phase = true;
         else if (p != "task")
            throw segue::ConfigError("phase", "expected \"task\" or \"state\", got \"" + p + "\"");
      }
      for (const char *key : {"phase_rate_limit", "phase_still", "phase_lead"})
         if (config.has(key) && !st.state_phase)
            throw segue::ConfigError(key, "only with \"phase\": \"state\"");
      st.rate_limit = config.number("phase_rate_limit", 2.0);
      if (!(st.rate_limit > 0.0) || !std::isfinite(st.rate_limit))
         throw segue::ConfigError("phase_rate_limit", "expected a finite number > 0");
      st.lead = config.number("phase_lead", 0.1);
      if (!(st.lead >= 0.0 && st.lead <= 1.0))
         throw segue::ConfigError("phase_lead", "expected a number in [0, 1] (a phase)");
      st.still = config.number("phase_still", 0.15);
      if (!(st.still >= 0.0 && st.still <= 1.0))
         throw segue::ConfigError("phase_still", "expected a number in [0, 1]");
      return st;
   }

   // A learned model: fixes dim, kernels and width (and the elementary trajectory unless the config
   // gives one).
   static Shape read_model(segue::config::Object model, bool explicit_elementary, Settings &st) {
      support::check_model_tag(model, "segue.vmp/1", "type");
      const std::string g = model.string("geometry");
      if ((g == "unit_quaternion") != st.quaternion)
         throw segue::ConfigError("model.geometry",
                                  "the model was learned for " + g + ", but geometry is " +
                                      (st.quaternion ? "unit_quaternion" : "euclidean"));
      const long md = model.integer("dim");
      if (st.dim != 0 && md != long(st.dim))
         throw segue::ConfigError("model.dim", "the model was learned for dim " +
                                                   std::to_string(md) + ", but dim is " +
                                                   std::to_string(st.dim));
      if (md < 1 || md > 64 || (st.quaternion && md != 4))
         throw segue::ConfigError("model.dim", "invalid dimension " + std::to_string(md));
      st.dim = std::size_t(md);
      st.kernels = std::size_t(support::integer_in(model, "kernels", 20, 2, 200));
      st.sigma = model.number("width");
      if (!(st.sigma > 0.0))
         throw segue::ConfigError("model.width", "expected a number > 0");
      Shape shape;
      shape.centers = model.vector("centers", st.kernels);
      const std::string e = model.string("elementary");
      if (!explicit_elementary)
         st.minimum_jerk = e != "linear";
      shape.duration = model.number("duration");
      if (!(shape.duration > 0.0))
         throw segue::ConfigError("model.duration", "expected a number > 0");
      shape.start = model.vector("start", st.dim);
      shape.goal = model.vector("goal", st.dim);
      const auto &mj = model.at("mean");
      if (!mj.is_array() || mj.size() != st.dim)
         throw segue::ConfigError("model.mean", "expected " + std::to_string(st.dim) +
                                                    " arrays of " + std::to_string(st.kernels) +
                                                    " weights (one per dimension)");
      for (std::size_t d = 0; d < st.dim; ++d) {
         const auto row = segue::config::Object::to_vector(
             mj[d], "model.mean[" + std::to_string(d) + "]", st.kernels);
         shape.mean.insert(shape.mean.end(), row.begin(), row.end());
      }
      model.ignore("covariance");
      model.ignore("fit_quality");
      model.finish();
      return shape;
   }

   // No model: zero weights, start and goal at the origin (the identity quaternion).
   static Shape untrained_shape(const Settings &st) {
      if (st.dim == 0)
         throw segue::ConfigError("dim", "missing: give dim (or a learned model)");
      Shape shape;
      shape.centers = segue::vmp::default_centers(st.kernels);
      shape.mean.assign(st.dim * st.kernels, 0.0);
      shape.start.assign(st.dim, 0.0);
      shape.goal.assign(st.dim, 0.0);
      if (st.quaternion)
         shape.start[0] = shape.goal[0] = 1.0;
      return shape;
   }

   static Vias read_via_points(segue::config::Object &config, const Settings &st) {
      Vias vias;
      if (!config.has("via_points"))
         return vias;
      const auto &v = config.at("via_points");
      if (!v.is_array())
         throw segue::ConfigError("via_points", "expected an array of {phase, point}, got " +
                                                    segue::config::describe(v));
      for (std::size_t i = 0; i < v.size(); ++i) {
         segue::config::Object via(v[i], "via_points[" + std::to_string(i) + "]");
         const double          s = via.number("phase");
         if (s < 0.0 || s > 1.0)
            throw segue::ConfigError(via.key("phase"), "expected a phase in [0, 1]");
         vias.emplace_back(1.0 - s, support::point(via, "point", st.dim, st.quaternion));
         via.finish();
      }
      return vias;
   }

   void commit(const Settings &st, Shape shape, bool explicit_duration, const Vias &vias) {
      quaternion_ = st.quaternion;
      dim_ = st.dim;
      kernels_ = st.kernels;
      sigma_ = st.sigma;
      inv_two_sigma2_ = 1.0 / (2.0 * st.sigma * st.sigma);
      ridge_ = st.ridge;
      samples_ = st.samples;
      minimum_jerk_ = st.minimum_jerk;
      state_phase_ = st.state_phase;
      rate_limit_ = st.rate_limit;
      still_fraction_ = st.still;
      lead_ = st.lead;
      centers_ = std::move(shape.centers);
      mean_ = std::move(shape.mean);
      duration_ = shape.duration;
      explicit_duration_ = explicit_duration;
      psi_.assign(kernels_, 0.0);
      // Virtual via-points: start at x = 1, goal at x = 0, via-points in between; a via-point at
      // the phase of another replaces it (the last one given wins).
      Vias all{{1.0, shape.start}, {0.0, shape.goal}};
      for (auto &v : vias) {
         auto same = std::find_if(all.begin(), all.end(), [&](const auto &p) {
            return std::abs(p.first - v.first) < 1e-12;
         });
         if (same != all.end())
            same->second = v.second;
         else
            all.push_back(v);
      }
      std::sort(all.begin(), all.end(),
                [](const auto &l, const auto &r) { return l.first > r.first; });
      virtual_.clear();
      for (const auto &[x, p] : all)
         virtual_.push_back({x, virtual_point(x, p)});
      // The state phase's path table: the path at table_segments_ + 1 uniform phases.
      table_.clear();
      if (state_phase_) {
         const std::size_t C = components();
         table_.resize((table_segments_ + 1) * C);
         for (std::size_t j = 0; j <= table_segments_; ++j)
            point_at(double(j) / double(table_segments_), &table_[j * C]);
         // Where the path stands still: the table segments slower than the fraction of the fastest.
         double top = 0.0;
         for (std::size_t j = 0; j < table_segments_; ++j)
            top = std::max(top, row_distance2(j, j + 1));
         still_.assign(table_segments_, 0);
         for (std::size_t j = 0; j < table_segments_; ++j)
            still_[j] = row_distance2(j, j + 1) <= still_fraction_ * still_fraction_ * top;
      }
      previous_.assign(components(), 0.0);
      projected_ = phase_ = target_ = 0.0;
      has_previous_ = false;
   }

   double blend(double alpha) const noexcept {
      if (!minimum_jerk_)
         return alpha;
      const double a3 = alpha * alpha * alpha;
      return a3 * (10.0 - 15.0 * alpha + 6.0 * alpha * alpha);
   }

   std::size_t components() const noexcept { return quaternion_ ? 4 : dim_; }

   // f(x) for euclidean; f_q(x) (normalised, identity-centred) for quaternions.
   std::vector<double> shape(double x) const {
      std::vector<double> f(components(), 0.0);
      for (std::size_t k = 0; k < kernels_; ++k) {
         const double d = x - centers_[k];
         const double p = std::exp(-d * d * inv_two_sigma2_);
         for (std::size_t c = 0; c < f.size(); ++c)
            f[c] += p * mean_[c * kernels_ + k];
      }
      if (quaternion_) {
         f[0] += 1.0;
         f = as_vector(normalized(to_quaternion(f)));
      }
      return f;
   }
   Quaternion shape_quaternion_from_psi() const noexcept {
      Quaternion f{1.0, 0.0, 0.0, 0.0};
      for (std::size_t c = 0; c < 4; ++c)
         for (std::size_t k = 0; k < kernels_; ++k)
            f[c] += psi_[k] * mean_[c * kernels_ + k];
      return normalized(f);
   }

   // y_hat = y* - f(x*);  q_hat = q* (x) f_q(x*)^-1.
   std::vector<double> virtual_point(double x, const std::vector<double> &p) const {
      const std::vector<double> f = shape(x);
      if (!quaternion_) {
         std::vector<double> v(p.size());
         for (std::size_t d = 0; d < p.size(); ++d)
            v[d] = p[d] - f[d];
         return v;
      }
      return as_vector(multiply(to_quaternion(p), conjugate(to_quaternion(f))));
   }

   // The demonstration on n points uniform in normalised time (quaternions: sign-continuous and
   // normalised samples, normalised linear interpolation).
   Eigen::MatrixXd resample(const segue::Demonstration &demo, std::size_t n) const {
      const std::size_t   D = components();
      std::vector<double> rows = support::rows_of(demo, D);
      if (quaternion_) { // column-major, as the rows' dot products and norms always were computed
         Eigen::MatrixXd raw(demo.size(), D);
         for (std::size_t i = 0; i < demo.size(); ++i)
            for (std::size_t d = 0; d < D; ++d)
               raw(Eigen::Index(i), Eigen::Index(d)) = rows[i * D + d];
         for (Eigen::Index i = 0; i < raw.rows(); ++i) {
            if (i > 0 && raw.row(i).dot(raw.row(i - 1)) < 0.0)
               raw.row(i) *= -1.0;
            raw.row(i).normalize();
         }
         for (std::size_t i = 0; i < demo.size(); ++i)
            for (std::size_t d = 0; d < D; ++d)
               rows[i * D + d] = raw(Eigen::Index(i), Eigen::Index(d));
      }
      const std::vector<double> grid = support::resample_uniform(demo, rows, D, n, false);
      Eigen::MatrixXd           out(n, D);
      for (std::size_t j = 0; j < n; ++j) {
         for (std::size_t d = 0; d < D; ++d)
            out(Eigen::Index(j), Eigen::Index(d)) = grid[j * D + d];
         if (quaternion_)
            out.row(Eigen::Index(j)).normalize();
      }
      return out;
   }

   static Quaternion row_quaternion(const Eigen::MatrixXd &Y, std::size_t j) {
      const auto r = Y.row(Eigen::Index(j));
      return {r[0], r[1], r[2], r[3]};
   }
   static Quaternion to_quaternion(const std::vector<double> &v) noexcept {
      return {v[0], v[1], v[2], v[3]};
   }
   static std::vector<double> as_vector(const Quaternion &q) { return {q[0], q[1], q[2], q[3]}; }

   std::string           config_text_;
   bool                  quaternion_ = false, minimum_jerk_ = true, explicit_duration_ = false;
   std::size_t           dim_ = 0, kernels_ = 0, samples_ = 200;
   double                sigma_ = 0.05, inv_two_sigma2_ = 0.0, ridge_ = 1e-6, duration_ = 1.0;
   std::vector<double>   centers_, mean_; // mean_: component-major, K per component
   std::vector<ViaPoint> virtual_;        // sorted by x, descending
   mutable std::vector<double> psi_;      // evaluate's basis buffer, sized at configure
   // The state phase (config "phase": "state"): settings, the path table, and the phase so far.
   bool                         state_phase_ = false;
   double                       rate_limit_ = 2.0, still_fraction_ = 0.15, lead_ = 0.1;
   static constexpr std::size_t table_segments_ = 1024;
   std::vector<double> table_; // (table_segments_ + 1) x components(), at phases j / segments
   std::vector<unsigned char> still_;           // per table segment: 1 where the path stands still
   double                     projected_ = 0.0; // the nearest point's phase (monotone)
   double                     phase_ = 0.0;  // the skill's phase: projected_ or past it where still
   double                     target_ = 0.0; // the output's phase: phase_ plus the lead
   std::vector<double>        previous_;     // the measured point of the previous call
   bool                       has_previous_ = false; // (none since create or reset)
};

} // namespace

SEGUE_EXPORT_SKILLS(Vmp);
