// segue.ds_linear: a linear attractor dynamical system on a position (R^n) and an orientation
// (unit quaternion or unit vector). Each evaluation returns the point one step of the discrete
// linear DS ahead of the current state:
//   position:    desired = x + gain * (attractor - x)
//   orientation: desired = Exp_q(orientation_gain * Log_q(q*)) (geodesic; slerp(q, q*, gain))
// gains in [0, 1]: 0 holds the current value, 1 returns the attractor itself. Optional speed
// saturation: max_step caps |desired - x|, max_angle the angle from the current orientation, so
// that far from the attractor the DS moves at a bounded speed and near it converges linearly.
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>
#include <segue/plugin/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace {

constexpr const char *ds_linear_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.ds_linear config",
  "type": "object",
  "properties": {
    "attractor": {"type": "array", "items": {"type": "number"}, "minItems": 1,
                  "description": "position attractor x*"},
    "gain": {"type": "number", "minimum": 0, "maximum": 1, "default": 1,
             "description": "fraction of the position error removed per evaluation"},
    "orientation": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 4,
                    "description": "orientation attractor: unit vector (2 or 3) or unit quaternion (w, x, y, z)"},
    "orientation_gain": {"type": "number", "minimum": 0, "maximum": 1, "default": 1},
    "max_step": {"type": "number", "minimum": 0, "default": 0,
                 "description": "speed saturation: the desired position is at most this far from x (0: no limit)"},
    "max_angle": {"type": "number", "minimum": 0, "default": 0,
                  "description": "speed saturation: the desired orientation is at most this angle [rad] from the current one (0: no limit)"},
    "geometry": {"enum": ["unit_quaternion", "unit_vector"],
                 "description": "orientation geometry; default from the length of orientation (4: unit_quaternion)"}
  },
  "examples": [{"attractor": [0.5, -0.2, 0.3], "gain": 0.5, "orientation": [1.0, 0.0, 0.0, 0.0], "orientation_gain": 0.5}],
  "required": ["attractor", "orientation"],
  "additionalProperties": false
})json";

double gain_in_unit_interval(segue::config::Object &config, const char *key) {
   const double g = config.number(key, 1.0);
   if (g < 0.0 || g > 1.0)
      throw segue::ConfigError(key, "expected a number in [0, 1], got " + std::to_string(g));
   return g;
}

double read_max_angle(segue::config::Object &config) {
   const double a = config.number("max_angle", 0.0);
   if (!(a >= 0.0) || !std::isfinite(a))
      throw segue::ConfigError("max_angle", "expected an angle >= 0 [rad] (0: no limit)");
   return a;
}

constexpr const char *orientation_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.ds_linear_orientation config",
  "type": "object",
  "properties": {
    "orientation": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 4,
                    "description": "orientation attractor: unit vector (2 or 3) or unit quaternion (w, x, y, z)"},
    "orientation_gain": {"type": "number", "minimum": 0, "maximum": 1, "default": 1,
                         "description": "fraction of the angle to the attractor turned per evaluation (1: the desired orientation is the attractor itself, a constant target)"},
    "max_angle": {"type": "number", "minimum": 0, "default": 0,
                  "description": "speed saturation: the desired orientation is at most this angle [rad] from the current one (0: no limit)"},
    "geometry": {"enum": ["unit_quaternion", "unit_vector"],
                 "description": "orientation geometry; default from the length of orientation (4: unit_quaternion)"}
  },
  "examples": [{"orientation": [0.0, -1.0]}, {"orientation": [1.0, 0.0, 0.0, 0.0], "orientation_gain": 0.5, "max_angle": 0.1}],
  "required": ["orientation"],
  "additionalProperties": false
})json";

using segue::quaternion::multiply;

// The orientation attractor shared by both skills: the geodesic step of orientation_gain of the way
// to the target (at most max_angle), on a unit quaternion, a planar or a 3-D unit vector.
class OrientationAttractor {
 public:
   double gain = 1.0, max_angle = 0.0;

