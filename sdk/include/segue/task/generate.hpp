// Demonstrations with a known answer: the task's own skills executed with a given weight profile
// w_k(s) (docs/method.md §6: "demonstrations made by the skills themselves are the clean test of
// the learning pipeline"). Used by `segue generate`; documented in docs/manifest.md.
#pragma once

#include "segue/task/csv_table.hpp"
#include "segue/task/task.hpp"

#include <string>

namespace segue::task {

// `profile` has a phase column `s` and one column `w_<skill name>` per skill; weights are
// interpolated linearly in s and W = diag(w_k I). Runs the manifest's execution from its q0 and
// returns the demonstration as CSV text: step, s, q_<joint>..., every quantity under the column
// names of the manifest's first demonstration (or <quantity>[i] without a training section), then
// w_<skill>... . Throws InputError on a bad profile, PluginFailure / TaskFailure-like runtime_error
// when the run stops.
std::string generate_demonstration(Task &task, const CsvTable &profile);

} // namespace segue::task
