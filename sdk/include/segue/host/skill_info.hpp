// What the host knows about a skill: a copy of its descriptor, owned by the host.
#pragma once

#include <segue/abi/segue.h>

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

// Checks a descriptor against docs/abi.md (mandatory fields, reverse-DNS id, version, schema
// JSON, channels). `instance` requires every channel to be resolved. Reads only the fields both
// sides know (struct_size). Returns "" if valid, else the first problem found.
std::string check_descriptor(const segue_descriptor_t *descriptor, bool instance);

// Copies a descriptor (already checked) into a SkillInfo.
SkillInfo to_skill_info(const segue_descriptor_t *descriptor, const std::string &library_path);

// The candidate closest to `word` by edit distance, or "" if none is reasonably close.
std::string did_you_mean(std::string_view word, const std::vector<std::string> &candidates);

} // namespace segue::host
