// segue.gripper: drives N joints (typically fingers) toward one named joint-position target
// ("open", "close", or any name the config defines), optionally rate-limited, and reports its
// progress (running / converged / grasped / failed) through the "segue.status/1" extension.
#include <segue/abi/ext/status.h>
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr const char *gripper_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.gripper config",
  "type": "object",
  "properties": {
    "joints": {"type": "integer", "minimum": 1,
               "description": "number of joints; optional, inferred from the targets"},
    "targets": {"type": "object", "minProperties": 1,
                "additionalProperties": {"type": "array", "items": {"type": "number"},
                                         "minItems": 1},
                "description": "named joint-position targets [rad], e.g. open and close"},
    "target": {"type": "string",
               "description": "the target this instance drives; optional if only one is defined"},
    "max_velocity": {"type": "number", "exclusiveMinimum": 0,
                     "description": "rad/s; desired = q + clamp(target - q, +-max_velocity*dt)"},
    "grasp": {"type": "object",
              "properties": {
                "joint": {"type": "integer", "minimum": 0,
                          "description": "the width joint; success is then one [lo, hi]"},
                "success": {"type": "array",
                            "description": "[lo, hi] for the width joint, or one [lo, hi] per joint"},
                "tolerance": {"type": "number", "exclusiveMinimum": 0, "default": 0.001,
                              "description": "converged when |target - q| <= tolerance (rad)"},
                "stall_velocity": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
                                   "description": "stopped when every |dq/dt| <= this (rad/s)"}},
              "additionalProperties": false,
              "description": "segue.status/1: grasped = stopped inside success, failed = stopped outside"}
  },
  "examples": [{"targets": {"open": [0.0, 0.0], "close": [1.0, -1.0]}, "target": "close", "max_velocity": 2.0},
               {"targets": {"open": [0.0, 0.0, 0.0, 0.0, 0.0], "close": [1.4, 1.6, 1.6, 1.6, 1.6]},
                "target": "close", "max_velocity": 1.5,
                "grasp": {"success": [[0.3, 1.2], [0.4, 1.4], [0.4, 1.4], [0.4, 1.4], [0.4, 1.4]]}}],
  "required": ["targets"],
  "additionalProperties": false
})json";

