// Strict reading of JSON documents with errors that name the file and the JSON pointer, and unknown
// keys rejected with a did-you-mean suggestion.
#pragma once

#include "segue/task/errors.hpp"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace segue::task {

// A view of one JSON value together with where it sits: the file and the JSON pointer.
class JsonNode {
 public:
   JsonNode(const nlohmann::json &value, std::string file, std::string pointer = "");

   const nlohmann::json &value() const { return *value_; }
   const std::string    &file() const { return file_; }
   const std::string    &pointer() const { return pointer_; }

   [[noreturn]] void fail(std::string_view what) const;

   bool has(std::string_view key) const;
   // The member `key` of this object; throws InputError when missing.
   JsonNode                at(std::string_view key) const;
   std::optional<JsonNode> find(std::string_view key) const;
   JsonNode                operator[](std::size_t index) const;
   std::size_t             size() const;

   // Rejects any key not in `allowed`, suggesting the closest allowed one.
   void allow_only(std::initializer_list<std::string_view> allowed) const;

   const JsonNode &expect_object() const;
   const JsonNode &expect_array() const;

   std::string              as_string() const;
   double                   as_number() const;
   int                      as_int() const;
   bool                     as_bool() const;
   std::vector<double>      as_numbers() const;
   std::vector<std::string> as_strings() const;

   std::string get_string(std::string_view key, std::optional<std::string> fallback = {}) const;
   double      get_number(std::string_view key, std::optional<double> fallback = {}) const;
   int         get_int(std::string_view key, std::optional<int> fallback = {}) const;
   bool        get_bool(std::string_view key, std::optional<bool> fallback = {}) const;

 private:
   const nlohmann::json *value_;
   std::string           file_;
   std::string           pointer_;
};

// `key` as one JSON pointer token (RFC 6901: ~ → ~0, / → ~1).
std::string pointer_token(std::string_view key);

// The closest candidate by edit distance, or empty when nothing is close.
std::string closest_match(std::string_view word, const std::vector<std::string> &candidates);

// Deepest nesting of arrays and objects a JSON input may have. Every walker of a document (variable
// substitution, the checks, dump() when a config goes to a plugin) recurses: this bound, checked
// while parsing, keeps them all far from the stack's end.
inline constexpr std::size_t max_json_nesting = 128;

// Parses a JSON file; a missing file, a syntax error or nesting deeper than max_json_nesting is an
// InputError naming the file (and line, or the pointer of the innermost container too deep).
nlohmann::json read_json_file(const std::string &path);

// The text of `json` for a file or the terminal. Bytes that are not UTF-8 (a path in a folder named
// in another encoding) are written as U+FFFD instead of making the dump throw.
template <class Json> std::string json_text(const Json &json, int indent = -1) {
   return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}

} // namespace segue::task
