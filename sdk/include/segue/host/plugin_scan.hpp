// Out-of-process plugin scanning: a child process loads each library, reads its descriptors and
// reports them, so a library whose constructors throw, abort, hang or print cannot harm the host
// (docs/robustness.md). Results are cached per file identity (path, size, mtime, ctime, inode).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace segue::host {

struct ScanOptions {
   // The command that scans one library: it is run as `scanner... <absolute library path>` and
   // must call scan_library_main() (the `segue` CLI: `segue --scan-library`). Empty: libraries
   // are loaded and read in this process (the SDK's default for embedding programs).
   std::vector<std::string> scanner;
   // The scan cache ("" for none); a missing or corrupt file is ignored and rewritten.
   std::string cache_file;
   // A scan that takes longer is killed and the library rejected.
   double timeout_seconds = 10.0;
};

// What DiscoverOptions starts from: in-process loading and no cache unless a program (the CLI, at
// start-up) sets otherwise. Not thread-safe: set it before discovering.
const ScanOptions &default_scan_options();
void               set_default_scan_options(ScanOptions options);

// $XDG_CACHE_HOME/segue/plugin-scan.json, or ~/.cache/segue/plugin-scan.json; "" when neither
// XDG_CACHE_HOME nor HOME is set.
std::string default_scan_cache_file();

// Why the dynamic loader refused a library, from its message (dlerror's text, bare or wrapped by
// Boost.DLL): `reason` is the loader's own text, unwrapped; `hint` says what to do about a missing
// dependency, an undefined symbol, a too-old runtime or a foreign architecture ("" otherwise).
struct LoaderFailure {
   std::string reason;
   std::string hint;
};
LoaderFailure explain_loader_failure(std::string_view message);

// The scanner side: loads `library` in this process, reads its descriptors and writes the report
// (one JSON line) on `result_fd`. Returns the process's exit code (0 once a report is written).
int scan_library_main(const char *library, int result_fd);

} // namespace segue::host