class Gripper final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.gripper",
       "Gripper joint target",
       "1.0.0",
       "Segue",
       "Joint-position target for N joints (e.g. open or close a gripper): desired = target, or "
       "q + clamp(target - q, +-max_velocity*dt) with a velocity limit.",
       gripper_schema,
       ""};
   static constexpr segue_channel_t channels[] = {segue::channel(
       "joints", SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit Gripper(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");

      std::optional<long> joints;
      if (config.has("joints")) {
         joints = config.integer("joints");
         if (*joints < 1 || *joints > 4096)
            throw segue::ConfigError("joints",
                                     "expected an integer >= 1, got " + std::to_string(*joints));
      }

      segue::config::Object targets = config.object("targets");
      if (targets.json().empty())
         throw segue::ConfigError("targets", "define at least one named target");
      std::string selected;
      if (config.has("target")) {
         selected = config.string("target");
         if (!targets.has(selected)) {
            std::string names;
            for (auto it = targets.json().begin(); it != targets.json().end(); ++it)
               names += (names.empty() ? "" : ", ") + it.key();
            throw segue::ConfigError(
                "target", "'" + selected + "' is not one of the defined targets (" + names + ")");
         }
      } else if (targets.json().size() == 1) {
         selected = targets.json().begin().key();
      } else {
         throw segue::ConfigError("target", "missing: several targets are defined, name the one "
                                            "this instance drives");
      }
      // Every target is checked (not only the selected one) so a typo anywhere fails early.
      // Without "joints" the targets must agree with each other: a mismatch names both.
      const bool  joints_given = joints.has_value();
      std::string first_target;
      for (auto it = targets.json().begin(); it != targets.json().end(); ++it) {
         const std::size_t   n = joints_given ? static_cast<std::size_t>(*joints) : 0;
         std::vector<double> values = targets.vector(it.key(), n);
         if (values.empty())
            throw segue::ConfigError(targets.key(it.key()), "expected at least one joint value");
         if (!joints) {
            joints = static_cast<long>(values.size());
            first_target = it.key();
         } else if (values.size() != static_cast<std::size_t>(*joints)) {
            throw segue::ConfigError(
                targets.key(it.key()),
                "has " + std::to_string(values.size()) + " joint values, '" + first_target +
                    "' has " + std::to_string(*joints) +
                    "; every target drives the same joints (set \"joints\" to say how many)");
         }
         if (it.key() == selected)
            target_ = std::move(values);
      }
      targets.finish();

      if (config.has("max_velocity")) {
         max_velocity_ = config.number("max_velocity");
         if (!(max_velocity_ > 0.0))
            throw segue::ConfigError("max_velocity", "expected a number > 0 (rad/s)");
      }
      if (config.has("grasp"))
         read_grasp(config.object("grasp"));
      config.finish();
      previous_.assign(target_.size(), 0.0);
      resolve_channel(0, SEGUE_GEOMETRY_EUCLIDEAN, static_cast<uint32_t>(target_.size()));
   }

   segue_status_t
   evaluate(const segue::State &state, double, std::span<double> out, segue::ErrorSink &) override {
      const auto q = input(state, 0);
      auto       desired = output(out, 0);
      if (max_velocity_ > 0.0) {
         const double step = std::max(0.0, max_velocity_ * state.dt);
         for (std::size_t i = 0; i < q.size(); ++i)
            desired[i] = q[i] + std::clamp(target_[i] - q[i], -step, step);
      } else {
         std::copy(target_.begin(), target_.end(), desired.begin());
      }
      update_progress(q, state.dt);
      return SEGUE_OK;
   }

   void reset() override {
      progress_ = SEGUE_PROGRESS_RUNNING;
      has_previous_ = false;
   }

   const void *extension(std::string_view id) const noexcept override {
      static constexpr segue_status_extension_t table = {&Gripper::get_progress};
      return id == SEGUE_STATUS_EXTENSION_ID ? &table : nullptr;
   }

 private:
   void read_grasp(segue::config::Object grasp) {
      const std::size_t n = target_.size();
      tolerance_ = grasp.number("tolerance", 1e-3);
      if (!(tolerance_ > 0.0))
         throw segue::ConfigError(grasp.key("tolerance"), "expected a number > 0 (rad)");
      stall_velocity_ = grasp.number("stall_velocity", 0.01);
      if (!(stall_velocity_ > 0.0))
         throw segue::ConfigError(grasp.key("stall_velocity"), "expected a number > 0 (rad/s)");
      const auto &success = grasp.at("success");
      const auto  pair = [&](const nlohmann::json &j, const std::string &key) {
         const auto v = segue::config::Object::to_vector(j, key, 2);
         if (!(v[0] <= v[1]))
            throw segue::ConfigError(key, "expected [lo, hi] with lo <= hi");
         return std::pair<double, double>{v[0], v[1]};
      };
      if (grasp.has("joint")) {
         const long j = grasp.integer("joint");
         if (j < 0 || std::size_t(j) >= n)
            throw segue::ConfigError(grasp.key("joint"), "expected a joint index in [0, " +
                                                             std::to_string(n - 1) + "]");
         window_joints_ = {std::size_t(j)};
         window_ = {pair(success, grasp.key("success"))};
      } else {
         if (!success.is_array() || success.size() != n)
            throw segue::ConfigError(grasp.key("success"),
                                     "expected " + std::to_string(n) +
                                         " [lo, hi] pairs (one per joint), or give 'joint' and "
                                         "one [lo, hi]");
         for (std::size_t i = 0; i < n; ++i) {
            window_joints_.push_back(i);
            window_.push_back(
                pair(success[i], grasp.key("success") + "[" + std::to_string(i) + "]"));
         }
      }
      grasp.finish();
   }

   // converged: at the target; otherwise, once every joint has stopped, grasped if the window
   // joints are inside their success window, failed if not (no window: still running).
   void update_progress(std::span<const double> q, double dt) noexcept {
      double error = 0.0, speed = 0.0;
      for (std::size_t i = 0; i < q.size(); ++i) {
         error = std::max(error, std::abs(target_[i] - q[i]));
         if (has_previous_ && dt > 0.0)
            speed = std::max(speed, std::abs(q[i] - previous_[i]) / dt);
         previous_[i] = q[i];
      }
      const bool stopped = has_previous_ && dt > 0.0 && speed <= stall_velocity_;
      has_previous_ = true;
      if (error <= tolerance_) {
         progress_ = SEGUE_PROGRESS_CONVERGED;
      } else if (stopped && !window_.empty()) {
         bool inside = true;
         for (std::size_t k = 0; k < window_.size(); ++k) {
            const double v = q[window_joints_[k]];
            inside = inside && v >= window_[k].first && v <= window_[k].second;
         }
         progress_ = inside ? SEGUE_PROGRESS_GRASPED : SEGUE_PROGRESS_FAILED;
      } else {
         progress_ = SEGUE_PROGRESS_RUNNING;
      }
   }

   static segue_status_t SEGUE_ABI get_progress(const segue_skill_t *self,
                                                segue_progress_t    *progress,
                                                segue_error_t       *err) noexcept {
      segue::ErrorSink sink(err);
      if (self == nullptr || self->plugin_data == nullptr || progress == nullptr)
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "get_progress: self or progress is NULL");
      const auto *gripper = dynamic_cast<const Gripper *>(&segue::plugin_detail::skill_of(self));
      if (gripper == nullptr)
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "get_progress: not a segue.gripper");
      *progress = gripper->progress_;
      return SEGUE_OK;
   }

   std::vector<double>                    target_;
   double                                 max_velocity_ = 0.0; // 0: no limit
   double                                 tolerance_ = 1e-3, stall_velocity_ = 0.01;
   std::vector<std::size_t>               window_joints_;
   std::vector<std::pair<double, double>> window_;   // per window joint; empty: no grasp window
   std::vector<double>                    previous_; // q of the last evaluate
   bool                                   has_previous_ = false;
   segue_progress_t                       progress_ = SEGUE_PROGRESS_RUNNING;
};

} // namespace

SEGUE_EXPORT_SKILLS(Gripper);
