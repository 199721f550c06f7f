// Host side of the "segue.fit/1" extension: learn a skill instance from demonstrations and get
// its learned config (docs/abi.md, "segue.fit/1").
#pragma once

#include <segue/host/errors.hpp>
#include <segue/host/plugin_registry.hpp>
#include <segue/host/skill_instance.hpp>

#include <string>
#include <vector>

namespace segue::host {

// One demonstration: `time` (strictly increasing, seconds) and `values`, row-major with
// info().state_size() doubles per sample.
struct Demonstration {
   std::vector<double> time;
   std::vector<double> values;
};

// The demonstrations were rejected by the skill (SEGUE_ERR_INVALID_ARGUMENT): the message names
// the demonstration, the sample and the field. Bad input: the CLI maps it to exit code 2.
class DemonstrationError : public Error {
 public:
   using Error::Error;
};

// True if the instance supports "segue.fit/1".
bool supports_fit(const SkillInstance &skill) noexcept;

// Fits `skill` to `demos` and returns the learned config (JSON text that create() accepts for
// the same skill id). Afterwards the instance evaluates the learned model.
// Throws DemonstrationError (bad demonstrations), PluginError (no fit extension, a numerical
// failure, or the plugin broke the extension's contract).
std::string fit(SkillInstance &skill, const std::vector<Demonstration> &demos);

// Throws ConfigError ("skill 'ID' cannot learn from demonstrations (no "segue.fit/1" extension)":
// bad input, exit 2 in `segue fit`) unless supports_fit(skill).
void require_fit(const SkillInstance &skill);

// `segue fit` and segue.fit (Python): require_fit(), fit(), and the learned config checked to
// create the same skill again from `registry` (the registry `skill` came from). Returns the learned
// config (JSON text). Throws as fit(), and as PluginRegistry::create when the learned config is not
// accepted.
std::string fit_learned_config(const PluginRegistry             &registry,
                               SkillInstance                    &skill,
                               const std::vector<Demonstration> &demos);

} // namespace segue::host
