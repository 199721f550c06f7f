// Calls the "segue.fit/1" extension of a skill instance.
#include <segue/abi/ext/fit.h>
#include <segue/host/fit.hpp>

#include <fmt/format.h>

namespace segue::host {

namespace {
const segue_fit_extension_t *fit_table(const SkillInstance &skill) noexcept {
   const auto *table =
       static_cast<const segue_fit_extension_t *>(skill.extension(SEGUE_FIT_EXTENSION_ID));
   if (table == nullptr || table->fit == nullptr || table->get_model == nullptr)
      return nullptr;
   return table;
}
} // namespace

bool supports_fit(const SkillInstance &skill) noexcept {
   return fit_table(skill) != nullptr;
}

void require_fit(const SkillInstance &skill) {
   if (!supports_fit(skill))
      throw ConfigError(fmt::format("skill '{}' cannot learn from demonstrations (no \"{}\" "
                                    "extension)",
                                    skill.info().id, SEGUE_FIT_EXTENSION_ID));
}

std::string fit_learned_config(const PluginRegistry             &registry,
                               SkillInstance                    &skill,
                               const std::vector<Demonstration> &demos) {
   require_fit(skill);
   std::string learned = fit(skill, demos);
   // The learned config must create the same skill again (round trip).
   (void)registry.create(skill.info().id, learned);
   return learned;
}

std::string fit(SkillInstance &skill, const std::vector<Demonstration> &demos) {
   const std::string            id = skill.info().id;
   const segue_fit_extension_t *table = fit_table(skill);
   if (table == nullptr)
      throw PluginError(fmt::format("skill '{}' does not support learning from demonstrations "
                                    "(no \"{}\" extension)",
                                    id, SEGUE_FIT_EXTENSION_ID));
   if (demos.empty())
      throw DemonstrationError(fmt::format("{}: no demonstrations given", id));
   const auto                         width = static_cast<std::size_t>(skill.info().state_size());
   std::vector<segue_demonstration_t> raw;
   for (std::size_t k = 0; k < demos.size(); ++k) {
      const Demonstration &d = demos[k];
      if (d.values.size() != d.time.size() * width)
         throw DemonstrationError(fmt::format(
             "{}: demos[{}] has {} time stamps and {} values, expected {} values ({} per sample)",
             id, k, d.time.size(), d.values.size(), d.time.size() * width, width));
      raw.push_back(
          segue_demonstration_t{sizeof(segue_demonstration_t), static_cast<uint32_t>(d.time.size()),
                                static_cast<uint32_t>(width), d.time.data(), d.values.data()});
   }
   segue_error_t        err{};
   const segue_status_t status =
       table->fit(skill.raw(), raw.data(), static_cast<uint32_t>(raw.size()), &err);
   if (status == SEGUE_ERR_INVALID_ARGUMENT)
      throw DemonstrationError(fmt::format("{}: {}", id, err.message));
   if (status != SEGUE_OK)
      throw PluginError(fmt::format("{}: fit failed (status {}): {}", id, status, err.message));
   std::size_t size = 0;
   err = segue_error_t{};
   (void)table->get_model(skill.raw(), nullptr, 0, &size, &err);
   if (size == 0 || size > (std::size_t(1) << 30))
      throw PluginError(fmt::format("{}: get_model reported an invalid size {}", id, size));
   std::string model(size, '\0');
   err = segue_error_t{};
   if (table->get_model(skill.raw(), model.data(), model.size(), &size, &err) != SEGUE_OK)
      throw PluginError(fmt::format("{}: get_model failed: {}", id, err.message));
   if (size == 0 || size > model.size() || model[size - 1] != '\0')
      throw PluginError(fmt::format("{}: get_model returned a string that is not terminated", id));
   model.resize(size - 1);
   return model;
}

} // namespace segue::host