   // Reads "orientation" and "geometry" (gain and max_angle are read by the caller, in its order).
   void read_target(segue::config::Object &config) {
      const std::vector<double> o = config.vector("orientation");
      if (config.has("geometry")) {
         const std::string g = config.string("geometry");
         if (g == "unit_quaternion")
            geometry_ = SEGUE_GEOMETRY_UNIT_QUATERNION;
         else if (g == "unit_vector")
            geometry_ = SEGUE_GEOMETRY_UNIT_VECTOR;
         else
            throw segue::ConfigError("geometry", "expected \"unit_quaternion\" or "
                                                 "\"unit_vector\", got \"" +
                                                     g + "\"");
      } else {
         geometry_ = o.size() == 4 ? SEGUE_GEOMETRY_UNIT_QUATERNION : SEGUE_GEOMETRY_UNIT_VECTOR;
      }
      if (geometry_ == SEGUE_GEOMETRY_UNIT_QUATERNION && o.size() != 4)
         throw segue::ConfigError("orientation", "a unit quaternion needs 4 numbers (w, x, y, z), "
                                                 "got " +
                                                     std::to_string(o.size()));
      if (geometry_ == SEGUE_GEOMETRY_UNIT_VECTOR && o.size() != 2 && o.size() != 3)
         throw segue::ConfigError("orientation", "a unit vector needs 2 or 3 numbers, got " +
                                                     std::to_string(o.size()));
      double norm = 0.0;
      for (double v : o)
         norm += v * v;
      norm = std::sqrt(norm);
      if (std::abs(norm - 1.0) > 1e-6)
         throw segue::ConfigError("orientation", "expected unit norm, got " + std::to_string(norm));
      dim_ = o.size();
      for (std::size_t i = 0; i < dim_; ++i)
         target_[i] = o[i] / norm;
   }

   segue_geometry_t geometry() const noexcept { return geometry_; }
   std::size_t      dim() const noexcept { return dim_; }

   // desired orientation o one step from the state `in`; `skill` names the skill in the error.
   segue_status_t step(std::span<const double> in,
                       std::span<double>       o,
                       const char             *skill,
                       segue::ErrorSink       &err) const {
      std::array<double, 4> q{};
      double                norm = 0.0;
      for (std::size_t i = 0; i < dim_; ++i)
         norm += in[i] * in[i];
      norm = std::sqrt(norm);
      if (!(norm > 1e-9))
         return err.fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: the orientation state has zero norm",
                         skill);
      for (std::size_t i = 0; i < dim_; ++i)
         q[i] = in[i] / norm;
      if (geometry_ == SEGUE_GEOMETRY_UNIT_QUATERNION)
         step_quaternion(q, o);
      else if (dim_ == 2)
         step_circle(q, o);
      else
         step_sphere(q, o);
      return SEGUE_OK;
   }

 private:
   // The angle to turn toward the attractor this evaluation, for an error of `angle` >= 0.
   double turn(double angle) const noexcept {
      const double a = gain * angle;
      return max_angle > 0.0 ? std::min(a, max_angle) : a;
   }

   // World-frame error r = q* q^-1 on the shortest path, then desired = exp(k log r) q.
   void step_quaternion(const std::array<double, 4> &q, std::span<double> o) const noexcept {
      std::array<double, 4> t = target_;
      if (t[0] * q[0] + t[1] * q[1] + t[2] * q[2] + t[3] * q[3] < 0.0)
         for (double &v : t)
            v = -v;
      const std::array<double, 4> r = multiply(t, {q[0], -q[1], -q[2], -q[3]});
      const double                vn = std::sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
      const double                angle = 2.0 * std::atan2(vn, r[0]); // in [0, pi]
      std::array<double, 4>       step{1.0, 0.0, 0.0, 0.0};
      if (vn > 0.0) {
         const double half = 0.5 * turn(angle);
         const double s = std::sin(half) / vn;
         step = {std::cos(half), r[1] * s, r[2] * s, r[3] * s};
      }
      const std::array<double, 4> d = multiply(step, q);
      for (std::size_t i = 0; i < 4; ++i)
         o[i] = d[i];
   }

   // Rotate by the gain times the signed angle from v to v*.
   void step_circle(const std::array<double, 4> &v, std::span<double> o) const noexcept {
      const double angle =
          std::atan2(v[0] * target_[1] - v[1] * target_[0], v[0] * target_[0] + v[1] * target_[1]);
      const double a = std::copysign(turn(std::abs(angle)), angle);
      o[0] = std::cos(a) * v[0] - std::sin(a) * v[1];
      o[1] = std::sin(a) * v[0] + std::cos(a) * v[1];
   }

   // Rodrigues rotation about v x v* by the gain times the angle between them.
   void step_sphere(const std::array<double, 4> &v, std::span<double> o) const noexcept {
      const std::array<double, 4> &t = target_;
      std::array<double, 3>        axis = {v[1] * t[2] - v[2] * t[1], v[2] * t[0] - v[0] * t[2],
                                           v[0] * t[1] - v[1] * t[0]};
      double       s = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      const double c = v[0] * t[0] + v[1] * t[1] + v[2] * t[2];
      const double angle = std::atan2(s, c);
      if (s < 1e-12) {
         if (c > 0.0) { // already there
            for (std::size_t i = 0; i < 3; ++i)
               o[i] = v[i];
            return;
         }
         // Antipodal: any perpendicular axis is a geodesic; take the one off the least-aligned
         // coordinate axis so the choice is deterministic.
         std::size_t k = 0;
         for (std::size_t i = 1; i < 3; ++i)
            if (std::abs(v[i]) < std::abs(v[k]))
               k = i;
         std::array<double, 3> e{0.0, 0.0, 0.0};
         e[k] = 1.0;
         axis = {v[1] * e[2] - v[2] * e[1], v[2] * e[0] - v[0] * e[2], v[0] * e[1] - v[1] * e[0]};
         s = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      }
      for (double &a : axis)
         a /= s;
      const double a = turn(angle);
      const double ca = std::cos(a), sa = std::sin(a);
      // axis is perpendicular to v, so Rodrigues reduces to v cos a + (axis x v) sin a.
      const std::array<double, 3> kxv = {axis[1] * v[2] - axis[2] * v[1],
                                         axis[2] * v[0] - axis[0] * v[2],
                                         axis[0] * v[1] - axis[1] * v[0]};
      for (std::size_t i = 0; i < 3; ++i)
         o[i] = v[i] * ca + kxv[i] * sa;
   }

   segue_geometry_t      geometry_ = SEGUE_GEOMETRY_UNIT_QUATERNION;
   std::size_t           dim_ = 4;
   std::array<double, 4> target_{};
};

