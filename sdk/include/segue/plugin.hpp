// The C++ skill authoring helper: write one class derived from segue::Skill and export it with
// SEGUE_EXPORT_SKILLS(MySkill). Header-only; compiled into the plugin, never crosses the ABI
// (every entry point is a noexcept trampoline that turns exceptions into status codes).
// Guide: docs/plugin-authoring.md.
#pragma once

#include <segue/abi/segue.h>

#include <array>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace segue {

// A channel of a skill's factory descriptor. Use SEGUE_GEOMETRY_CONFIGURED / SEGUE_DIM_CONFIGURED
// for what the config decides, then resolve it in the constructor with resolve_channel().
constexpr segue_channel_t
channel(const char *name, segue_geometry_t geometry, uint32_t dim, segue_level_t level) {
   return segue_channel_t{sizeof(segue_channel_t), name, geometry, dim, level};
}

// The static facts of a skill: `static constexpr segue::SkillMeta meta{...};` in the skill class.
struct SkillMeta {
   const char *id;                 // reverse-DNS, e.g. "org.example.reach"
   const char *name;               // human-readable
   const char *version;            // "MAJOR.MINOR.PATCH"
   const char *vendor = "";        // optional
   const char *description = "";   // optional
   const char *config_schema = ""; // optional JSON Schema of the config
   const char *url = "";           // optional
};

// Thrown by a skill constructor when the config is unusable; create() then fails with
// SEGUE_ERR_INVALID_CONFIG and the message "config key '<key>': <problem>".
class ConfigError : public std::runtime_error {
 public:
   ConfigError(std::string key, const std::string &problem)
       : std::runtime_error(key.empty() ? "config: " + problem
                                        : "config key '" + key + "': " + problem),
         key_(std::move(key)) {}
   const std::string &key() const noexcept { return key_; }

 private:
   std::string key_;
};

// The measured state seen by Skill::evaluate (a view of the host's segue_state_t).
struct State {
   std::span<const double> values; // every channel's current value, in channel order
   double                  time;   // seconds since start
   double                  dt;     // the host's control period
};

// Writes a failure into the caller-owned error record (which may be absent). Never allocates.
class ErrorSink {
 public:
   explicit ErrorSink(segue_error_t *err) noexcept : err_(err) {}

   // Records `code` and a printf-style message; returns `code` so that `return err.fail(...)`.
#if defined(__GNUC__)
   __attribute__((format(printf, 3, 4)))
#endif
   segue_status_t
   fail(segue_status_t code, const char *format, ...) noexcept {
      if (err_ != nullptr) {
         err_->code = code;
         va_list args;
         va_start(args, format);
         std::vsnprintf(err_->message, sizeof err_->message, format, args);
         va_end(args);
      }
      return code;
   }

   // Records a message that is already formatted (e.g. an exception's what()).
   segue_status_t fail_text(segue_status_t code, const char *text) noexcept {
      return fail(code, "%s", text);
   }

 private:
   segue_error_t *err_;
};

namespace plugin_detail {
struct InstanceAccess;
}

// Base class of a C++ skill. A derived class provides:
//   static constexpr segue::SkillMeta meta{...};
//   static constexpr segue_channel_t channels[] = {segue::channel(...), ...};
//   explicit MySkill(std::string_view config_json);   // throws segue::ConfigError
//   segue_status_t evaluate(const segue::State &, double phase, std::span<double> out,
//                           segue::ErrorSink &err) override;
// and optionally reset() and extension(). The constructor runs at create() (allocation is fine
// there); evaluate() runs in the control loop and MUST NOT allocate.
class Skill {
 public:
   Skill() = default;
   Skill(const Skill &) = delete;
   Skill &operator=(const Skill &) = delete;
   virtual ~Skill() = default;

   // [instance-thread][realtime] Sizes, phase range and finiteness of the state were checked by
   // the helper; the outputs are checked for finiteness afterwards. Exceptions are caught and
   // reported as SEGUE_ERR_INTERNAL, but a realtime skill should not throw.
   virtual segue_status_t
   evaluate(const State &state, double phase, std::span<double> out, ErrorSink &err) = 0;

