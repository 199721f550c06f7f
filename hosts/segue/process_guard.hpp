// The `segue` CLI's guards of its own process against plugin code (docs/robustness.md): stdout is
// never shared with plugins, an exit the CLI did not request ends with exit code 3 naming the
// skill, and a watchdog stops a skill call that runs past its budget. These belong to the CLI: the
// SDK never touches fd 1 or the process's exit.
#pragma once

#include <cstdio>

namespace segue::cli {

// Once, at start-up: the real stdout moves to a private descriptor (close-on-exec) and fd 1 is
// pointed at stderr, so whatever plugin code prints cannot corrupt the CLI's output; also installs
// the exit guard.
void guard_process();

// The CLI's own stdout (every command prints its results here, never to `stdout`).
std::FILE *output();

// Around an exec that must keep the CLI's stdout (bench re-executing itself): the private
// descriptor back on fd 1, and (when the exec failed) fd 1 pointed at stderr again.
void restore_stdout_for_exec();
void redirect_stdout();

// main() calls it with the command's exit code: from then on exit() is the CLI's own.
int exit_with(int code);

// Arms the watchdog (once; a later call sets a new limit): a plugin call (evaluate or reset) still
// running after `seconds` ends the process with exit code 3 and a message naming the skill.
void arm_watchdog(double seconds);

} // namespace segue::cli
