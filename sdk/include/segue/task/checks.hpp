// Task checks: named success criteria evaluated on a run (docs/manifest.md, "checks"). Each check
// type is one unit of sdk/src/task/checks/ (its parameters, parser and evaluation), registered in
// one table, check_types().
#pragma once

#include "segue/task/csv_table.hpp"
#include "segue/task/json_reader.hpp"
#include "segue/task/manifest.hpp"

#include <Eigen/Core>

#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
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
   // Non-empty: the check does not apply to this run, and why (a path_rmse whose demonstration was
   // made in another set-up); it passes, its value is still reported.
   std::string skipped = {};
};

// What a check is evaluated on: the run, and (weight_rmse, path_rmse) the training demonstrations'
// tables in manifest order with the model's per-skill weights at their phases.
struct CheckInputs {
   const Manifest                     &manifest;
   const RunRecord                    &run;
   const std::vector<CsvTable>        &demonstrations;
   const std::vector<Eigen::MatrixXd> &learned_weights_at_demo;
};

// A point a check measures a quantity against (the report marks it on the quantity's plot).
struct CheckPoint {
   std::string         quantity;
   std::vector<double> point;
};

// Demonstration columns holding the teacher's weight of skills (the report draws them dashed).
struct TeacherWeights {
   int                                demonstration = 0; // index into /training/demonstrations
   std::map<std::string, std::string> columns;           // skill name → column
};

// One check type: its parsed parameters and what it does with them.
class CheckType {
 public:
   virtual ~CheckType() = default;

   // The check's value on a run of at least one step, into out.value (NaN: the run never got
   // there). out.bound holds the check's max; a type with a bound of its own (a tolerance) sets it.
   virtual void evaluate(const CheckInputs &in, CheckOutcome &out) const = 0;

   // What the report shows of the check: the quantity it measures (empty: the skill weights), the
   // points it measures against, the teacher's weights it compares with.
   virtual std::string             quantity() const { return {}; }
   virtual std::vector<CheckPoint> points() const { return {}; }
   virtual const TeacherWeights   *teacher_weights() const { return nullptr; }
   // The training demonstration the run is compared with (−1: none). Such a check applies only
   // to a run in the demonstration's set-up (its variables); evaluate_checks() skips it elsewhere.
   virtual int compared_demonstration() const { return -1; }
};

// A row of the table: a check type's name and its parser, which reads the type's keys of /checks/N
// (unknown keys rejected) and checks what they name in the manifest (quantities, skills,
// demonstrations). Throws InputError.
struct CheckTypeEntry {
   std::string_view name;
   std::unique_ptr<CheckType> (*parse)(const JsonNode &node, const Manifest &manifest);
};

// Every check type, in the order the unknown-type error lists them
// (sdk/src/task/checks/registry.cpp).
std::span<const CheckTypeEntry> check_types();

// Reads /checks/N: the common fields (name, type, max, min), then its type's through the table.
// `manifest` holds everything read before /checks. Throws InputError.
Check parse_check(const JsonNode &node, const Manifest &manifest);

// Evaluates every check of the manifest. A check compared with a demonstration made in another
// set-up than the run's (the manifest's variables differ from the declared values overridden by
// the demonstration's variables) is skipped: it passes, CheckOutcome::skipped says why.
// `demonstrations` are the training demonstrations' tables in manifest order (needed by weight_rmse
// and path_rmse; may be empty when no check needs them). `learned_weights(phase)` gives the model's
// per-skill weights (weight_rmse evaluates the model at the demonstration's phases).
std::vector<CheckOutcome>
evaluate_checks(const Manifest                     &manifest,
                const RunRecord                    &run,
                const std::vector<CsvTable>        &demonstrations,
                const std::vector<Eigen::MatrixXd> &learned_weights_at_demo);

} // namespace segue::task