   // [instance-thread] Back to the state right after construction.
   virtual void reset() {}

   // [thread-safe] An instance extension by id, or nullptr.
   virtual const void *extension(std::string_view id) const noexcept {
      (void)id;
      return nullptr;
   }

 protected:
   // Constructor only: fix the geometry and dim of channel `index` that the factory descriptor
   // left SEGUE_GEOMETRY_CONFIGURED / SEGUE_DIM_CONFIGURED. Pass 0 to keep the factory's value.
   void resolve_channel(std::size_t index, segue_geometry_t geometry, uint32_t dim) {
      if (resolved_.size() <= index)
         resolved_.resize(index + 1, {0, 0u});
      resolved_[index] = {geometry, dim};
   }

   // evaluate() only: the part of the state / of the output that belongs to channel `index`.
   std::span<const double> input(const State &state, std::size_t index) const noexcept {
      return state.values.subspan(in_offset_[index], in_offset_[index + 1] - in_offset_[index]);
   }
   std::span<double> output(std::span<double> out, std::size_t index) const noexcept {
      return out.subspan(out_offset_[index], out_offset_[index + 1] - out_offset_[index]);
   }

   // The host (valid for the instance's lifetime; do not call into it from the constructor).
   const segue_host_t *host() const noexcept { return host_; }

 private:
   friend struct plugin_detail::InstanceAccess;

   std::vector<std::pair<segue_geometry_t, uint32_t>> resolved_;
   std::vector<segue_channel_t>                       channels_;
   std::vector<const segue_channel_t *>               channel_ptrs_;
   std::vector<uint32_t>                              in_offset_{0};
   std::vector<uint32_t>                              out_offset_{0};
   segue_descriptor_t                                 descriptor_{};
   const segue_host_t                                *host_ = nullptr;
};

namespace plugin_detail {

// The ABI object handed to the host; plugin_data points back to this box.
struct Instance {
   segue_skill_t          abi{};
   std::unique_ptr<Skill> skill;
};

struct InstanceAccess {
   // Builds the instance descriptor from the factory one plus the constructor's resolutions.
   // Throws std::logic_error on a plugin bug (left a channel unresolved).
   static void finish(Skill &skill, const segue_descriptor_t &factory, const segue_host_t *host) {
      skill.host_ = host;
      skill.channels_.clear();
      for (uint32_t i = 0; i < factory.channel_count; ++i) {
         segue_channel_t c = *factory.channels[i];
         c.struct_size = sizeof(segue_channel_t);
         if (i < skill.resolved_.size()) {
            if (skill.resolved_[i].first != 0)
               c.geometry = skill.resolved_[i].first;
            if (skill.resolved_[i].second != 0)
               c.dim = skill.resolved_[i].second;
         }
         const uint32_t n_out = segue_channel_output_size(c.geometry, c.dim, c.level);
         if (n_out == 0)
            throw std::logic_error(std::string("plugin bug: channel '") + c.name +
                                   "' has no valid geometry/dim after construction");
         skill.channels_.push_back(c);
         skill.in_offset_.push_back(skill.in_offset_.back() + c.dim);
         skill.out_offset_.push_back(skill.out_offset_.back() + n_out);
      }
      for (const auto &c : skill.channels_)
         skill.channel_ptrs_.push_back(&c);
      skill.descriptor_ = factory;
      skill.descriptor_.struct_size = sizeof(segue_descriptor_t);
      skill.descriptor_.channel_count = static_cast<uint32_t>(skill.channels_.size());
      skill.descriptor_.channels = skill.channel_ptrs_.data();
   }
   static const segue_descriptor_t *descriptor(const Skill &s) { return &s.descriptor_; }
   static uint32_t                  state_size(const Skill &s) { return s.in_offset_.back(); }
   static uint32_t                  output_size(const Skill &s) { return s.out_offset_.back(); }
};

inline Skill &skill_of(const segue_skill_t *self) {
   return *static_cast<Instance *>(self->plugin_data)->skill;
}

inline segue_status_t SEGUE_ABI reset(const segue_skill_t *self, segue_error_t *err) noexcept {
   ErrorSink sink(err);
   if (self == nullptr)
      return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "reset: self is NULL");
   try {
      skill_of(self).reset();
      return SEGUE_OK;
   } catch (const std::exception &e) {
      return sink.fail(SEGUE_ERR_INTERNAL, "reset failed: %s", e.what());
   } catch (...) {
      return sink.fail(SEGUE_ERR_INTERNAL, "reset failed: unknown exception");
   }
}

