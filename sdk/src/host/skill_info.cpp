#include <segue/host/skill_info.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <set>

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

bool non_empty(const char *s) {
   return s != nullptr && s[0] != '\0';
}
std::string str(const char *s) {
   return s == nullptr ? std::string() : std::string(s);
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

// "MAJOR.MINOR.PATCH", optionally followed by a pre-release/build suffix ("-rc1", "+abc").
bool is_semver(std::string_view v) {
   int         parts = 0;
   std::size_t i = 0;
   while (parts < 3) {
      const std::size_t start = i;
      while (i < v.size() && std::isdigit(static_cast<unsigned char>(v[i])))
         ++i;
      if (i == start)
         return false;
      ++parts;
      if (parts < 3) {
         if (i >= v.size() || v[i] != '.')
            return false;
         ++i;
      }
   }
   return i == v.size() || v[i] == '-' || v[i] == '+';
}

} // namespace

std::string check_descriptor(const segue_descriptor_t *descriptor, bool instance) {
   if (descriptor == nullptr)
      return "descriptor is NULL";
   if (descriptor->struct_size < SEGUE_DESCRIPTOR_SIZE_MIN)
      return fmt::format("descriptor struct_size {} is smaller than the ABI 1.0 minimum {}",
                         descriptor->struct_size, SEGUE_DESCRIPTOR_SIZE_MIN);
   const segue_descriptor_t d = read_descriptor(descriptor);
   if (!non_empty(d.id))
      return "descriptor id is empty";
   if (!is_reverse_dns(d.id))
      return fmt::format("id '{}' is not reverse-DNS (lowercase [a-z0-9_-] segments separated by "
                         "dots, e.g. 'org.example.reach')",
                         d.id);
   if (!non_empty(d.name))
      return fmt::format("'{}': name is empty", d.id);
   if (!non_empty(d.version))
      return fmt::format("'{}': version is empty", d.id);
   if (!is_semver(d.version))
      return fmt::format("'{}': version '{}' is not MAJOR.MINOR.PATCH", d.id, d.version);
   if (non_empty(d.config_schema_json)) {
      const auto schema = nlohmann::json::parse(d.config_schema_json, nullptr, false);
      if (schema.is_discarded())
         return fmt::format("'{}': config_schema_json is not valid JSON", d.id);
      if (!schema.is_object() && !schema.is_boolean())
         return fmt::format("'{}': config_schema_json is not a JSON Schema (object)", d.id);
   }
   if (d.channel_count < 1)
      return fmt::format("'{}': has no channels (channel_count is 0)", d.id);
   if (d.channel_count > 256)
      return fmt::format("'{}': channel_count {} is implausible", d.id, d.channel_count);
   if (d.channels == nullptr)
      return fmt::format("'{}': channels is NULL", d.id);
   std::set<std::string> names;
   for (uint32_t i = 0; i < d.channel_count; ++i) {
      if (d.channels[i] == nullptr)
         return fmt::format("'{}': channel {} is NULL", d.id, i);
      if (d.channels[i]->struct_size < SEGUE_CHANNEL_SIZE_1_0)
         return fmt::format(
             "'{}': channel {} struct_size {} is smaller than the ABI 1.0 minimum {}", d.id, i,
             d.channels[i]->struct_size, SEGUE_CHANNEL_SIZE_1_0);
      const segue_channel_t c = read_channel(d.channels[i]);
      if (!non_empty(c.name))
         return fmt::format("'{}': channel {} has an empty name", d.id, i);
      if (!names.insert(c.name).second)
         return fmt::format("'{}': duplicate channel name '{}'", d.id, c.name);
      if (c.level != SEGUE_LEVEL_TARGET && c.level != SEGUE_LEVEL_VELOCITY)
         return fmt::format("'{}': channel '{}' has unknown level {}", d.id, c.name, c.level);
      if (c.geometry < SEGUE_GEOMETRY_CONFIGURED || c.geometry > SEGUE_GEOMETRY_UNIT_VECTOR)
         return fmt::format("'{}': channel '{}' has unknown geometry {}", d.id, c.name, c.geometry);
      const bool resolved = c.geometry != SEGUE_GEOMETRY_CONFIGURED && c.dim != 0;
      if (instance && !resolved)
         return fmt::format("'{}': instance channel '{}' has no concrete geometry and dim", d.id,
                            c.name);
      if (resolved && segue_channel_output_size(c.geometry, c.dim, c.level) == 0)
         return fmt::format("'{}': channel '{}': dim {} is invalid for geometry {}", d.id, c.name,
                            c.dim, geometry_name(c.geometry));
      if (c.dim > 4096)
         return fmt::format("'{}': channel '{}': dim {} is implausible", d.id, c.name, c.dim);
   }
   return {};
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
   // Close enough to be a typo: at most a third of the word (and at least one edit allowed).
   const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
   return best_distance <= limit ? best : std::string();
}

} // namespace segue::host
