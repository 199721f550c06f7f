// Training samples from demonstrations (docs/method.md §4): at every demonstrated step t ≥ 1 the
// skills are evaluated at the state of step t − 1, and the demonstrated displacement ξ_t ⊖ ξ_{t−1}
// of every quantity is the control value z̃ the blend should have produced at phase s_t.
#pragma once

#include "segue/task/csv_table.hpp"
#include "segue/task/task.hpp"
#include "segue/train/trainer.hpp"

#include <Eigen/Core>

#include <vector>

namespace segue::task {

struct Dataset {
   std::vector<double> phase;   // N samples
   Eigen::MatrixXd     z_hat;   // n_z × N: every skill's desired displacement per step (tangent)
   Eigen::MatrixXd     z_tilde; // n_z × N: the demonstrated displacement of each block's quantity
   // n_y × N when the training problem has bounds (/quantities/*/bounds, /training/bounds): the
   // bounds on each step's displacement, bound − value at the step's start; ±infinity: none.
   // Empty otherwise.
   Eigen::MatrixXd       y_lower, y_upper;
   std::vector<CsvTable> tables; // the demonstrations as read, manifest order
};

// Reads every demonstration of the manifest's training section and evaluates the task's skills on
// it. Throws InputError (missing column, non-finite value, fewer than 3 rows, phase not strictly
// increasing or outside [0, 1], a unit quantity that is not unit) or PluginFailure (a skill
// failed).
Dataset build_dataset(Task &task);

// The trainer's samples: one per column of the dataset.
std::vector<train::Sample> to_samples(const Dataset &data);

// The blend's unit, shared with the executor (segue/compose/blend_layout.hpp).
using segue::desired_displacement;

} // namespace segue::task
