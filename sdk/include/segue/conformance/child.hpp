// The child side of the suite: runs ONE check in this process and writes its verdict as a JSON
// line to a file descriptor. The main() of the helper program segue-check-child; never call it
// in a process you care about, since it executes plugin code that may crash or hang.
#pragma once

namespace segue::conformance {

// argv (without the program name):
//   --library PATH --check ID [--skill ID] [--result-fd N] [--budget-us X] [--seed N]
//           [--config JSON]
//   --library PATH --enumerate [--result-fd N]      (lists the skill ids as one JSON line)
// Returns the process exit code (0 when a verdict was written, 2 on bad arguments).
int check_one_main(int argc, const char *const *argv);

} // namespace segue::conformance
