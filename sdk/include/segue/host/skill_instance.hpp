// A configured skill instance, evaluated every control step.
#pragma once

#include <segue/abi/segue.h>
#include <segue/host/skill_info.hpp>

#include <memory>
#include <vector>

namespace segue::host {

class PluginLibrary; // internal: one loaded library (sdk/src/host)

class SkillInstance {
 public:
   SkillInstance(const SkillInstance &) = delete;
   SkillInstance &operator=(const SkillInstance &) = delete;
   ~SkillInstance(); // destroys the plugin instance, then releases the library

   // The instance's descriptor: every channel resolved.
   const SkillInfo &info() const noexcept { return info_; }

   // [instance-thread][realtime] No allocation. `state` holds the bound quantities' current
   // values concatenated in channel order (info().state_size() values), `out` receives
   // info().output_size() values. The plugin writes into a scratch buffer of the instance, never
   // into `out`: the host copies it to `out` when the call returns and checks the copy, so what
   // plugin code writes after returning (a thread of its own) never reaches the caller. Returns
   // SEGUE_OK, or an error code with a message in last_error(). On SEGUE_OK every output is finite
   // (checked here). After SEGUE_ERR_INTERNAL the instance refuses further calls with
   // SEGUE_ERR_BAD_STATE; destroy it.
   segue_status_t evaluate(const double *state,
                           int           state_size,
                           double        phase,
                           double        time,
                           double        dt,
                           double       *out,
                           int           out_size) noexcept;

   // [instance-thread] Back to the state right after create().
   segue_status_t reset() noexcept;

   // The message of the last failed call ("" if none). Valid until the next call.
   const char *last_error() const noexcept { return error_.message; }

   // [thread-safe] The plugin's extension `id`, or nullptr.
   const void *extension(const char *id) const noexcept;

   // The raw ABI object, for conformance tools. Owned by this instance.
   const segue_skill_t *raw() const noexcept { return instance_; }

   // An instance made in this process rather than by a plugin library's factory (the Python
   // package's skills, docs/python.md): `instance` must honour the ABI (every function set, a valid
   // instance descriptor, checked here as PluginRegistry::create checks a plugin's); `owner` is
   // kept alive until after instance->destroy(). Such instances are never discovered, scanned or
   // listed: the ABI in a plugin library stays the one way to ship a skill. Throws PluginError
   // (the instance is destroyed) when the table or the descriptor breaks the ABI.
   static std::unique_ptr<SkillInstance> adopt(const segue_skill_t        *instance,
                                               std::shared_ptr<const void> owner);

 private:
   friend class PluginRegistry;
   SkillInstance(std::shared_ptr<const void> library,
                 const segue_skill_t        *instance,
                 SkillInfo                   info);
   segue_status_t fail(segue_status_t code, const char *format, ...) noexcept
#if defined(__GNUC__)
       __attribute__((format(printf, 3, 4)))
#endif
       ;

   // Declared before instance_ so that the library (a PluginLibrary, or the owner of an adopted
   // instance) outlives the instance made from it.
   std::shared_ptr<const void> library_;
   const segue_skill_t        *instance_;
   SkillInfo                   info_;
   int                         state_size_;
   int                         output_size_;
   std::vector<double>         scratch_; // output_size_ values, what the plugin writes
   bool                        failed_ = false;
   segue_error_t               error_{};
};

} // namespace segue::host
