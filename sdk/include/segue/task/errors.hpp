// Errors of the task layer, each mapped to one exit code of the `segue` command (README.md):
// InputError → 2 (bad manifest, data, config or model file), PluginFailure → 3, TaskFailure → 1.
#pragma once

#include <stdexcept>
#include <string>

namespace segue::task {

// Bad user input. The message is one line: "<file>: <where>: <what>", where is a JSON pointer or
// "line N" or "column 'x'".
struct InputError : std::runtime_error {
   using std::runtime_error::runtime_error;
};

// A plugin misbehaved: could not be created with a valid config, failed or returned garbage.
struct PluginFailure : std::runtime_error {
   using std::runtime_error::runtime_error;
};

} // namespace segue::task
