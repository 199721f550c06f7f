#include "segue/task/json_reader.hpp"

#include "segue/host/skill_info.hpp"
#include "segue/task/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace segue::task {
namespace {

std::string escape_pointer_token(std::string_view key) {
   std::string out;
   for (char c : key) {
      if (c == '~')
         out += "~0";
      else if (c == '/')
         out += "~1";
      else
         out += c;
   }
   return out;
}

std::string_view type_name(const nlohmann::json &v) {
   if (v.is_null())
      return "null";
   if (v.is_boolean())
      return "a boolean";
   if (v.is_number())
      return "a number";
   if (v.is_string())
      return "a string";
   if (v.is_array())
      return "an array";
   return "an object";
}

} // namespace

std::string pointer_token(std::string_view key) {
   return escape_pointer_token(key);
}

std::string closest_match(std::string_view word, const std::vector<std::string> &candidates) {
   return host::did_you_mean(word, candidates); // one suggestion rule for the whole host
}

JsonNode::JsonNode(const nlohmann::json &value, std::string file, std::string pointer)
    : value_(&value), file_(std::move(file)), pointer_(std::move(pointer)) {}

void JsonNode::fail(std::string_view what) const {
   throw InputError(fmt::format("{}: {}: {}", file_, pointer_.empty() ? "/" : pointer_, what));
}

bool JsonNode::has(std::string_view key) const {
   return value_->is_object() && value_->contains(key);
}

JsonNode JsonNode::at(std::string_view key) const {
   auto node = find(key);
   if (!node)
      fail(fmt::format("missing required key '{}'", key));
   return *node;
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
   if (!value_->is_object())
      fail(fmt::format("expected an object, found {}", type_name(*value_)));
   auto it = value_->find(key);
   if (it == value_->end())
      return std::nullopt;
   return JsonNode(*it, file_, pointer_ + "/" + escape_pointer_token(key));
}

JsonNode JsonNode::operator[](std::size_t index) const {
   return JsonNode((*value_)[index], file_, fmt::format("{}/{}", pointer_, index));
}

std::size_t JsonNode::size() const {
   return value_->size();
}

void JsonNode::allow_only(std::initializer_list<std::string_view> allowed) const {
   if (!value_->is_object())
      fail(fmt::format("expected an object, found {}", type_name(*value_)));
   for (auto it = value_->begin(); it != value_->end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end())
         continue;
      std::vector<std::string> names(allowed.begin(), allowed.end());
      const std::string        hint = closest_match(it.key(), names);
      JsonNode(*it, file_, pointer_ + "/" + escape_pointer_token(it.key()))
          .fail(hint.empty()
                    ? fmt::format("unknown key '{}'", it.key())
                    : fmt::format("unknown key '{}' (did you mean '{}'?)", it.key(), hint));
   }
}

const JsonNode &JsonNode::expect_object() const {
   if (!value_->is_object())
      fail(fmt::format("expected an object, found {}", type_name(*value_)));
   return *this;
}

const JsonNode &JsonNode::expect_array() const {
   if (!value_->is_array())
      fail(fmt::format("expected an array, found {}", type_name(*value_)));
   return *this;
}

std::string JsonNode::as_string() const {
   if (!value_->is_string())
      fail(fmt::format("expected a string, found {}", type_name(*value_)));
   return value_->get<std::string>();
}

double JsonNode::as_number() const {
   if (!value_->is_number())
      fail(fmt::format("expected a number, found {}", type_name(*value_)));
   const double v = value_->get<double>();
   if (!std::isfinite(v))
      fail("expected a finite number");
   return v;
}

int JsonNode::as_int() const {
   if (!value_->is_number_integer())
      fail(fmt::format("expected an integer, found {}", type_name(*value_)));
   // get<int>() would wrap 4294967296 to 0: out-of-range integers are an error, not a surprise.
   const bool fits =
       value_->is_number_unsigned()
           ? value_->get<std::uint64_t>() <= std::uint64_t(INT_MAX)
           : value_->get<std::int64_t>() >= INT_MIN && value_->get<std::int64_t>() <= INT_MAX;
   if (!fits)
      fail(fmt::format("{} is out of range for an integer (at most {})", value_->dump(), INT_MAX));
   return value_->get<int>();
}

bool JsonNode::as_bool() const {
   if (!value_->is_boolean())
      fail(fmt::format("expected a boolean, found {}", type_name(*value_)));
   return value_->get<bool>();
}

