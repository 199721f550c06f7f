#include <segue/host/skill_instance.hpp>

#include <segue/host/errors.hpp>

#include "plugin_library.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace segue::host {
namespace {

// The record behind current_plugin_call(): lock-free atomics, readable from a signal handler or an
// atexit handler while the call is still on the stack.
std::atomic<const char *> call_skill{nullptr};
std::atomic<const char *> call_function{nullptr};
std::atomic<std::int64_t> call_started{0};

} // namespace

PluginCall current_plugin_call() noexcept {
   PluginCall c;
   c.skill_id = call_skill.load(std::memory_order_acquire);
   c.function = call_function.load(std::memory_order_acquire);
   c.started_ns = call_started.load(std::memory_order_acquire);
   return c;
}

PluginCallScope::PluginCallScope(const char *skill_id, const char *function) noexcept
    : previous_(current_plugin_call()) {
   const auto now = std::chrono::steady_clock::now().time_since_epoch();
   call_started.store(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count(),
                      std::memory_order_release);
   call_function.store(function, std::memory_order_release);
   call_skill.store(skill_id, std::memory_order_release);
}

PluginCallScope::~PluginCallScope() {
   call_skill.store(previous_.skill_id, std::memory_order_release);
   call_function.store(previous_.function, std::memory_order_release);
   call_started.store(previous_.started_ns, std::memory_order_release);
}

SkillInstance::SkillInstance(std::shared_ptr<const void> library,
                             const segue_skill_t        *instance,
                             SkillInfo                   info)
    : library_(std::move(library)), instance_(instance), info_(std::move(info)),
      state_size_(info_.state_size()), output_size_(info_.output_size()),
      scratch_(static_cast<std::size_t>(output_size_), 0.0) {}

std::unique_ptr<SkillInstance> SkillInstance::adopt(const segue_skill_t        *instance,
                                                    std::shared_ptr<const void> owner) {
   if (instance == nullptr)
      throw PluginError("in-process skill: no instance (NULL)");
   if (instance->evaluate == nullptr || instance->reset == nullptr ||
       instance->get_extension == nullptr || instance->destroy == nullptr) {
      if (instance->destroy != nullptr)
         instance->destroy(instance);
      throw PluginError("in-process skill: NULL function pointer in the instance table");
   }
   if (std::string why = check_descriptor(instance->descriptor, true); !why.empty()) {
      instance->destroy(instance);
      throw PluginError("in-process skill: " + why);
   }
   SkillInfo info = to_skill_info(instance->descriptor, "");
   return std::unique_ptr<SkillInstance>(
       new SkillInstance(std::move(owner), instance, std::move(info)));
}

SkillInstance::~SkillInstance() {
   if (instance_ != nullptr) {
      const PluginCallScope call(info_.id.c_str(), "destroy");
      instance_->destroy(instance_);
   }
   // library_ is released after this body (and is declared first, so after every other member).
}

segue_status_t SkillInstance::fail(segue_status_t code, const char *format, ...) noexcept {
   error_.code = code;
   va_list args;
   va_start(args, format);
   std::vsnprintf(error_.message, sizeof error_.message, format, args);
   va_end(args);
   return code;
}

segue_status_t SkillInstance::evaluate(const double *state,
                                       int           state_size,
                                       double        phase,
                                       double        time,
                                       double        dt,
                                       double       *out,
                                       int           out_size) noexcept {
   if (failed_)
      return fail(SEGUE_ERR_BAD_STATE, "%s: the instance failed earlier and must be recreated",
                  info_.id.c_str());
   if (state_size != state_size_ || out_size != output_size_)
      return fail(SEGUE_ERR_INVALID_ARGUMENT,
                  "%s: evaluate got %d state and %d output values, expected %d and %d",
                  info_.id.c_str(), state_size, out_size, state_size_, output_size_);
   if ((state == nullptr && state_size > 0) || out == nullptr)
      return fail(SEGUE_ERR_INVALID_ARGUMENT, "%s: evaluate got a NULL buffer", info_.id.c_str());
   const segue_state_t s = {sizeof(segue_state_t), static_cast<uint32_t>(state_size), state, time,
                            dt};
   error_.code = SEGUE_OK;
   error_.message[0] = '\0';
   segue_status_t status = SEGUE_OK;
   try {
      const PluginCallScope call(info_.id.c_str(), "evaluate");
      status = instance_->evaluate(instance_, &s, phase, scratch_.data(),
                                   static_cast<uint32_t>(out_size), &error_);
   } catch (...) {
      // The ABI forbids it, but a C++ plugin that lets an exception escape must not take the host
      // down: the instance is marked failed and reports the breach.
      failed_ = true;
      return fail(SEGUE_ERR_INTERNAL,
                  "%s: an exception crossed the C ABI in evaluate (a plugin must catch its own)",
                  info_.id.c_str());
   }
   error_.message[sizeof error_.message - 1] = '\0';
   if (status != SEGUE_OK) {
      if (status == SEGUE_ERR_INTERNAL || status < 0 || status > SEGUE_ERR_NUMERICAL)
         failed_ = true;
      if (error_.message[0] == '\0')
         fail(status, "%s: evaluate failed with status %d", info_.id.c_str(),
              static_cast<int>(status));
      error_.code = status;
      return status;
   }
   // Copied once, then only the copy is checked and used.
   std::copy(scratch_.begin(), scratch_.end(), out);
   for (int i = 0; i < out_size; ++i)
      if (!std::isfinite(out[i]))
         return fail(SEGUE_ERR_NUMERICAL, "%s: evaluate returned a non-finite output %d",
                     info_.id.c_str(), i);
   return SEGUE_OK;
}

segue_status_t SkillInstance::reset() noexcept {
   error_.code = SEGUE_OK;
   error_.message[0] = '\0';
   segue_status_t status = SEGUE_OK;
   try {
      const PluginCallScope call(info_.id.c_str(), "reset");
      status = instance_->reset(instance_, &error_);
   } catch (...) {
      failed_ = true;
      return fail(SEGUE_ERR_INTERNAL,
                  "%s: an exception crossed the C ABI in reset (a plugin must catch its own)",
                  info_.id.c_str());
   }
   error_.message[sizeof error_.message - 1] = '\0';
   if (status == SEGUE_OK) {
      failed_ = false;
      return SEGUE_OK;
   }
   if (error_.message[0] == '\0')
      fail(status, "%s: reset failed with status %d", info_.id.c_str(), static_cast<int>(status));
   return status;
}

const void *SkillInstance::extension(const char *id) const noexcept {
   if (id == nullptr)
      return nullptr;
   return instance_->get_extension(instance_, id);
}

} // namespace segue::host
