// org.segue.test.faulty: a linear attractor on a euclidean quantity that misbehaves on purpose
// after a number of evaluate() calls — returns an error, writes NaN, overruns a time budget by
// busy-waiting, or allocates on the heap (for `segue bench`'s allocation count). Used by
// tests/faults to check that the executor excludes it and the rest of its group takes over.
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace {

constexpr const char *schema = R"json({
  "type": "object",
  "properties": {
    "attractor": {"type": "array", "items": {"type": "number"}, "minItems": 1},
    "gain": {"type": "number", "minimum": 0, "maximum": 1},
    "fault": {"enum": ["none", "error", "nan", "slow", "allocate"]},
    "after": {"type": "integer", "minimum": 0, "description": "good evaluate() calls before the fault"},
    "busy_us": {"type": "number", "minimum": 0, "description": "slow: microseconds spent per call"}
  },
  "required": ["attractor"],
  "examples": [{"attractor": [1.0, 2.0], "gain": 0.5}],
  "additionalProperties": false
})json";

class Faulty final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{"org.segue.test.faulty",
                                          "Fault injector",
                                          "1.0.0",
                                          "Segue tests",
                                          "A linear attractor that fails on purpose (tests only).",
                                          schema,
                                          ""};
   static constexpr segue_channel_t  channels[] = {segue::channel(
        "position", SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit Faulty(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");
      attractor_ = config.vector("attractor");
      gain_ = config.number("gain", 1.0);
      fault_ = config.has("fault") ? config.string("fault") : "none";
      if (fault_ != "none" && fault_ != "error" && fault_ != "nan" && fault_ != "slow" &&
          fault_ != "allocate")
         throw segue::ConfigError("fault", "expected none, error, nan, slow or allocate");
      after_ = config.has("after") ? config.integer("after") : 0;
      busy_us_ = config.number("busy_us", 2000.0);
      config.finish();
      resolve_channel(0, SEGUE_GEOMETRY_EUCLIDEAN, static_cast<uint32_t>(attractor_.size()));
   }

   void reset() override { calls_ = 0; }

   segue_status_t evaluate(const segue::State &state,
                           double,
                           std::span<double> out,
                           segue::ErrorSink &err) override {
      const auto x = input(state, 0);
      auto       p = output(out, 0);
      for (std::size_t i = 0; i < x.size(); ++i)
         p[i] = x[i] + gain_ * (attractor_[i] - x[i]);
      if (calls_++ < after_ || fault_ == "none")
         return SEGUE_OK;
      if (fault_ == "error")
         return err.fail(SEGUE_ERR_INTERNAL, "injected failure");
      if (fault_ == "allocate") {
         // One heap allocation per call, through malloc (as Eigen allocates), that the optimizer
         // may not remove: the result feeds the output.
         auto *scratch = static_cast<volatile double *>(std::malloc(sizeof(double)));
         *scratch = p[0];
         p[0] = *scratch;
         std::free(const_cast<double *>(scratch));
         return SEGUE_OK;
      }
      if (fault_ == "nan") {
         p[0] = std::numeric_limits<double>::quiet_NaN();
         return SEGUE_OK;
      }
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::duration<double, std::micro>(busy_us_);
      while (std::chrono::steady_clock::now() < until) {
      }
      return SEGUE_OK;
   }

 private:
   std::vector<double> attractor_;
   double              gain_ = 1.0;
   std::string         fault_;
   long                after_ = 0;
   long                calls_ = 0;
   double              busy_us_ = 2000.0;
};

} // namespace

SEGUE_EXPORT_SKILLS(Faulty);
