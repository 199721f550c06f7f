// The task manifest (JSON): robot, quantities, skills and their bindings, weight model, training,
// execution and task checks. Reference: docs/manifest.md. Every error names the file and JSON
// pointer.
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/task/simulation.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/full_weights.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace segue::task {

struct QuantityEntry {
   QuantitySpec   spec;
   nlohmann::json robot; // how the robot realises it: {"position": frame}, {"orientation": frame},
                         // {"joints": [...]}
   std::string pointer;  // e.g. /quantities/wrist.position
   // /quantities/<name>/bounds (Euclidean quantities only): per component, ±infinity where the
   // manifest has null; both empty when the quantity has no bounds. Enforced by the executor and,
   // unless /training/bounds is false, by the training problem.
   std::vector<double> lower, upper;
};

struct SkillEntry {
   std::string    name;
   std::string    plugin; // skill id, e.g. "segue.ds_mlp"
   nlohmann::json config; // with *_file strings resolved against the manifest folder
   std::map<std::string, std::string> bind; // channel name → quantity name
   int                                group = -1;
   bool isolated = false; // "isolation": "process": run in a child process (host/isolation.hpp)
   std::string pointer;   // /skills/N
};

struct WeightsEntry {
   weights::WeightType type = weights::WeightType::diagonal;
   std::vector<int>    hidden{20, 20};
   weights::Activation activation = weights::Activation::silu; // silu | tanh
   double              max_correlation = 0.9; // full W: v_max of eq. 9's contraction norm
   weights::Coupling   coupling = weights::Coupling::all; // full W
};

// Task variables (docs/manifest.md, "variables"): name → JSON value. A string "$name" anywhere in
// the manifest (outside /variables) stands for the variable's value.
using Variables = std::map<std::string, nlohmann::json>;

struct DemonstrationEntry {
   std::string                                     file; // absolute
   std::string                                     pointer;
   std::string                                     phase_column = "s";
   std::map<std::string, std::vector<std::string>> columns; // quantity → columns
   Variables variables; // the set-up this demonstration was made in: overrides of /variables
};

struct TrainingEntry {
   std::vector<DemonstrationEntry> demonstrations;
   double            gain = 0.05; // the demonstrator's fraction of the error removed per step
   train::Loss       loss = train::Loss::solution;
   int               epochs = 2000;
   int               full_epochs = 2000; // second stage for full W
   int               batch = 100;
   double            learning_rate = 0.01;
   train::Decay      schedule = train::Decay::cosine;
   std::uint64_t     seed = 0;
   train::SolverPath solver = train::SolverPath::automatic;
   int restarts = 1;       // initialisations of the diagonal model tried; the best one is trained
   int restart_epochs = 0; // epochs each is tried for (0: a tenth of epochs, at least 1)
   // /training/init: "phase_table" fits the diagonal model's skill weights to the per-phase fit
   // (train::imitate, init_epochs epochs) before training; "random": from the seeded init only.
   bool init_from_phase_table = true;
   int  init_epochs = 300;
   // /training/bounds: the quantities' bounds constrain the training problem (the blend QP with
   // inequalities); false trains as if there were none (they still hold at run time).
   bool bounds = true;
};

struct ExecutionEntry {
   int                      steps = 400;
   int                      extra_steps = 0; // steps run on at s = 1
   double                   dt = 0.01;
   double                   gain = 0.05;
   double                   damping = 1e-6;
   double                   quantity_weight_floor = 0.1; // exec::ExecutorOptions'
   double                   skill_time_budget_us = 0.0;  // 0: no budget
   bool                     exclude_faulty_skills = true;
   std::vector<std::string> manual_order; // /execution/manual/order (skill names); empty: skills
   double                   manual_speed_fraction = 0.01; // /execution/manual/speed_fraction
   int                      manual_min_steps = 5;         // /execution/manual/min_steps
   std::vector<double>      q0;
};

class CheckType; // a check type's own parameters and evaluation (segue/task/checks.hpp)

// One task check (docs/manifest.md, "checks"): the fields every type has; the rest is its type's,
// parsed and evaluated by the type's unit (sdk/src/task/checks/<type>.cpp).
struct Check {
   std::string           name;
   std::string           type;    // a name of the table check_types()
   std::string           pointer; // /checks/N
   std::optional<double> max;     // bound (value <= max passes); none: reported only
   std::optional<double> min;     // lower bound (value >= min passes); none: no lower bound
   // The type's own parameters, parse and evaluation; never null in a Check made by parse_check()
   // (load_manifest's checks), which is how Checks are made.
   std::shared_ptr<const CheckType> parameters;
};

// Where a "$name" string of the manifest was replaced by a variable's value.
struct VariableUse {
   std::string pointer; // JSON pointer of the string, e.g. /skills/0/config/goal
   std::string name;
};

struct Manifest {
   std::string file;      // as given
   Variables   variables; // every declared variable with the value this manifest was read with
   Variables   declared_variables;          // every declared variable with its value in /variables
   std::vector<VariableUse> variable_uses;  // every substitution, in document order
   std::vector<std::string> overridden;     // the variables set by `overrides` (load_manifest)
   std::string              overrides_file; // the file they came from (--variables), or empty
   std::string    folder; // absolute folder of the manifest: relative paths are resolved here
   std::string    name;
   nlohmann::json robot;      // the robot description (inline, or loaded from a file)
   std::string    robot_file; // file the robot came from (the manifest itself when inline)
   std::vector<QuantityEntry>     quantities;
   std::vector<SkillEntry>        skills;
   WeightsEntry                   weights;
   std::optional<TrainingEntry>   training;
   ExecutionEntry                 execution;
   std::vector<Check>             checks;
   std::optional<SimulationEntry> simulation; // /simulation (segue/task/simulation.hpp)
   // The document as read, before the variables were substituted (with_variables re-reads it).
   std::shared_ptr<const nlohmann::json> source;

   std::vector<QuantitySpec> quantity_specs() const;
   // Index of the skill with this name in `skills` (and in the task's layout), −1 when absent.
   int skill_index(const std::string &name) const noexcept;
   // Index of the quantity with this name in `quantities` (and in a run's record), −1 when absent.
   int quantity_index(const std::string &name) const noexcept;
   // An error message "<file>: <pointer>: ..." about this manifest, with the variables file named
   // when the value at <pointer> (or below it) is a variable it set: "...; the value is variable
   // 'goal' of setups/new_0.json". Other messages are returned as they are.
   std::string with_variable_origin(const std::string &message) const;
};

// Reads and checks a manifest's structure (types, unknown keys, cross-references between its own
// parts: bindings name declared quantities, checks name real quantities and skills).
// Plugin-dependent checks (channels exist, geometry and dimension match) happen when the task is
// composed. `overrides` replace the values of declared variables (an undeclared name is an
// error). Throws InputError.
// `overrides_file` names the file the overrides were read from (--variables), for errors about
// their values (Manifest::with_variable_origin).
Manifest load_manifest(const std::string &path,
                       const Variables   &overrides = {},
                       const std::string &overrides_file = {});

// The same from a document already parsed (segue.Task.from_dict in Python): `file` is what errors
// name (and the manifest's default name), `folder` the folder relative paths are resolved in.
Manifest parse_manifest(nlohmann::json     document,
                        const std::string &file,
                        const std::string &folder,
                        const Variables   &overrides = {},
                        const std::string &overrides_file = {});

// `m` read again with other values of its variables (a demonstration's own set-up): from its
// source document, as it was read.
Manifest with_variables(const Manifest &m, const Variables &overrides);

// Reads a variables file: one JSON object, variable name → value. Throws InputError.
Variables read_variables_file(const std::string &path);

} // namespace segue::task
