// Exceptions thrown by the Segue host API. Every message is one line that says what failed,
// where, and (when known) what to do.
#pragma once

#include <stdexcept>
#include <string>

namespace segue::host {

// Base of every host error.
class Error : public std::runtime_error {
 public:
   using std::runtime_error::runtime_error;
};

// A skill rejected its config (SEGUE_ERR_INVALID_CONFIG). The message comes from the plugin and
// names the offending key. Bad input: the CLI maps it to exit code 2.
class ConfigError : public Error {
 public:
   using Error::Error;
};

// No skill with the requested id was discovered. Bad input: exit code 2.
class SkillNotFoundError : public Error {
 public:
   using Error::Error;
};

// A plugin misbehaved: create failed for a reason other than the config, or returned an
// instance that breaks the ABI. Exit code 3.
class PluginError : public Error {
 public:
   using Error::Error;
};

} // namespace segue::host
