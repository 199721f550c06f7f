#include <segue/host/skill_info.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <set>
#include <string_view>

namespace segue::host {

bool ChannelInfo::resolved() const noexcept {
   return output_size() > 0;
}

int ChannelInfo::output_size() const noexcept {
   if (dim <= 0)
      return 0;
   return static_cast<int>(segue_channel_output_size(geometry, static_cast<uint32_t>(dim), level));
}

int SkillInfo::state_size() const noexcept {
   int n = 0;
   for (const auto &c : channels) {
      if (!c.resolved())
         return 0;
      n += c.dim;
   }
   return n;
}

int SkillInfo::output_size() const noexcept {
   int n = 0;
   for (const auto &c : channels) {
      if (!c.resolved())
         return 0;
      n += c.output_size();
   }
   return n;
}

const ChannelInfo *SkillInfo::channel(std::string_view name) const noexcept {
   for (const auto &c : channels)
      if (c.name == name)
         return &c;
   return nullptr;
}

std::string geometry_name(segue_geometry_t geometry) {
   switch (geometry) {
   case SEGUE_GEOMETRY_CONFIGURED:
      return "configured";
   case SEGUE_GEOMETRY_EUCLIDEAN:
      return "euclidean";
   case SEGUE_GEOMETRY_UNIT_QUATERNION:
      return "unit_quaternion";
   case SEGUE_GEOMETRY_UNIT_VECTOR:
      return "unit_vector";
   default:
      return fmt::format("unknown({})", geometry);
   }
}

std::string level_name(segue_level_t level) {
   switch (level) {
   case SEGUE_LEVEL_TARGET:
      return "target";
   case SEGUE_LEVEL_VELOCITY:
      return "velocity";
   default:
      return fmt::format("unknown({})", level);
   }
}

namespace {

// The fields both sides know: a reader never touches bytes past the writer's struct_size, and
// fields the writer did not have keep their zero default.
segue_descriptor_t read_descriptor(const segue_descriptor_t *d) {
   segue_descriptor_t copy{};
   std::memcpy(&copy, d, std::min<std::size_t>(d->struct_size, sizeof copy));
   return copy;
}

segue_channel_t read_channel(const segue_channel_t *c) {
   segue_channel_t copy{};
   std::memcpy(&copy, c, std::min<std::size_t>(c->struct_size, sizeof copy));
   return copy;
}

std::string str(const char *s) {
   return s == nullptr ? std::string() : std::string(s);
}

// A string of the plugin's for a one-line message: in single quotes, what is not printable ASCII
// as \xNN (messages end up in JSON reports, which must be valid UTF-8).
std::string printable(std::string_view text) {
   std::string out = "'";
   for (const char ch : text.substr(0, 200)) {
      const auto c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c >= 0x7f || c == '\\')
         out += fmt::format("\\x{:02x}", c);
      else
         out += ch;
   }
   return out + (text.size() > 200 ? "...'" : "'");
}

// Lowercase segments of [a-z0-9_-], separated by single dots, at least two segments.
bool is_reverse_dns(std::string_view id) {
   if (id.empty() || id.size() > 255 || id.front() == '.' || id.back() == '.')
      return false;
   bool dot = false;
   char prev = 0;
   for (char c : id) {
      if (c == '.') {
         if (prev == '.')
            return false;
         dot = true;
      } else if (!(std::islower(static_cast<unsigned char>(c)) ||
                   std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
         return false;
      }
      prev = c;
   }
   return dot;
}

bool is_alnum_or_hyphen(char c) {
   return std::isalnum(static_cast<unsigned char>(c)) || c == '-';
}

bool all_digits(std::string_view s) {
   return std::all_of(s.begin(), s.end(),
                      [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// Dot-separated non-empty identifiers of [0-9A-Za-z-]; numeric ones without leading zeros if
// `numeric_no_leading_zero` (semver's pre-release rule; build metadata allows them).
bool is_identifiers(std::string_view s, bool numeric_no_leading_zero) {
   std::size_t start = 0;
   while (true) {
      const std::size_t      dot = s.find('.', start);
      const std::string_view id =
          s.substr(start, dot == std::string_view::npos ? dot : dot - start);
      if (id.empty() || !std::all_of(id.begin(), id.end(), is_alnum_or_hyphen))
         return false;
      if (numeric_no_leading_zero && all_digits(id) && id.size() > 1 && id[0] == '0')
         return false;
      if (dot == std::string_view::npos)
         return true;
      start = dot + 1;
   }
}

// Semantic Versioning 2.0.0: MAJOR.MINOR.PATCH, each a number without leading zeros, then an
// optional "-pre.release" and an optional "+build.metadata".
bool is_semver(std::string_view v) {
   const std::size_t plus = v.find('+');
   if (plus != std::string_view::npos && !is_identifiers(v.substr(plus + 1), false))
      return false;
   v = v.substr(0, plus);
   const std::size_t minus = v.find('-');
   if (minus != std::string_view::npos && !is_identifiers(v.substr(minus + 1), true))
      return false;
   v = v.substr(0, minus);
   for (int part = 0; part < 3; ++part) {
      const std::size_t      dot = v.find('.');
      const std::string_view number = v.substr(0, dot);
      if (number.empty() || !all_digits(number) || (number.size() > 1 && number[0] == '0'))
         return false;
      if ((part < 2) != (dot != std::string_view::npos))
         return false;
      v = part < 2 ? v.substr(dot + 1) : std::string_view();
   }
   return true;
}

bool valid_utf8(std::string_view s) {
   for (std::size_t i = 0; i < s.size();) {
      const auto c = static_cast<unsigned char>(s[i]);
      int        n = 0;
      if (c < 0x80)
         n = 0;
      else if ((c & 0xE0) == 0xC0 && c >= 0xC2)
         n = 1;
      else if ((c & 0xF0) == 0xE0)
         n = 2;
      else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
         n = 3;
      else
         return false;
      ++i;
      for (int k = 0; k < n; ++k, ++i)
         if (i >= s.size() || (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80)
            return false;
   }
   return true;
}

// A text field: mandatory ones non-empty; all at most max_text_bytes of UTF-8.
void check_text(std::vector<std::string> &problems,
                const char               *field,
                const char               *value,
                bool                      mandatory) {
   if (value == nullptr || value[0] == '\0') {
      if (mandatory)
         problems.push_back(fmt::format("{} is empty", field));
      return;
   }
   const std::string_view text(value);
   if (text.size() > max_text_bytes)
      problems.push_back(fmt::format("{} is longer than {} bytes", field, max_text_bytes));
   else if (!valid_utf8(text))
      problems.push_back(fmt::format("{} is not valid UTF-8", field));
}

void check_schema(std::vector<std::string> &problems, const char *text) {
   if (text == nullptr || text[0] == '\0')
      return;
   const auto schema = nlohmann::json::parse(text, nullptr, false);
   if (schema.is_discarded()) {
      problems.emplace_back("config_schema_json is not valid JSON");
   } else if (!schema.is_object()) {
      problems.emplace_back("config_schema_json is not a JSON Schema (object)");
   } else if (schema.contains("examples")) {
      const auto &examples = schema["examples"];
      if (!examples.is_array() || examples.empty())
         problems.emplace_back("config_schema_json: \"examples\" is not a non-empty array");
      else if (!std::all_of(examples.begin(), examples.end(),
                            [](const auto &e) { return e.is_object(); }))
         problems.emplace_back("config_schema_json: an entry of \"examples\" is not an object");
   }
}

void check_channel(std::vector<std::string> &problems,
                   std::set<std::string>    &names,
                   const segue_channel_t    *channel,
                   uint32_t                  i,
                   bool                      instance) {
   if (channel == nullptr) {
      problems.push_back(fmt::format("channel {} is NULL", i));
      return;
   }
   if (channel->struct_size < SEGUE_CHANNEL_SIZE_1_0) {
      problems.push_back(
          fmt::format("channel {} struct_size {} is smaller than the ABI 1.0 minimum {}", i,
                      channel->struct_size, SEGUE_CHANNEL_SIZE_1_0));
      return;
   }
   const segue_channel_t c = read_channel(channel);
   if (c.name == nullptr || c.name[0] == '\0') {
      problems.push_back(fmt::format("channel {} has an empty name", i));
      return;
   }
   std::vector<std::string> name_problems;
   check_text(name_problems, "name", c.name, true);
   for (const auto &p : name_problems)
      problems.push_back(fmt::format("channel {}: {}", i, p));
   const std::string name = printable(c.name);
   if (!names.insert(c.name).second)
      problems.push_back(fmt::format("duplicate channel name {}", name));
   if (c.level != SEGUE_LEVEL_TARGET && c.level != SEGUE_LEVEL_VELOCITY)
      problems.push_back(fmt::format("channel {} has unknown level {}", name, c.level));
   else if (c.geometry < SEGUE_GEOMETRY_CONFIGURED || c.geometry > SEGUE_GEOMETRY_UNIT_VECTOR)
      problems.push_back(fmt::format("channel {} has unknown geometry {}", name, c.geometry));
   else if (const bool resolved = c.geometry != SEGUE_GEOMETRY_CONFIGURED && c.dim != 0;
            instance && !resolved)
      problems.push_back(fmt::format("instance channel {} has no concrete geometry and dim", name));
   else if (resolved && segue_channel_output_size(c.geometry, c.dim, c.level) == 0)
      problems.push_back(fmt::format("channel {}: dim {} is invalid for geometry {}", name, c.dim,
                                     geometry_name(c.geometry)));
   else if (c.dim > max_channel_dim)
      problems.push_back(fmt::format("channel {}: dim {} is implausible", name, c.dim));
}

void check_keywords(std::vector<std::string> &problems, const char *const *keywords) {
   if (keywords == nullptr)
      return;
   std::set<std::string> seen;
   std::size_t           k = 0;
   for (; k < max_keywords && keywords[k] != nullptr; ++k) {
      if (keywords[k][0] == '\0')
         problems.push_back(fmt::format("keyword {} is empty", k));
      else if (!seen.insert(keywords[k]).second)
         problems.push_back(fmt::format("duplicate keyword {}", printable(keywords[k])));
   }
   if (k == max_keywords)
      problems.push_back(
          fmt::format("keywords: no NULL terminator within {} entries", max_keywords));
}

} // namespace

std::vector<std::string> descriptor_problems(const segue_descriptor_t *descriptor, bool instance) {
   if (descriptor == nullptr)
      return {"descriptor is NULL"};
   if (descriptor->struct_size < SEGUE_DESCRIPTOR_SIZE_MIN)
      return {fmt::format("descriptor struct_size {} is smaller than the ABI 1.0 minimum {}",
                          descriptor->struct_size, SEGUE_DESCRIPTOR_SIZE_MIN)};
   const segue_descriptor_t d = read_descriptor(descriptor);
   std::vector<std::string> p;
   if (d.id == nullptr || d.id[0] == '\0')
      p.emplace_back("descriptor id is empty");
   else if (!is_reverse_dns(d.id))
      p.push_back(fmt::format("id {} is not reverse-DNS (lowercase [a-z0-9_-] segments separated "
                              "by dots, e.g. 'org.example.reach')",
                              printable(d.id)));
   check_text(p, "name", d.name, true);
   check_text(p, "version", d.version, true);
   if (d.version != nullptr && d.version[0] != '\0' && !is_semver(d.version))
      p.push_back(fmt::format("version {} is not MAJOR.MINOR.PATCH (semantic versioning: numbers "
                              "without leading zeros, optional -pre-release and +build)",
                              printable(d.version)));
   check_text(p, "vendor", d.vendor, false);
   check_text(p, "description", d.description, false);
   check_text(p, "config_schema_json", d.config_schema_json, false);
   check_schema(p, d.config_schema_json);
   if (d.channel_count < 1)
      p.emplace_back("has no channels (channel_count is 0)");
   else if (d.channel_count > max_channels)
      p.push_back(fmt::format("channel_count {} is implausible", d.channel_count));
   else if (d.channels == nullptr)
      p.emplace_back("channels is NULL");
   else {
      std::set<std::string> names;
      for (uint32_t i = 0; i < d.channel_count; ++i)
         check_channel(p, names, d.channels[i], i, instance);
   }
   check_text(p, "url", d.url, false); // NULL when the plugin's descriptor ends before it
   check_keywords(p, d.keywords);
   return p;
}

std::string check_descriptor(const segue_descriptor_t *descriptor, bool instance) {
   const std::vector<std::string> problems = descriptor_problems(descriptor, instance);
   if (problems.empty())
      return {};
   // Once the id is readable, the message says whose descriptor it is.
   const segue_descriptor_t d = read_descriptor(descriptor);
   if (d.id != nullptr && is_reverse_dns(d.id))
      return fmt::format("'{}': {}", d.id, problems.front());
   return problems.front();
}

std::vector<std::string> instance_problems(const SkillInfo &instance, const SkillInfo &factory) {
   std::vector<std::string> p;
   if (instance.id != factory.id)
      p.push_back(fmt::format("instance descriptor id is {}", printable(instance.id)));
   if (instance.name != factory.name || instance.version != factory.version)
      p.emplace_back("instance name/version differ from the factory descriptor");
   if (instance.channels.size() != factory.channels.size()) {
      p.emplace_back("instance descriptor has a different number of channels");
      return p;
   }
   for (std::size_t i = 0; i < instance.channels.size(); ++i) {
      const ChannelInfo &a = factory.channels[i], &b = instance.channels[i];
      std::string        why;
      if (a.name != b.name)
         why = fmt::format("the factory's is named {}", printable(a.name));
      else if (a.level != b.level)
         why = fmt::format("level {}, the factory declared {}", level_name(b.level),
                           level_name(a.level));
      else if (a.geometry != SEGUE_GEOMETRY_CONFIGURED && a.geometry != b.geometry)
         why = fmt::format("geometry {}, the factory declared {}", geometry_name(b.geometry),
                           geometry_name(a.geometry));
      else if (a.dim != 0 && a.dim != b.dim)
         why = fmt::format("dim {}, the factory declared {}", b.dim, a.dim);
      if (!why.empty())
         p.push_back(fmt::format("instance channel {} ({}) contradicts the factory descriptor: {}",
                                 i, printable(b.name), why));
   }
   return p;
}

SkillInfo to_skill_info(const segue_descriptor_t *descriptor, const std::string &library_path) {
   const segue_descriptor_t d = read_descriptor(descriptor);
   SkillInfo                info;
   info.id = str(d.id);
   info.name = str(d.name);
   info.version = str(d.version);
   info.vendor = str(d.vendor);
   info.description = str(d.description);
   info.config_schema = str(d.config_schema_json);
   info.url = str(d.url);
   if (d.keywords != nullptr)
      for (const char *const *k = d.keywords; *k != nullptr; ++k)
         info.keywords.emplace_back(*k);
   for (uint32_t i = 0; i < d.channel_count; ++i) {
      const segue_channel_t c = read_channel(d.channels[i]);
      info.channels.push_back({str(c.name), c.geometry, static_cast<int>(c.dim), c.level});
   }
   info.library_path = library_path;
   return info;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string> &candidates) {
   std::string best;
   std::size_t best_distance = std::string::npos;
   for (const auto &candidate : candidates) {
      // Levenshtein distance, one row.
      std::vector<std::size_t> row(candidate.size() + 1);
      for (std::size_t j = 0; j <= candidate.size(); ++j)
         row[j] = j;
      for (std::size_t i = 1; i <= word.size(); ++i) {
         std::size_t diagonal = row[0];
         row[0] = i;
         for (std::size_t j = 1; j <= candidate.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min(
                {row[j] + 1, row[j - 1] + 1, diagonal + (word[i - 1] == candidate[j - 1] ? 0 : 1)});
            diagonal = up;
         }
      }
      if (row.back() < best_distance) {
         best_distance = row.back();
         best = candidate;
      }
   }
   // Close enough to be a typo: at most a third of the word (and at least one edit allowed), and
   // not every letter of it ('z' is no typo of 'x').
   const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
   return best_distance <= limit && best_distance < word.size() ? best : std::string();
}

} // namespace segue::host
