// Task checks: named success criteria evaluated on a run (docs/manifest.md, "checks").
#pragma once

#include "segue/task/csv_table.hpp"
#include "segue/task/manifest.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace segue::task {

// What a run produced, one row per executed step (after the step's motion).
struct RunRecord {
   Eigen::VectorXd              phase;         // steps
   Eigen::MatrixXd              q;             // steps × dof
   std::vector<Eigen::MatrixXd> quantities;    // per manifest quantity: steps × dim
   Eigen::MatrixXd              skill_weights; // steps × skills (diagonal weight of each skill)
   double                       dt = 0.01;     // control period [s]
   int                          steps() const { return int(phase.size()); }
};

struct CheckOutcome {
   std::string           name;
   double                value = 0.0;
   std::optional<double> bound;     // value ≤ bound passes; none: reported only
   std::optional<double> min_bound; // value >= min_bound passes; none: no lower bound
   bool                  pass = true;
};

// Evaluates every check of the manifest. `demonstrations` are the training demonstrations' tables
// in manifest order (needed by weight_rmse and path_rmse; may be empty when no check needs them).
// `learned_weights(phase)` gives the model's per-skill weights (weight_rmse evaluates the model at
// the demonstration's phases).
std::vector<CheckOutcome>
evaluate_checks(const Manifest                     &manifest,
                const RunRecord                    &run,
                const std::vector<CsvTable>        &demonstrations,
                const std::vector<Eigen::MatrixXd> &learned_weights_at_demo);

} // namespace segue::task
