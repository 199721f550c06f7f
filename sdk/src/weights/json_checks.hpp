// What the weight-model readers (weight_model.cpp, mlp.cpp, phase_table_weights.cpp) check of a
// model file beyond its shape: no key a writer does not write, no number a training cannot have
// written. Errors are std::invalid_argument with the JSON pointer inside the weights object.
#pragma once

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace segue::weights::detail {

// The largest magnitude of a network parameter or table entry a model file may hold. Training with
// Adam moves a parameter by about the learning rate per step; 1e6 is far beyond anything a
// training writes and far below where an MLP's sums overflow.
inline constexpr double max_parameter = 1e6;

// Refuses a key of `json` (an object) that is not in `allowed`: a misspelt or edited file is an
// error rather than a silently ignored field.
inline void require_only_keys(const nlohmann::json                   &json,
                              std::initializer_list<std::string_view> allowed,
                              const std::string                      &where) {
   for (auto it = json.begin(); it != json.end(); ++it) {
      bool known = false;
      for (const auto key : allowed)
         known = known || key == it.key();
      if (!known) {
         std::string names;
         for (const auto key : allowed)
            names += fmt::format("{}{}", names.empty() ? "" : ", ", key);
         throw std::invalid_argument(fmt::format("{}/{}: unknown key '{}' (a model's keys: {})",
                                                 where, it.key(), it.key(), names));
      }
   }
}

// A number of a model file, finite and within ±bound.
inline double bounded_number(const nlohmann::json &value, double bound, const std::string &where) {
   if (!value.is_number())
      throw std::invalid_argument(fmt::format("{}: expected a number", where));
   const double x = value.get<double>();
   if (!std::isfinite(x) || std::abs(x) > bound)
      throw std::invalid_argument(
          fmt::format("{}: {} is beyond ±{:g}, which no training writes", where, x, bound));
   return x;
}

} // namespace segue::weights::detail