inline segue_status_t SEGUE_ABI evaluate(const segue_skill_t *self,
                                         const segue_state_t *state,
                                         double               phase,
                                         double              *out,
                                         uint32_t             out_size,
                                         segue_error_t       *err) noexcept {
   ErrorSink sink(err);
   if (self == nullptr || state == nullptr || out == nullptr)
      return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "evaluate: NULL argument");
   Skill            &skill = skill_of(self);
   const char *const id = InstanceAccess::descriptor(skill)->id;
   if (state->struct_size < SEGUE_STATE_SIZE_1_0)
      return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: state struct_size %u is too small", id,
                       state->struct_size);
   const uint32_t n_in = InstanceAccess::state_size(skill);
   if (state->values_size != n_in || (n_in > 0 && state->values == nullptr))
      return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: state has %u values, expected %u", id,
                       state->values_size, n_in);
   if (out_size != InstanceAccess::output_size(skill))
      return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: output buffer has %u values, expected %u",
                       id, out_size, InstanceAccess::output_size(skill));
   if (!(phase >= 0.0 && phase <= 1.0))
      return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: phase %g is outside [0, 1]", id, phase);
   for (uint32_t i = 0; i < n_in; ++i)
      if (!std::isfinite(state->values[i]))
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: state value %u is not finite", id, i);
   segue_status_t status;
   try {
      const State view{std::span<const double>(state->values, n_in), state->time, state->dt};
      status = skill.evaluate(view, phase, std::span<double>(out, out_size), sink);
   } catch (const std::exception &e) {
      return sink.fail(SEGUE_ERR_INTERNAL, "%s: evaluate threw: %s", id, e.what());
   } catch (...) {
      return sink.fail(SEGUE_ERR_INTERNAL, "%s: evaluate threw an unknown exception", id);
   }
   if (status != SEGUE_OK)
      return status;
   for (uint32_t i = 0; i < out_size; ++i)
      if (!std::isfinite(out[i]))
         return sink.fail(SEGUE_ERR_NUMERICAL, "%s: output %u is not finite", id, i);
   return SEGUE_OK;
}

inline const void *SEGUE_ABI get_extension(const segue_skill_t *self, const char *id) noexcept {
   if (self == nullptr || id == nullptr)
      return nullptr;
   try {
      return skill_of(self).extension(id);
   } catch (...) {
      return nullptr;
   }
}

inline void SEGUE_ABI destroy(const segue_skill_t *self) noexcept {
   if (self != nullptr)
      delete static_cast<Instance *>(self->plugin_data);
}

// The static descriptor of one skill class S.
template <class S> struct SkillType {
   static constexpr std::size_t channel_count = std::size(S::channels);
   static_assert(channel_count >= 1, "a skill needs at least one channel");

   template <std::size_t... I>
   static constexpr std::array<const segue_channel_t *, channel_count>
   pointers(std::index_sequence<I...>) {
      return {&S::channels[I]...};
   }
   static constexpr std::array<const segue_channel_t *, channel_count> channel_ptrs =
       pointers(std::make_index_sequence<channel_count>{});

   static constexpr segue_descriptor_t descriptor = {
       sizeof(segue_descriptor_t),
       S::meta.id,
       S::meta.name,
       S::meta.version,
       S::meta.vendor,
       S::meta.description,
       S::meta.config_schema,
       static_cast<uint32_t>(channel_count),
       channel_ptrs.data(),
       S::meta.url,
       nullptr,
   };
};

