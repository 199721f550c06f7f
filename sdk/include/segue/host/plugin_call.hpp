// The plugin call in progress in this process, for a program's own guards: the `segue` CLI's
// unrequested-exit guard and its watchdog read it (docs/robustness.md). The SDK only records it
// (around create, evaluate, reset and destroy, and while a library is loaded); it never acts on it,
// and never touches the process's exit or its stdout. One record for the process: the host calls
// plugins from one thread at a time.
#pragma once

#include <cstdint>

namespace segue::host {

struct PluginCall {
   const char  *skill_id = nullptr; // nullptr: no plugin code is running
   const char  *function = nullptr; // "evaluate", "reset", "create", "destroy", "load"
   std::int64_t started_ns = 0;     // std::chrono::steady_clock, nanoseconds since its epoch
};

// [thread-safe, async-signal-safe] The latest plugin call that has not returned yet.
PluginCall current_plugin_call() noexcept;

} // namespace segue::host
