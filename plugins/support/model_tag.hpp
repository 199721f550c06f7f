// The tag that names a learned model's format ("segue.vmp/1"), read by one rule for every plugin.
// The tag lives under "type" (segue.vmp, segue.ds_lpv) or "format" (segue.dmp): each plugin writes
// the key it always wrote, and every reader accepts either (plugins/README.md, "Model tags").
#pragma once

#include <segue/plugin/config.hpp>

#include <string_view>

namespace segue::plugin_support {

// The keys a model tag may live under.
inline constexpr std::string_view model_tag_keys[] = {"type", "format"};

// Checks that `model` is tagged `expected` under "type" or "format" (both given: both must be
// `expected`) and marks the ones present as read. Errors name the key that holds the wrong tag, or
// `written_key` (the key this plugin writes) when there is none.
void check_model_tag(segue::config::Object &model,
                     std::string_view       expected,
                     std::string_view       written_key);

} // namespace segue::plugin_support