template <class S>
bool try_create(const char             *id,
                std::string_view        config,
                const segue_host_t     *host,
                std::unique_ptr<Skill> &out) {
   if (std::strcmp(id, SkillType<S>::descriptor.id) != 0)
      return false;
   auto skill = std::make_unique<S>(config);
   InstanceAccess::finish(*skill, SkillType<S>::descriptor, host);
   out = std::move(skill);
   return true;
}

// Entry, factory and trampolines for the skill classes S...
template <class... S> struct Library {
   static_assert(sizeof...(S) >= 1, "SEGUE_EXPORT_SKILLS needs at least one skill class");
   static constexpr std::array<const segue_descriptor_t *, sizeof...(S)> descriptors = {
       &SkillType<S>::descriptor...};

   static uint32_t SEGUE_ABI count(const segue_skill_factory_t *) noexcept {
      return static_cast<uint32_t>(sizeof...(S));
   }
   static const segue_descriptor_t *SEGUE_ABI descriptor(const segue_skill_factory_t *,
                                                         uint32_t index) noexcept {
      return index < descriptors.size() ? descriptors[index] : nullptr;
   }
   static const segue_skill_t *SEGUE_ABI create(const segue_skill_factory_t *,
                                                const segue_host_t *host,
                                                const char         *id,
                                                const char         *config_json,
                                                segue_error_t      *err) noexcept {
      ErrorSink sink(err);
      if (id == nullptr || config_json == nullptr) {
         sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "create: id and config_json must not be NULL");
         return nullptr;
      }
      try {
         std::unique_ptr<Skill> skill;
         if (!(try_create<S>(id, config_json, host, skill) || ...)) {
            sink.fail(SEGUE_ERR_UNSUPPORTED, "no skill with id '%s' in this library", id);
            return nullptr;
         }
         auto box = std::make_unique<Instance>();
         box->abi.descriptor = InstanceAccess::descriptor(*skill);
         box->abi.plugin_data = box.get();
         box->abi.reset = &plugin_detail::reset;
         box->abi.evaluate = &plugin_detail::evaluate;
         box->abi.get_extension = &plugin_detail::get_extension;
         box->abi.destroy = &plugin_detail::destroy;
         box->skill = std::move(skill);
         return &box.release()->abi;
      } catch (const ConfigError &e) {
         sink.fail_text(SEGUE_ERR_INVALID_CONFIG, e.what());
      } catch (const std::bad_alloc &) {
         sink.fail(SEGUE_ERR_INTERNAL, "%s: out of memory", id);
      } catch (const std::exception &e) {
         sink.fail(SEGUE_ERR_INTERNAL, "%s: create failed: %s", id, e.what());
      } catch (...) {
         sink.fail(SEGUE_ERR_INTERNAL, "%s: create failed: unknown exception", id);
      }
      return nullptr;
   }

   static constexpr segue_skill_factory_t factory = {&count, &descriptor, &create};

   // init/deinit are never concurrent with anything (ABI rule), so a plain counter suffices.
   static inline int     init_count = 0;
   static bool SEGUE_ABI init(const char *) noexcept {
      ++init_count;
      return true;
   }
   static void SEGUE_ABI deinit() noexcept {
      if (init_count > 0)
         --init_count;
   }
   static const void *SEGUE_ABI get_factory(const char *id) noexcept {
      if (id == nullptr || init_count == 0 || std::strcmp(id, SEGUE_SKILL_FACTORY_ID) != 0)
         return nullptr;
      return &factory;
   }

   static constexpr segue_entry_t entry = {SEGUE_ABI_VERSION_INIT, &init, &deinit, &get_factory};
};

} // namespace plugin_detail
} // namespace segue

// Defines the library's one exported symbol for the skill classes given. Use once per plugin,
// at namespace scope: SEGUE_EXPORT_SKILLS(Gripper) or SEGUE_EXPORT_SKILLS(A, B).
#define SEGUE_EXPORT_SKILLS(...)                                                                   \
   extern "C" SEGUE_EXPORT const segue_entry_t segue_entry =                                       \
       ::segue::plugin_detail::Library<__VA_ARGS__>::entry
