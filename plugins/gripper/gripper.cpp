// segue.gripper: drives N joints (typically fingers) toward one named joint-position target
// ("open", "close", or any name the config defines), optionally rate-limited.
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>

#include <algorithm>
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
                     "description": "rad/s; desired = q + clamp(target - q, +-max_velocity*dt)"}
  },
  "examples": [{"targets": {"open": [0.0, 0.0], "close": [1.0, -1.0]}, "target": "close", "max_velocity": 2.0}],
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
      for (auto it = targets.json().begin(); it != targets.json().end(); ++it) {
         const std::size_t   n = joints ? static_cast<std::size_t>(*joints) : 0;
         std::vector<double> values = targets.vector(it.key(), n);
         if (values.empty())
            throw segue::ConfigError(targets.key(it.key()), "expected at least one joint value");
         if (!joints)
            joints = static_cast<long>(values.size());
         else if (values.size() != static_cast<std::size_t>(*joints))
            throw segue::ConfigError(targets.key(it.key()), "expected " + std::to_string(*joints) +
                                                                " numbers, got " +
                                                                std::to_string(values.size()));
         if (it.key() == selected)
            target_ = std::move(values);
      }
      targets.finish();

      if (config.has("max_velocity")) {
         max_velocity_ = config.number("max_velocity");
         if (!(max_velocity_ > 0.0))
            throw segue::ConfigError("max_velocity", "expected a number > 0 (rad/s)");
      }
      config.finish();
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
      return SEGUE_OK;
   }

 private:
   std::vector<double> target_;
   double              max_velocity_ = 0.0; // 0: no limit
};

} // namespace

SEGUE_EXPORT_SKILLS(Gripper);