class DsLinear final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.ds_linear",
       "Linear attractor DS",
       "1.0.0",
       "Segue",
       "Linear attractor dynamical system: desired position = x + gain * (attractor - x); "
       "desired orientation = the geodesic point orientation_gain of the way to the orientation "
       "attractor (unit quaternion or unit vector).",
       ds_linear_schema,
       ""};
   static constexpr segue_channel_t channels[] = {
       segue::channel(
           "position", SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET),
       segue::channel(
           "orientation", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit DsLinear(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");
      attractor_ = config.vector("attractor");
      if (attractor_.empty() || attractor_.size() > 4096)
         throw segue::ConfigError("attractor", "expected 1 or more numbers");
      gain_ = gain_in_unit_interval(config, "gain");
      orientation_.gain = gain_in_unit_interval(config, "orientation_gain");
      max_step_ = config.number("max_step", 0.0);
      if (!(max_step_ >= 0.0) || !std::isfinite(max_step_))
         throw segue::ConfigError("max_step", "expected a number >= 0 (0: no limit)");
      orientation_.max_angle = read_max_angle(config);
      orientation_.read_target(config);
      config.finish();

      resolve_channel(0, SEGUE_GEOMETRY_EUCLIDEAN, static_cast<uint32_t>(attractor_.size()));
      resolve_channel(1, orientation_.geometry(), static_cast<uint32_t>(orientation_.dim()));
   }

   segue_status_t evaluate(const segue::State &state,
                           double,
                           std::span<double> out,
                           segue::ErrorSink &err) override {
      const auto x = input(state, 0);
      auto       p = output(out, 0);
      double     step2 = 0.0;
      for (std::size_t i = 0; i < x.size(); ++i)
         step2 += (attractor_[i] - x[i]) * (attractor_[i] - x[i]);
      const double step = gain_ * std::sqrt(step2);
      const double scale = max_step_ > 0.0 && step > max_step_ ? gain_ * max_step_ / step : gain_;
      for (std::size_t i = 0; i < x.size(); ++i)
         p[i] = x[i] + scale * (attractor_[i] - x[i]);
      return orientation_.step(input(state, 1), output(out, 1), "segue.ds_linear", err);
   }

 private:
   std::vector<double>  attractor_;
   double               gain_ = 1.0, max_step_ = 0.0;
   OrientationAttractor orientation_;
};

// The orientation part of segue.ds_linear alone: one channel, a linear attractor on an orientation.
class DsLinearOrientation final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.ds_linear_orientation",
       "Linear attractor DS on an orientation",
       "1.0.0",
       "Segue",
       "The orientation part of segue.ds_linear alone: desired orientation = the geodesic point "
       "orientation_gain of the way to the orientation attractor (unit quaternion or unit "
       "vector); orientation_gain 1 (the default) makes it a constant orientation target.",
       orientation_schema,
       ""};
   static constexpr segue_channel_t channels[] = {segue::channel(
       "orientation", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit DsLinearOrientation(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");
      orientation_.gain = gain_in_unit_interval(config, "orientation_gain");
      orientation_.max_angle = read_max_angle(config);
      orientation_.read_target(config);
      config.finish();
      resolve_channel(0, orientation_.geometry(), static_cast<uint32_t>(orientation_.dim()));
   }

   segue_status_t evaluate(const segue::State &state,
                           double,
                           std::span<double> out,
                           segue::ErrorSink &err) override {
      return orientation_.step(input(state, 0), output(out, 0), "segue.ds_linear_orientation", err);
   }

 private:
   OrientationAttractor orientation_;
};

} // namespace

SEGUE_EXPORT_SKILLS(DsLinear, DsLinearOrientation);
