// The rogues' gallery: ONE hand-written skill plugin (raw C ABI, no segue/plugin.hpp, so nothing
// protects it), compiled once per rule with a ROGUE_<RULE> define that breaks exactly that rule.
// Without a define it is a well-behaved plugin that passes every check (target rogue_none).
//
// The skill "org.segue.rogue.follow": one euclidean channel of dim 3, level target; a first-order
// filter y += 0.5 (goal - y) blended with the measured state by the phase. Config {"goal":[x,y,z]}.
#include <segue/abi/segue.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

namespace {

constexpr uint32_t kDim = 3;

const char *const kSchema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "type": "object",
  "properties": {"goal": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}},
  "required": ["goal"],
  "additionalProperties": false,
  "examples": [{"goal": [0.5, -0.25, 1.0]}]
})json";

const segue_channel_t  kChannel = {sizeof(segue_channel_t), "position", SEGUE_GEOMETRY_EUCLIDEAN,
                                   kDim, SEGUE_LEVEL_TARGET};
const segue_channel_t *kChannels[] = {&kChannel};

const segue_descriptor_t kDescriptor = {sizeof(segue_descriptor_t),
                                        "org.segue.rogue.follow",
                                        "Rogue follow",
                                        "1.0.0",
                                        "Segue tests",
                                        "conformance test plugin",
                                        kSchema,
                                        1,
                                        kChannels,
                                        nullptr,
                                        nullptr};
#ifdef ROGUE_DUPLICATE_IDS
const segue_descriptor_t *const kDescriptors[] = {&kDescriptor, &kDescriptor};
#else
const segue_descriptor_t *const kDescriptors[] = {&kDescriptor};
#endif
constexpr uint32_t kCount = sizeof kDescriptors / sizeof kDescriptors[0];

struct Follow {
   segue_skill_t abi{};
   double        goal[kDim]{};
   double        y[kDim]{};
   unsigned      calls = 0;
};

#ifdef ROGUE_GLOBAL_STATE
double g_y[kDim]; // shared by every instance: breaks determinism
#define FILTER(self) g_y
#else
#define FILTER(self) (self)->y
#endif

segue_status_t fail(segue_error_t *err, segue_status_t code, const char *message) {
   if (err != nullptr) {
      err->code = code;
      std::snprintf(err->message, sizeof err->message, "%s", message);
   }
   return code;
}

segue_status_t SEGUE_ABI follow_reset(const segue_skill_t *self, segue_error_t *) {
   [[maybe_unused]] auto *f = static_cast<Follow *>(self->plugin_data);
#ifndef ROGUE_BROKEN_RESET
   for (uint32_t i = 0; i < kDim; ++i)
      FILTER(f)[i] = 0.0;
#else
   (void)f;
#endif
   return SEGUE_OK;
}

#ifdef ROGUE_HANG
volatile bool g_forever = true;
#endif
#ifdef ROGUE_GROW_MEMORY
volatile bool g_forever = true;
// Touches up to 4 GiB in 16 MiB blocks, then spins: a timeout whose cause is memory (a checker
// kills it long before the end).
void grow_then_spin() {
   constexpr std::size_t block = std::size_t{16} << 20;
   for (int i = 0; i < 256 && g_forever; ++i) {
      auto *p = static_cast<volatile char *>(std::malloc(block));
      for (std::size_t k = 0; p != nullptr && k < block; k += 4096)
         p[k] = 1;
   }
   while (g_forever) {
   }
}
#endif
#ifdef ROGUE_MISSING_DEPENDENCY
extern "C" double segue_test_gone_value(void); // in a library on no loader path
#endif

segue_status_t SEGUE_ABI follow_evaluate(const segue_skill_t *self,
                                         const segue_state_t *state,
                                         double               phase,
                                         double              *out,
                                         uint32_t             out_size,
                                         segue_error_t       *err)
#ifndef ROGUE_THROW
    noexcept
