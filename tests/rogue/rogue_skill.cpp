// A rogue skill library for the host's own robustness (tests/rogue/test_rogue.py): built once per
// ROGUE_* macro. The loading rogues misbehave in a static constructor (throw, abort, print to
// stdout, hang, grow their memory without end) and provide org.segue.rogue.<kind>; the run-time
// rogue (ROGUE_RUNTIME) is a linear attractor whose evaluate() misbehaves as its config says
// ("exit": calls exit(0); "sleep": sleeps 2 s per call; "print": writes to stdout; "abort";
// "segv": a segmentation fault; "double_free": frees a block twice, which glibc's heap checks
// abort) after `after` good calls, or, with "in": "create" / "reset" / "destroy", in its
// constructor, reset() or destructor instead.
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifndef ROGUE_ID
#error "ROGUE_ID is set by tests/rogue/CMakeLists.txt"
#endif

namespace {

#if defined(ROGUE_CTOR_THROW) || defined(ROGUE_CTOR_ABORT) || defined(ROGUE_CTOR_PRINT) ||         \
    defined(ROGUE_CTOR_HANG) || defined(ROGUE_CTOR_GROW)
struct Constructor {
   Constructor() {
#if defined(ROGUE_CTOR_THROW)
      throw std::runtime_error("rogue: thrown from a static constructor");
#elif defined(ROGUE_CTOR_ABORT)
      std::abort();
#elif defined(ROGUE_CTOR_PRINT)
      std::printf("rogue: printed to stdout by a static constructor\n");
      std::fflush(stdout);
#elif defined(ROGUE_CTOR_HANG)
      std::this_thread::sleep_for(std::chrono::hours(1));
#elif defined(ROGUE_CTOR_GROW)
      for (int i = 0; i < 256; ++i) { // 16 MiB blocks, touched, up to 4 GiB; then waits
         auto *block = static_cast<volatile char *>(std::malloc(std::size_t{16} << 20));
         for (std::size_t k = 0; block != nullptr && k < (std::size_t{16} << 20); k += 4096)
            block[k] = 1;
      }
      std::this_thread::sleep_for(std::chrono::hours(1));
#endif
   }
};
const Constructor constructor;
#endif

constexpr const char *schema = R"json({
  "type": "object",
  "properties": {
    "attractor": {"type": "array", "items": {"type": "number"}, "minItems": 1},
    "fault": {"enum": ["none", "exit", "sleep", "print", "abort", "segv", "double_free"]},
    "after": {"type": "integer", "minimum": 0},
    "in": {"enum": ["evaluate", "create", "reset", "destroy"]}
  },
  "required": ["attractor"],
  "examples": [{"attractor": [1.0, 2.0]}],
  "additionalProperties": false
})json";

class Rogue final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{ROGUE_ID,
                                          "Rogue",
                                          "1.0.0",
                                          "Segue tests",
                                          "A skill that misbehaves on purpose (tests only).",
                                          schema,
                                          ""};
   static constexpr segue_channel_t  channels[] = {segue::channel(
        "position", SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit Rogue(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");
      attractor_ = config.vector("attractor");
      fault_ = config.has("fault") ? config.string("fault") : "none";
      after_ = config.has("after") ? config.integer("after") : 0;
      in_ = config.has("in") ? config.string("in") : "evaluate";
      config.finish();
      resolve_channel(0, SEGUE_GEOMETRY_EUCLIDEAN, static_cast<uint32_t>(attractor_.size()));
      if (in_ == "create")
         misbehave();
   }
   ~Rogue() override {
      if (in_ == "destroy")
         misbehave();
   }

   void reset() override {
      calls_ = 0;
      if (in_ == "reset")
         misbehave();
   }

   segue_status_t
   evaluate(const segue::State &state, double, std::span<double> out, segue::ErrorSink &) override {
      const auto x = input(state, 0);
      auto       p = output(out, 0);
      for (std::size_t i = 0; i < x.size(); ++i)
         p[i] = attractor_[i];
      if (calls_++ < after_ || in_ != "evaluate")
         return SEGUE_OK;
      misbehave();
      return SEGUE_OK;
   }

 private:
   void misbehave() const {
      if (fault_ == "exit")
         std::exit(0);
      if (fault_ == "sleep")
         std::this_thread::sleep_for(std::chrono::seconds(2));
      if (fault_ == "print") {
         std::printf("rogue: printed to stdout by evaluate\n");
         std::fflush(stdout);
      }
      if (fault_ == "abort")
         std::abort();
      if (fault_ == "segv")
         std::raise(SIGSEGV);
      if (fault_ == "double_free") {
         void *volatile block = std::malloc(64);
         std::free(block);
         std::free(block);
      }
   }

   std::vector<double> attractor_;
   std::string         fault_;
   std::string         in_;
   long                after_ = 0;
   long                calls_ = 0;
};

} // namespace

SEGUE_EXPORT_SKILLS(Rogue);
