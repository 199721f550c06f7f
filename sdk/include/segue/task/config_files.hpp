// The one convention the host imposes on the otherwise opaque plugin configs: string values of keys
// ending in "_file" are paths relative to the file that holds the config (the manifest, or a
// skill's config_file). The manifest reader makes them absolute; `segue --verbose` lists them.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <string_view>

namespace segue::task {

// True for a key whose string value is a path: it ends in "_file" and is longer than that.
bool is_file_key(std::string_view key) noexcept;

// Calls `visit` on every string value of a file key in `config`, at any depth, in document order.
void for_each_file_value(nlohmann::json                              &config,
                         const std::function<void(nlohmann::json &)> &visit);
void for_each_file_value(const nlohmann::json                              &config,
                         const std::function<void(const nlohmann::json &)> &visit);

} // namespace segue::task
