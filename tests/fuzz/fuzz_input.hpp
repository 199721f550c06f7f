// The parsers under fuzz read files: each input is written to one scratch file, rewritten per run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace segue::fuzz {

// A private folder under $TMPDIR (or /tmp) for this process's scratch file, with `links` to the
// sample's folders so that relative paths of a fuzzed manifest (robots/, data/, skills/) resolve.
inline std::filesystem::path scratch_folder(const char *name) {
   const char *tmp = std::getenv("TMPDIR");
   const auto  folder = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                       ("segue-fuzz-" + std::string(name) + "-" + std::to_string(::getpid()));
   std::filesystem::create_directories(folder);
   return folder;
}

// Writes the input to `path` (truncating it), so that the parser reads exactly these bytes.
inline void write_input(const std::string &path, const std::uint8_t *data, std::size_t size) {
   std::FILE *f = std::fopen(path.c_str(), "wb");
   if (f == nullptr)
      std::abort(); // the fuzzer's own set-up failed, not the parser
   if (size > 0 && std::fwrite(data, 1, size, f) != size)
      std::abort();
   std::fclose(f);
}

} // namespace segue::fuzz
