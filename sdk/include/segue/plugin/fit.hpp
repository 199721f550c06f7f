// The C++ side of the "segue.fit/1" extension for skills written with segue/plugin.hpp: derive the
// skill from segue::Fittable as well, implement fit(), and return segue::fit_extension() from
// extension(SEGUE_FIT_EXTENSION_ID). Header-only; every entry point is a noexcept trampoline.
#pragma once

#include <segue/abi/ext/fit.h>
#include <segue/plugin.hpp>

#include <cmath>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace segue {

// A demonstration as the skill sees it, after the generic checks (sizes, finite values, strictly
// increasing time, at least two samples).
struct Demonstration {
   std::size_t             index; // position in the caller's list, for messages
   std::span<const double> time;
   std::span<const double> values; // row-major, `width` per sample
   std::size_t             width;

   std::size_t             size() const noexcept { return time.size(); }
   std::span<const double> sample(std::size_t i) const noexcept {
      return values.subspan(i * width, width);
   }
   double duration() const noexcept { return time.back() - time.front(); }
};

// Thrown by Fittable::fit() for unusable demonstrations: "demos[2] sample 14 'orientation':
// not a unit quaternion (norm 0.93)". fit() then fails with SEGUE_ERR_INVALID_ARGUMENT.
class DemonstrationError : public std::runtime_error {
 public:
   using std::runtime_error::runtime_error;
   static DemonstrationError
   at(std::size_t demo, std::size_t sample, const std::string &field, const std::string &problem) {
      return DemonstrationError("demos[" + std::to_string(demo) + "] sample " +
                                std::to_string(sample) + " '" + field + "': " + problem);
   }
   static DemonstrationError at(std::size_t demo, const std::string &problem) {
      return DemonstrationError("demos[" + std::to_string(demo) + "]: " + problem);
   }
};

// Mixin of a skill that learns from demonstrations.
class Fittable {
 public:
   virtual ~Fittable() = default;

   // [instance-thread] Learns from `demos` (>= 1), reconfigures the instance with the result and
   // returns the learned config as JSON text (an object that create() accepts). Throws
   // DemonstrationError for bad demonstrations; the instance must then keep its old model.
   virtual std::string fit(std::span<const Demonstration> demos) = 0;

 private:
   friend struct FitAccess;
   std::string learned_config_;
   bool        fitted_ = false;
};

struct FitAccess {
   static Fittable *of(const segue_skill_t *self) noexcept {
      if (self == nullptr || self->plugin_data == nullptr)
         return nullptr;
      return dynamic_cast<Fittable *>(&plugin_detail::skill_of(self));
   }

   static segue_status_t SEGUE_ABI fit(const segue_skill_t         *self,
                                       const segue_demonstration_t *demos,
                                       uint32_t                     demo_count,
                                       segue_error_t               *err) noexcept {
      ErrorSink sink(err);
      Fittable *fittable = of(self);
      if (fittable == nullptr)
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "fit: self is NULL or not fittable");
      if (demos == nullptr || demo_count == 0)
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "fit: no demonstrations (demos is NULL or "
                                                      "demo_count is 0)");
      const segue_descriptor_t *d = self->descriptor;
      uint32_t                  width = 0;
      for (uint32_t c = 0; c < d->channel_count; ++c)
         width += d->channels[c]->dim;
      try {
         std::vector<Demonstration> views;
         for (uint32_t k = 0; k < demo_count; ++k) {
            const segue_demonstration_t &demo = demos[k];
            if (demo.struct_size < SEGUE_DEMONSTRATION_SIZE_1)
               return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                                "demos[%u]: struct_size %u is too small", k, demo.struct_size);
            if (demo.values_size != width)
               return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                                "demos[%u]: %u values per sample, the skill's channels need %u", k,
                                demo.values_size, width);
            if (demo.sample_count < 2)
               return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                                "demos[%u]: %u samples, at least 2 are needed", k,
                                demo.sample_count);
            if (demo.time == nullptr || demo.values == nullptr)
               return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "demos[%u]: time or values is NULL", k);
            for (uint32_t i = 0; i < demo.sample_count; ++i) {
               if (!std::isfinite(demo.time[i]))
                  return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                                   "demos[%u] sample %u 'time': not finite", k, i);
               if (i > 0 && !(demo.time[i] > demo.time[i - 1]))
                  return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                                   "demos[%u] sample %u 'time': %g is not after the previous "
                                   "sample's %g (time must increase strictly; zero duration?)",
                                   k, i, demo.time[i], demo.time[i - 1]);
               for (uint32_t j = 0; j < width; ++j)
                  if (!std::isfinite(demo.values[std::size_t(i) * width + j]))
                     return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                                      "demos[%u] sample %u value %u: not finite", k, i, j);
            }
            views.push_back(
                {k, std::span<const double>(demo.time, demo.sample_count),
                 std::span<const double>(demo.values, std::size_t(demo.sample_count) * width),
                 width});
         }
         std::string learned = fittable->fit(views);
         fittable->learned_config_ = std::move(learned);
         fittable->fitted_ = true;
         return SEGUE_OK;
      } catch (const DemonstrationError &e) {
         return sink.fail_text(SEGUE_ERR_INVALID_ARGUMENT, e.what());
      } catch (const ConfigError &e) {
         return sink.fail(SEGUE_ERR_NUMERICAL, "fit: the learned model is unusable: %s", e.what());
      } catch (const std::exception &e) {
         return sink.fail(SEGUE_ERR_INTERNAL, "fit failed: %s", e.what());
      } catch (...) {
         return sink.fail(SEGUE_ERR_INTERNAL, "fit failed: unknown exception");
      }
   }

   static segue_status_t SEGUE_ABI get_model(const segue_skill_t *self,
                                             char                *buffer,
                                             size_t               capacity,
                                             size_t              *size,
                                             segue_error_t       *err) noexcept {
      ErrorSink sink(err);
      Fittable *fittable = of(self);
      if (fittable == nullptr || size == nullptr)
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT, "get_model: self or size is NULL");
      if (!fittable->fitted_)
         return sink.fail(SEGUE_ERR_BAD_STATE, "get_model: call fit() first");
      *size = fittable->learned_config_.size() + 1;
      if (buffer == nullptr || capacity < *size)
         return sink.fail(SEGUE_ERR_INVALID_ARGUMENT,
                          "get_model: the buffer has %zu bytes, the model needs %zu", capacity,
                          *size);
      std::memcpy(buffer, fittable->learned_config_.c_str(), *size);
      return SEGUE_OK;
   }
};

// The extension table to return from Skill::extension(SEGUE_FIT_EXTENSION_ID).
inline const void *fit_extension() noexcept {
   static constexpr segue_fit_extension_t table = {&FitAccess::fit, &FitAccess::get_model};
   return &table;
}

} // namespace segue
