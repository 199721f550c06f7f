// What the host knows about a skill: a copy of its descriptor, owned by the host.
#pragma once

#include <segue/abi/segue.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace segue::host {

struct ChannelInfo {
   std::string      name;
   segue_geometry_t geometry = SEGUE_GEOMETRY_CONFIGURED; // CONFIGURED (0): set by the config
   int              dim = 0;                              // 0: set by the config
   segue_level_t    level = SEGUE_LEVEL_TARGET;

   // True iff geometry and dim are known (always true for an instance's channels).
   bool resolved() const noexcept;
   // Number of values evaluate() writes for this channel; 0 if not resolved.
   int output_size() const noexcept;
};

struct SkillInfo {
   std::string              id, name, version, vendor, description, config_schema, url;
   std::vector<std::string> keywords;
   std::vector<ChannelInfo> channels;
   std::string              library_path; // absolute path of the library that provides it

   // Sum of the channels' dim (the state evaluate() reads); 0 if some channel is unresolved.
   int state_size() const noexcept;
   // Sum of the channels' output sizes; 0 if some channel is unresolved.
   int output_size() const noexcept;
   // The channel called `name`, or nullptr.
   const ChannelInfo *channel(std::string_view name) const noexcept;
};

// "euclidean", "unit_quaternion", "unit_vector", "configured"; "unknown(<n>)" otherwise.
std::string geometry_name(segue_geometry_t geometry);
// "target", "velocity"; "unknown(<n>)" otherwise.
std::string level_name(segue_level_t level);

// The limits of a plausible plugin (docs/abi.md, section 2): beyond them a descriptor is taken to
// be garbage rather than a skill.
inline constexpr uint32_t    max_skills = 1024;      // skills per library
inline constexpr uint32_t    max_channels = 256;     // channels per skill
inline constexpr uint32_t    max_channel_dim = 4096; // a channel's dim
inline constexpr std::size_t max_text_bytes = 4096;  // each string field
inline constexpr std::size_t max_keywords = 256;     // keywords before the NULL terminator

// The descriptor rules of docs/abi.md, the one implementation used by loading (check_descriptor)
// and by `segue check-plugin` (descriptor-fields, descriptor-consistency): struct_size; a
// reverse-DNS id; a name; a semantic version; UTF-8 strings of at most max_text_bytes; a config
// schema that is a JSON object, its "examples" objects; 1..max_channels channels with unique
// names, a known level and geometry, a dim that fits the geometry; unique, non-empty keywords.
// `instance` requires every channel to be resolved (a concrete geometry and dim). Reads only the
// fields both sides know (struct_size). Every problem found, one line each, in field order; empty
// if valid.
std::vector<std::string> descriptor_problems(const segue_descriptor_t *descriptor, bool instance);

// The first of descriptor_problems(), prefixed with "'<id>': " once the id is valid; "" if valid.
std::string check_descriptor(const segue_descriptor_t *descriptor, bool instance);

// How an instance's descriptor (already checked, with resolved channels) breaks the factory's
// (docs/abi.md, configured channels): id, name, version, channel count, channel names and levels
// equal; geometry and dim equal wherever the factory gave them. Used by PluginRegistry::create and
// by the descriptor-consistency check. Empty if consistent.
std::vector<std::string> instance_problems(const SkillInfo &instance, const SkillInfo &factory);

// Copies a descriptor (already checked) into a SkillInfo.
SkillInfo to_skill_info(const segue_descriptor_t *descriptor, const std::string &library_path);

// The candidate closest to `word` by edit distance, or "" if none is reasonably close.
std::string did_you_mean(std::string_view word, const std::vector<std::string> &candidates);

} // namespace segue::host
