// The "_file" keys of plugin configs (config_files.hpp).
#include "segue/task/config_files.hpp"

namespace segue::task {
namespace {

// One traversal for both constnesses.
template <typename Json, typename Visit> void visit_file_values(Json &config, const Visit &visit) {
   if (config.is_object()) {
      for (auto it = config.begin(); it != config.end(); ++it)
         if (it->is_string() && is_file_key(it.key()))
            visit(*it);
         else
            visit_file_values(*it, visit);
   } else if (config.is_array()) {
      for (auto &v : config)
         visit_file_values(v, visit);
   }
}

} // namespace

bool is_file_key(std::string_view key) noexcept {
   return key.size() > 5 && key.ends_with("_file");
}

void for_each_file_value(nlohmann::json                              &config,
                         const std::function<void(nlohmann::json &)> &visit) {
   visit_file_values(config, visit);
}

void for_each_file_value(const nlohmann::json                              &config,
                         const std::function<void(const nlohmann::json &)> &visit) {
   visit_file_values(config, visit);
}

} // namespace segue::task
