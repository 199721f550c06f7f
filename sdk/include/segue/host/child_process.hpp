// Runs a program in a disposable child process with a time limit: the machinery behind
// `segue check-plugin`'s checks and the out-of-process plugin scan (plugin_registry.hpp). The
// child's result channel is fd 3 (one JSON object a line; the last one counts); its stdout and
// stderr are captured, never shared with the caller's.
#pragma once

#include <nlohmann/json.hpp>

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace segue::host {

struct ChildOutcome {
   bool           timed_out = false;
   bool           exited = false;
   int            exit_code = 0;
   int            signal = 0;
   nlohmann::json verdict;     // the last JSON line the child wrote on fd 3 (or null)
   std::string    last_output; // the last non-empty line of its stdout/stderr
   double         seconds = 0.0;
   std::size_t    peak_rss_bytes = 0;    // the child's largest resident set (ru_maxrss)
   std::size_t    late_growth_bytes = 0; // timed out: how much it grew in the second half

   // A child that timed out this large (1 GiB), or still growing fast (16 MiB in the second half
   // of its time), was allocating, not looping or waiting.
   bool memory_grew() const noexcept {
      return peak_rss_bytes >= (std::size_t{1} << 30) ||
             late_growth_bytes >= (std::size_t{16} << 20);
   }
};

struct ChildLimits {
   double        timeout_seconds = 10.0;
   std::string   preload;                 // prepended to LD_PRELOAD ("" for none)
   unsigned long address_space_bytes = 0; // RLIMIT_AS (0: none; ASan cannot run under one)
};

// fork + exec `args` (args[0] an absolute path) in a process group of its own, stdin /dev/null, no
// core dump; kills the whole group after the timeout. Throws std::runtime_error if pipe or fork
// fails.
ChildOutcome run_child(const std::vector<std::string> &args, const ChildLimits &limits);

// The resident set of a live process (/proc/PID/statm); 0 when it cannot be read.
std::size_t resident_bytes(pid_t pid);

// "SIGABRT (Aborted)".
std::string signal_text(int sig);

} // namespace segue::host
