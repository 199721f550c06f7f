// The task manifest (JSON): robot, quantities, skills and their bindings, weight model, training,
// execution and task checks. Reference: docs/manifest.md. Every error names the file and JSON
// pointer.
#pragma once

#include "segue/compose/blend_layout.hpp"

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
   std::string      type = "diagonal"; // diagonal | full | baseline (per-phase fit, no network)
   std::vector<int> hidden{20, 20};
   std::string      activation = "silu";
   double           max_correlation = 0.9; // full W: v_max of eq. 9's contraction norm
};

struct DemonstrationEntry {
   std::string                                     file; // absolute
   std::string                                     pointer;
   std::string                                     phase_column = "s";
   std::map<std::string, std::vector<std::string>> columns; // quantity → columns
};

struct TrainingEntry {
   std::vector<DemonstrationEntry> demonstrations;
   double        gain = 0.05;    // the demonstrator's fraction of the error removed per step
   std::string   loss = "paper"; // paper | reference
   int           epochs = 2000;
   int           full_epochs = 2000; // second stage for full W
   int           batch = 100;
   double        learning_rate = 0.01;
   std::string   schedule = "cosine";
   std::uint64_t seed = 0;
   std::string   solver = "auto"; // auto | closed_form | qp
};

struct ExecutionEntry {
   int                 steps = 400;
   int                 extra_steps = 0; // steps run on at s = 1
   double              dt = 0.01;
   double              gain = 0.05;
   double              damping = 1e-6;
   double              skill_time_budget_us = 0.0; // 0: no budget
   bool                exclude_faulty_skills = true;
   std::vector<double> q0;
};

struct CheckEntry {
   std::string name;
   std::string type; // min_distance | final_distance | grasp_window | final_within | weight_rmse |
                     // path_rmse
   std::string pointer;
   std::string quantity;
   std::vector<double>
       point; // min/final distance: the point; grasp_window/final_within: the target
   std::optional<double> max;             // bound; none: reported only
   bool                  degrees = false; // final_distance on a unit geometry reported in degrees
   double                tolerance = 0.1; // grasp_window, final_within
   std::string           near_quantity;   // grasp_window: closest approach of this quantity ...
   std::vector<double>   near_point;      // ... to this point
   int                   window = 10;     // grasp_window: ± steps around the closest approach
   int at_step = -1;      // final_distance, final_within: this step instead of the last
   int demonstration = 0; // weight_rmse, path_rmse: index into training demonstrations
   std::map<std::string, std::string> weight_columns; // weight_rmse: skill name → teacher column
};

struct Manifest {
   std::string    file;   // as given
   std::string    folder; // absolute folder of the manifest: relative paths are resolved here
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
};

// Reads and checks a manifest's structure (types, unknown keys, cross-references between its own
// parts: bindings name declared quantities, checks name real quantities and skills).
// Plugin-dependent checks (channels exist, geometry and dimension match) happen when the task is
// composed. Throws InputError.
Manifest load_manifest(const std::string &path);

} // namespace segue::task