#endif
{
#ifndef ROGUE_IGNORE_ARGUMENTS
   if (self == nullptr || state == nullptr || out == nullptr ||
       state->struct_size < SEGUE_STATE_SIZE_1_0 || state->values == nullptr)
      return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "NULL argument or short state");
   if (state->values_size != kDim || out_size != kDim)
      return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "wrong state or output size");
   if (!(phase >= 0.0 && phase <= 1.0))
      return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "phase outside [0, 1]");
   for (uint32_t i = 0; i < kDim; ++i)
      if (!std::isfinite(state->values[i]))
         return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "non-finite state value");
#else
   (void)out_size;
#endif
   auto *f = static_cast<Follow *>(self->plugin_data);
#ifdef ROGUE_SEGFAULT
   if (phase > 0.5)
      *static_cast<volatile double *>(nullptr) = 1.0;
#endif
#ifdef ROGUE_THROW
   if (phase > 0.5)
      throw std::runtime_error("rogue: thrown through the C ABI");
#endif
#ifdef ROGUE_HANG
   while (g_forever && phase > 0.5) {
   }
#endif
#ifdef ROGUE_GROW_MEMORY
   if (phase > 0.5)
      grow_then_spin();
#endif
#ifdef ROGUE_MISSING_DEPENDENCY
   out[0] += segue_test_gone_value();
#endif
#ifdef ROGUE_ALLOCATE
   double *scratch = new double[kDim];
#endif
#ifdef ROGUE_SLOW
   if (++f->calls % 10 == 0) { // every 10th call spins for 300 us: p99 far above a 100 us budget
      const auto t0 = std::chrono::steady_clock::now();
      while (std::chrono::steady_clock::now() - t0 < std::chrono::microseconds(300)) {
      }
   }
#endif
   for (uint32_t i = 0; i < kDim; ++i) {
      FILTER(f)[i] += 0.5 * (f->goal[i] - FILTER(f)[i]);
      out[i] = (1.0 - phase) * state->values[i] + phase * FILTER(f)[i];
#ifdef ROGUE_ALLOCATE
      scratch[i] = out[i];
#endif
   }
#ifdef ROGUE_ALLOCATE
   out[0] = scratch[0];
   delete[] scratch;
#endif
#ifdef ROGUE_NAN
   if (phase > 0.5)
      out[1] = std::nan("");
#endif
#ifdef ROGUE_WRITE_PAST_BUFFER
   out[kDim] = 0.0; // one past the end
#endif
#ifdef ROGUE_MODIFY_INPUT
   const_cast<double *>(state->values)[0] = out[0];
#endif
   return SEGUE_OK;
}

const void *SEGUE_ABI follow_get_extension(const segue_skill_t *, const char *) {
   return nullptr;
}

void SEGUE_ABI follow_destroy(const segue_skill_t *self) {
#ifndef ROGUE_LEAK
   delete static_cast<Follow *>(self->plugin_data);
#else
   (void)self;
#endif
}

uint32_t SEGUE_ABI count(const segue_skill_factory_t *) {
   return kCount;
}

const segue_descriptor_t *SEGUE_ABI descriptor(const segue_skill_factory_t *, uint32_t index) {
   return index < kCount ? kDescriptors[index] : nullptr;
}

