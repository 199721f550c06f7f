// The first difference between a file's JSON and this task's: what model files and checkpoints
// report when their fingerprint (or settings) do not match the task. Private to src/task/.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace segue::task {

// The first difference between a file's JSON value `a` (held by `holder`, "the model" or "the
// checkpoint") and this task's `b`, as "pointer: what"; empty when they are equal. Numbers of any
// JSON number type compare by value.
std::string first_difference(const nlohmann::json &a,
                             const nlohmann::json &b,
                             const std::string    &at,
                             const char           *holder = "the model");

} // namespace segue::task
