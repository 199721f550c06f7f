// The one reading rule of a model's tag (model_tag.hpp).
#include "model_tag.hpp"

#include <string>

namespace segue::plugin_support {

void check_model_tag(segue::config::Object &model,
                     std::string_view       expected,
                     std::string_view       written_key) {
   bool found = false;
   for (const std::string_view key : model_tag_keys) {
      if (!model.has(key))
         continue; // not marked as read: "unknown key" lists only the keys a model has
      found = true;
      const std::string tag = model.string(key);
      if (tag != expected)
         throw segue::ConfigError(model.key(key), "expected \"" + std::string(expected) +
                                                      "\", got \"" + tag +
                                                      "\" (a model of another skill?)");
   }
   if (!found)
      model.at(written_key); // throws "missing (required)" under the key this plugin writes
}

} // namespace segue::plugin_support