const segue_skill_t *SEGUE_ABI create(const segue_skill_factory_t *,
                                      const segue_host_t *,
                                      const char    *id,
                                      const char    *config_json,
                                      segue_error_t *err) noexcept {
   if (id == nullptr || std::strcmp(id, kDescriptor.id) != 0) {
      fail(err, SEGUE_ERR_UNSUPPORTED, "unknown skill id");
      return nullptr;
   }
#ifdef ROGUE_ABORT_IN_CREATE
   std::abort();
#endif
   const auto config = nlohmann::json::parse(config_json ? config_json : "", nullptr, false);
   double     goal[kDim] = {0.0, 0.0, 0.0};
#ifndef ROGUE_ACCEPT_BAD_CONFIG
   if (!config.is_object()) {
      fail(err, SEGUE_ERR_INVALID_CONFIG, "config: expected a JSON object");
      return nullptr;
   }
   for (const auto &[key, value] : config.items())
      if (key != "goal") {
         char message[SEGUE_ERROR_MESSAGE_SIZE];
         std::snprintf(message, sizeof message, "config key '%s': unknown key", key.c_str());
         fail(err, SEGUE_ERR_INVALID_CONFIG, message);
         return nullptr;
      }
   if (!config.contains("goal") || !config["goal"].is_array() || config["goal"].size() != kDim) {
      fail(err, SEGUE_ERR_INVALID_CONFIG, "config key 'goal': expected an array of 3 numbers");
      return nullptr;
   }
   for (uint32_t i = 0; i < kDim; ++i) {
      if (!config["goal"][i].is_number() || !std::isfinite(config["goal"][i].get<double>())) {
         fail(err, SEGUE_ERR_INVALID_CONFIG, "config key 'goal': expected finite numbers");
         return nullptr;
      }
      goal[i] = config["goal"][i].get<double>();
   }
#else
   if (config.is_object() && config.contains("goal") && config["goal"].is_array())
      for (uint32_t i = 0; i < kDim && i < config["goal"].size(); ++i)
         goal[i] = config["goal"][i].is_number() ? config["goal"][i].get<double>() : 0.0;
#endif
   auto *f = new (std::nothrow) Follow;
   if (f == nullptr) {
      fail(err, SEGUE_ERR_INTERNAL, "out of memory");
      return nullptr;
   }
   std::memcpy(f->goal, goal, sizeof goal);
#ifdef ROGUE_GLOBAL_STATE
   for (uint32_t i = 0; i < kDim; ++i)
      g_y[i] = 0.0; // "reset" the shared filter: a second instance clobbers the first
#endif
   f->abi.descriptor = &kDescriptor;
   f->abi.plugin_data = f;
   f->abi.reset = &follow_reset;
   f->abi.evaluate = &follow_evaluate;
   f->abi.get_extension = &follow_get_extension;
   f->abi.destroy = &follow_destroy;
   return &f->abi;
}

const segue_skill_factory_t kFactory = {&count, &descriptor, &create};

int g_init_count = 0;

bool SEGUE_ABI entry_init(const char *) {
   ++g_init_count;
   return true;
}
[[maybe_unused]] void SEGUE_ABI entry_deinit() {
   if (g_init_count > 0)
      --g_init_count;
}
const void *SEGUE_ABI entry_get_factory(const char *id) {
#ifdef ROGUE_ANY_FACTORY
   (void)id;
   return &kFactory;
#else
   return id != nullptr && std::strcmp(id, SEGUE_SKILL_FACTORY_ID) == 0 ? &kFactory : nullptr;
#endif
}

} // namespace

#ifdef ROGUE_EXTRA_EXPORT
extern "C" SEGUE_EXPORT int rogue_helper_function(void) {
   return 42;
}
#endif
#ifdef ROGUE_UNDEFINED_SYMBOL
extern "C" int              rogue_function_that_exists_nowhere(void);
extern "C" SEGUE_EXPORT int rogue_uses_missing(void) {
   return rogue_function_that_exists_nowhere();
}
#endif

#ifdef ROGUE_WRONG_ABI_MAJOR
#define ROGUE_VERSION                                                                              \
   { SEGUE_ABI_VERSION_MAJOR + 1, 0, 0 }
#else
#define ROGUE_VERSION SEGUE_ABI_VERSION_INIT
#endif

#ifdef ROGUE_NULL_DEINIT
#define ROGUE_DEINIT nullptr
#else
#define ROGUE_DEINIT &entry_deinit
#endif

extern "C" SEGUE_EXPORT const segue_entry_t segue_entry = {ROGUE_VERSION, &entry_init, ROGUE_DEINIT,
                                                           &entry_get_factory};
