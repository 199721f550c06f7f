// The task manifest (JSON): robot, quantities, skills and their bindings, weight model, training,
// execution and task checks. Reference: docs/manifest.md. Every error names the file and JSON
// pointer.
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/full_weights.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace segue::task {

struct QuantityEntry {
   QuantitySpec   spec;
   nlohmann::json robot; // how the robot realises it: {"position": frame}, {"orientation": frame},
                         // {"joints": [...]}
   std::string pointer;  // e.g. /quantities/wrist.position
};

struct SkillEntry {
   std::string    name;
   std::string    plugin; // skill id, e.g. "segue.ds_mlp"
   nlohmann::json config; // with *_file strings resolved against the manifest folder
   std::map<std::string, std::string> bind; // channel name → quantity name
   int                                group = -1;
   std::string                        pointer; // /skills/N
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
   train::Loss       loss = train::Loss::paper;
   int               epochs = 2000;
   int               full_epochs = 2000; // second stage for full W
   int               batch = 100;
   double            learning_rate = 0.01;
   train::Decay      schedule = train::Decay::cosine;
   std::uint64_t     seed = 0;
   train::SolverPath solver = train::SolverPath::automatic;
   int restarts = 1;       // initialisations of the diagonal model tried; the best one is trained
   int restart_epochs = 0; // epochs each is tried for (0: a tenth of epochs, at least 1)
};

struct ExecutionEntry {
   int                      steps = 400;
   int                      extra_steps = 0; // steps run on at s = 1
   double                   dt = 0.01;
   double                   gain = 0.05;
   double                   damping = 1e-6;
   double                   skill_time_budget_us = 0.0; // 0: no budget
   bool                     exclude_faulty_skills = true;
   std::vector<std::string> manual_order; // /execution/manual/order (skill names); empty: skills
   double                   manual_speed_fraction = 0.01; // /execution/manual/speed_fraction
   int                      manual_min_steps = 5;         // /execution/manual/min_steps
   std::vector<double>      q0;
};

struct CheckEntry {
   std::string name;
   std::string type; // min_distance | final_distance | grasp_window | final_within | weight_rmse |
                     // path_rmse | tilt_duration | mean_squared_jerk | velocity_dips | transitions
   std::string pointer;
   std::string quantity;
   std::vector<double>
       point; // min/final distance: the point; grasp_window/final_within: the target
   std::optional<double> max;             // bound; none: reported only
   std::optional<double> min;             // lower bound (value >= min passes); none: no lower bound
   bool                  degrees = false; // final_distance on a unit geometry reported in degrees
   double                tolerance = 0.1; // grasp_window, final_within
   std::string           near_quantity;   // grasp_window: closest approach of this quantity ...
   std::vector<double>   near_point;      // ... to this point
   int                   window = 10;     // grasp_window: ± steps around the closest approach
   std::string           side = "around"; // grasp_window: around | before | after | within
   double      near_radius = 0.0; // grasp_window: > 0: arrivals within this distance of the point
   std::string near_when = "closest"; // grasp_window: closest | first | last (arrival)
   std::vector<double> axis;          // tilt_duration: the frame's axis (in its own coordinates)
   std::vector<double> reference; // tilt_duration: the world direction the tilt is measured from
   double threshold = 0.0;        // tilt_duration: [deg]; velocity_dips: fraction of the peak speed
   std::vector<std::string> skills;   // transitions: skills in their order of activation
   std::vector<double>      expected; // transitions: the phases of the expected hand-overs
   int at_step = -1;                  // final_distance, final_within: this step instead of the last
   int demonstration = 0;             // weight_rmse, path_rmse: index into training demonstrations
   std::map<std::string, std::string> weight_columns; // weight_rmse: skill name → teacher column
};

struct Manifest {
   std::string    file;      // as given
   Variables      variables; // every declared variable with the value this manifest was read with
   std::string    folder;    // absolute folder of the manifest: relative paths are resolved here
   std::string    name;
   nlohmann::json robot;      // the robot description (inline, or loaded from a file)
   std::string    robot_file; // file the robot came from (the manifest itself when inline)
   std::vector<QuantityEntry>   quantities;
   std::vector<SkillEntry>      skills;
   WeightsEntry                 weights;
   std::optional<TrainingEntry> training;
   ExecutionEntry               execution;
   std::vector<CheckEntry>      checks;

   std::vector<QuantitySpec> quantity_specs() const;
   // Index of the skill with this name in `skills` (and in the task's layout), −1 when absent.
   int skill_index(const std::string &name) const noexcept;
};

// Reads and checks a manifest's structure (types, unknown keys, cross-references between its own
// parts: bindings name declared quantities, checks name real quantities and skills).
// Plugin-dependent checks (channels exist, geometry and dimension match) happen when the task is
// composed. `overrides` replace the values of declared variables (an undeclared name is an
// error). Throws InputError.
Manifest load_manifest(const std::string &path, const Variables &overrides = {});

// Reads a variables file: one JSON object, variable name → value. Throws InputError.
Variables read_variables_file(const std::string &path);

} // namespace segue::task