std::vector<double> JsonNode::as_numbers() const {
   if (!value_->is_array())
      fail(fmt::format("expected an array of numbers, found {}", type_name(*value_)));
   std::vector<double> out;
   for (std::size_t i = 0; i < size(); ++i)
      out.push_back((*this)[i].as_number());
   return out;
}

std::vector<std::string> JsonNode::as_strings() const {
   if (!value_->is_array())
      fail(fmt::format("expected an array of strings, found {}", type_name(*value_)));
   std::vector<std::string> out;
   for (std::size_t i = 0; i < size(); ++i)
      out.push_back((*this)[i].as_string());
   return out;
}

std::string JsonNode::get_string(std::string_view key, std::optional<std::string> fallback) const {
   auto node = find(key);
   if (!node && fallback)
      return *fallback;
   return node ? node->as_string() : at(key).as_string();
}

double JsonNode::get_number(std::string_view key, std::optional<double> fallback) const {
   auto node = find(key);
   if (!node && fallback)
      return *fallback;
   return node ? node->as_number() : at(key).as_number();
}

int JsonNode::get_int(std::string_view key, std::optional<int> fallback) const {
   auto node = find(key);
   if (!node && fallback)
      return *fallback;
   return node ? node->as_int() : at(key).as_int();
}

bool JsonNode::get_bool(std::string_view key, std::optional<bool> fallback) const {
   auto node = find(key);
   if (!node && fallback)
      return *fallback;
   return node ? node->as_bool() : at(key).as_bool();
}

nlohmann::json read_json_file(const std::string &path) {
   const std::string text = read_input_file(path, "a JSON file");
   // nlohmann keeps the last of two equal keys; a manifest saying "steps" twice is ambiguous, so
   // duplicates are refused, naming the JSON pointer of the second one.
   struct Container {
      bool                  array = false;
      std::size_t           index = 0; // array: the element being read
      std::string           key;       // object: the member being read
      std::set<std::string> keys;
   };
   std::vector<Container> open;
   const auto             element_done = [&] {
      if (!open.empty() && open.back().array)
         ++open.back().index;
   };
   const nlohmann::json::parser_callback_t unique_keys = [&](int,
                                                             nlohmann::json::parse_event_t event,
                                                             nlohmann::json               &parsed) {
      using Event = nlohmann::json::parse_event_t;
      if (event == Event::object_start || event == Event::array_start) {
         if (open.size() == max_json_nesting) {
            std::string pointer;
            for (const auto &c : open)
               pointer +=
                   c.array ? fmt::format("/{}", c.index) : fmt::format("/{}", pointer_token(c.key));
            if (pointer.size() > 80) // one line: the start of the path is what locates it
               pointer = pointer.substr(0, pointer.rfind('/', 60)) + "/...";
            throw InputError(fmt::format("{}: {}: arrays and objects nested deeper than {} levels",
                                         path, pointer, max_json_nesting));
         }
         open.push_back({event == Event::array_start, 0, {}, {}});
      } else if (event == Event::object_end || event == Event::array_end) {
         open.pop_back();
         element_done();
      } else if (event == Event::value) {
         element_done();
      } else if (event == Event::key) {
         Container &object = open.back();
         object.key = parsed.get<std::string>();
         if (!object.keys.insert(object.key).second) {
            std::string pointer;
            for (const auto &c : open)
               pointer +=
                   c.array ? fmt::format("/{}", c.index) : fmt::format("/{}", pointer_token(c.key));
            throw InputError(fmt::format("{}: {}: duplicate key '{}' (each key may appear once)",
                                         path, pointer, object.key));
         }
      }
      return true;
   };
   try {
      return nlohmann::json::parse(text, unique_keys);
   } catch (const nlohmann::json::parse_error &e) {
      // e.byte is the offset of the error; turn it into a line number.
      const std::size_t end = std::min<std::size_t>(e.byte, text.size());
      const auto        line = 1 + std::count(text.begin(), text.begin() + long(end), '\n');
      throw InputError(fmt::format("{}: line {}: invalid JSON ({})", path, line, e.what()));
   } catch (const nlohmann::json::exception &e) {
      // out_of_range.406: a number such as 1e400 that no double can hold.
      throw InputError(fmt::format("{}: invalid JSON ({})", path, e.what()));
   }
}

} // namespace segue::task
