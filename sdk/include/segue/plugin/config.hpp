// Config reading for C++ skills (optional part of the authoring helper; needs nlohmann_json).
// Every accessor throws segue::ConfigError naming the full key ("network.layers[1].bias"), and
// finish() rejects keys the skill did not read, so typos fail loudly.
#pragma once

#include <segue/plugin.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace segue::config {

// The largest magnitude of a config number (ConfigReader::number and numbers).
inline constexpr double max_config_magnitude = 1e12;

// The JSON type name used in messages ("a number", "an array", ...).
inline std::string describe(const nlohmann::json &j) {
   switch (j.type()) {
   case nlohmann::json::value_t::null:
      return "null";
   case nlohmann::json::value_t::boolean:
      return "a boolean";
   case nlohmann::json::value_t::number_integer:
   case nlohmann::json::value_t::number_unsigned:
   case nlohmann::json::value_t::number_float:
      return "a number";
   case nlohmann::json::value_t::string:
      return "a string";
   case nlohmann::json::value_t::array:
      return "an array";
   case nlohmann::json::value_t::object:
      return "an object";
   default:
      return "an unsupported value";
   }
}

// A JSON object at `path` inside the config, with tracking of the keys read.
class Object {
 public:
   // Parses `text`, which must be a JSON object.
   static nlohmann::json parse(std::string_view text, const std::string &path = "") {
      nlohmann::json j;
      try {
         j = nlohmann::json::parse(text.begin(), text.end());
      } catch (const nlohmann::json::parse_error &e) {
         throw ConfigError(path, std::string("not valid JSON (") + e.what() + ")");
      }
      if (!j.is_object())
         throw ConfigError(path, "expected a JSON object, got " + describe(j));
      return j;
   }

   Object(const nlohmann::json &j, std::string path) : j_(j), path_(std::move(path)) {
      if (!j_.is_object())
         throw ConfigError(path_, "expected an object, got " + describe(j_));
   }

   const std::string &path() const noexcept { return path_; }
   std::string        key(std::string_view name) const {
             return path_.empty() ? std::string(name) : path_ + "." + std::string(name);
   }

   bool has(std::string_view name) const { return j_.contains(std::string(name)); }

   // The raw value (marks the key as read); throws if missing.
   const nlohmann::json &at(std::string_view name) {
      const std::string n(name);
      used_.insert(n);
      if (!j_.contains(n))
         throw ConfigError(key(name), "missing (required)");
      return j_.at(n);
   }
   // Marks a key as known without reading it (e.g. metadata a skill ignores).
   void ignore(std::string_view name) { used_.insert(std::string(name)); }

   double number(std::string_view name) { return to_number(at(name), key(name)); }
   double number(std::string_view name, double fallback) {
      return has(name) ? number(name) : (ignore(name), fallback);
   }
   std::optional<double> optional_number(std::string_view name) {
      if (!has(name))
         return std::nullopt;
      return number(name);
   }

   long integer(std::string_view name) {
      const auto &v = at(name);
      if (!v.is_number_integer() && !v.is_number_unsigned())
         throw ConfigError(key(name), "expected an integer, got " + describe(v));
      return v.get<long>();
   }

   std::string string(std::string_view name) {
      const auto &v = at(name);
      if (!v.is_string())
         throw ConfigError(key(name), "expected a string, got " + describe(v));
      return v.get<std::string>();
   }

   // An array of numbers; `size` > 0 requires exactly that many.
   std::vector<double> vector(std::string_view name, std::size_t size = 0) {
      return to_vector(at(name), key(name), size);
   }

   Object object(std::string_view name) { return Object(at(name), key(name)); }

   // Throws for the first key present but never read or ignored.
   void finish() const {
      for (auto it = j_.begin(); it != j_.end(); ++it)
         if (used_.count(it.key()) == 0) {
            std::string known;
            for (const auto &k : used_)
               known += (known.empty() ? "" : ", ") + k;
            throw ConfigError(key(it.key()), "unknown key (known keys: " + known + ")");
         }
   }

   const nlohmann::json &json() const noexcept { return j_; }

   static double to_number(const nlohmann::json &v, const std::string &key) {
      if (!v.is_number())
         throw ConfigError(key, "expected a number, got " + describe(v));
      const double d = v.get<double>();
      if (!std::isfinite(d))
         throw ConfigError(key, "expected a finite number");
      // Beyond this no position, gain or duration is physical, and a skill's outputs built from it
      // would overflow the blend problem (a goal of 1e300 made an "infeasible QP").
      if (std::abs(d) > max_config_magnitude)
         throw ConfigError(key, "expected a number within ±1e12, got " + v.dump());
      return d;
   }

   static std::vector<double>
   to_vector(const nlohmann::json &v, const std::string &key, std::size_t size = 0) {
      if (!v.is_array())
         throw ConfigError(key, "expected an array of numbers, got " + describe(v));
      if (size > 0 && v.size() != size)
         throw ConfigError(key, "expected " + std::to_string(size) + " numbers, got " +
                                    std::to_string(v.size()));
      std::vector<double> out;
      out.reserve(v.size());
      for (std::size_t i = 0; i < v.size(); ++i)
         out.push_back(to_number(v[i], key + "[" + std::to_string(i) + "]"));
      return out;
   }

 private:
   const nlohmann::json &j_;
   std::string           path_;
   std::set<std::string> used_;
};

} // namespace segue::config
