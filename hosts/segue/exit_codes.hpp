// The exit codes of the `segue` command, in one place: 0 success, 1 task failed, 2 bad input,
// 3 a plugin misbehaved. What maps to which: the faults of a run (exit_code) and the errors a
// command throws (report_error).
#pragma once

#include <exception>

#include <segue/exec/executor.hpp>

namespace segue::cli {

enum ExitCode : int {
   exit_ok = 0,
   exit_task_failed = 1,
   exit_bad_input = 2,
   exit_plugin_failed = 3,
};

// The exit code of a run that stopped on `fault`: 0 none, 3 a skill's fault (or no skill left),
// 1 anything else (the task's own fault: input, limits, the QP).
int exit_code(exec::Fault fault) noexcept;

// Call inside a catch block: prints the exception in flight as one line on stderr
// ("segue COMMAND: error: ..." for bad input, "plugin error" for a plugin, "internal error"
// otherwise) and returns its exit code (2, 3, 1).
int report_error(const char *command);

// True for the error of a write to a pipe whose reader went away (SIGPIPE is ignored by the CLI):
// the command then ends quietly, exit 0, as report_error does.
bool broken_pipe(const std::exception &e) noexcept;

} // namespace segue::cli
