// Process isolation of a skill (docs/robustness.md, "Isolated skills"): the plugin library is
// loaded, and the skill created and evaluated, in a child process of its own (the program
// segue-skill-host), which shares one memory block with the host. A crash, a hang, heap corruption
// or an exit() there costs that skill only: its calls fail with SEGUE_ERR_INTERNAL and the host
// goes on, as for any run-time fault of a skill. Created by PluginRegistry::create_isolated().
//
// Per call, the host writes the state into the shared block, wakes the child with a futex, watches
// the reply word for at most IsolationOptions::spin_seconds (yielding its CPU between looks, so a
// child on the same CPU runs at once), then sleeps on the reply futex until the child's reply. The
// child sleeps in the kernel between calls: nothing spins while the skill is not being called.
// Extensions (get_extension) are not forwarded: an isolated skill has none.
#pragma once

#include <string>

namespace segue::host {

struct IsolationOptions {
   // The segue-skill-host program; empty: find_skill_host().
   std::string skill_host;
   // A call (evaluate, reset) that has not returned by then: the child is killed and the call
   // fails; so do later calls. Creating the skill may take up to create_timeout_seconds.
   double call_timeout_seconds = 1.0;
   double create_timeout_seconds = 10.0;
   // How long the host watches for the reply before it sleeps [s]: a reply within it needs no
   // wake-up of the host (on a VM, an inter-processor interrupt and a hypervisor exit). 0: sleep
   // at once. The host waits for the call either way; this only decides how.
   double spin_seconds = 20e-6;
};

// The segue-skill-host program: SEGUE_SKILL_HOST when set; else <prefix>/libexec/segue/ of the
// install prefix the running host code is in (the program's, or the library set_code_location()
// named: the Python module's), wherever it was moved; the program's own folder; the build tree's.
// "" if none exists.
std::string find_skill_host();

// The child's side (segue-skill-host's main): loads `library`, creates skill `id` with the config
// read from `control_fd`, reports on `control_fd`, then serves calls through the memory block
// `memory_fd` until the host asks it to destroy the skill, or the host (`host_pid`, its parent)
// ends: it looks once a second. Returns the process's exit code.
int skill_host_main(
    const char *library, const char *id, long host_pid, int control_fd, int memory_fd);

} // namespace segue::host
