// org.example.reach: drives a euclidean quantity of any dimension towards a goal.
//   desired position = x + gain * (goal - x)
// The number of values follows the config's goal (the channel's dim is SEGUE_DIM_CONFIGURED in
// the factory descriptor and resolved by the constructor).
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>

#include <vector>

namespace {

// The config's JSON Schema. `examples` is what `segue check-plugin` creates instances with.
constexpr const char *reach_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "org.example.reach config",
  "type": "object",
  "properties": {
    "goal": {"type": "array", "items": {"type": "number"}, "minItems": 1,
             "description": "the goal position; its length is the channel's dimension"},
    "gain": {"type": "number", "minimum": 0, "maximum": 1, "default": 1,
             "description": "fraction of the error removed per evaluation"}
  },
  "required": ["goal"],
  "additionalProperties": false,
  "examples": [{"goal": [0.5, -0.25]}, {"goal": [1.0, 2.0, 3.0], "gain": 0.2}]
})json";

class Reach final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{
       "org.example.reach",                         // id: reverse-DNS, unique
       "Reach a goal",                              // name
       "1.0.0",                                     // the skill's version
       "Example Corp",                              // vendor
       "Desired position = x + gain * (goal - x).", // description
       reach_schema,                                // config schema
       ""};                                         // url
   static constexpr segue_channel_t channels[] = {segue::channel(
       "position", SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   // Runs in create(): parse and check everything, allocate everything. Throwing
   // segue::ConfigError makes create() fail with SEGUE_ERR_INVALID_CONFIG and the key's name.
   explicit Reach(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");
      goal_ = config.vector("goal");
      if (goal_.empty() || goal_.size() > 1024)
         throw segue::ConfigError("goal", "expected 1 to 1024 numbers");
      gain_ = config.number("gain", 1.0);
      if (!(gain_ >= 0.0 && gain_ <= 1.0))
         throw segue::ConfigError("gain", "expected a number in [0, 1]");
      config.finish(); // unknown keys are errors
      resolve_channel(0, SEGUE_GEOMETRY_EUCLIDEAN, static_cast<uint32_t>(goal_.size()));
   }

   // Runs every control step: no allocation, no locks, no I/O. Sizes, phase and finiteness of
   // the state were checked by the SDK before this is called; outputs are checked after.
   segue_status_t evaluate(const segue::State &state,
                           double /*phase*/,
                           std::span<double> out,
                           segue::ErrorSink &) override {
      const auto x = input(state, 0);
      auto       desired = output(out, 0);
      for (std::size_t i = 0; i < x.size(); ++i)
         desired[i] = x[i] + gain_ * (goal_[i] - x[i]);
      return SEGUE_OK;
   }

 private:
   std::vector<double> goal_;
   double              gain_ = 1.0;
};

} // namespace

// The library's one exported symbol: entry, factory and exception-safe trampolines.
SEGUE_EXPORT_SKILLS(Reach);
