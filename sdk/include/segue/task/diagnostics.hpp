// What `segue train` tells a user about a model it just trained: does it reproduce the
// demonstrations, is it as good as the per-phase fit, does every skill with weight earn it
// (docs/learning.md, "Diagnostics"). Not real-time: runs the task once per demonstration.
#pragma once

#include "segue/task/dataset.hpp"
#include "segue/task/task.hpp"
#include "segue/weights/weight_model.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace segue::task {

struct Diagnostics {
   // The task run with the model in each demonstration's set-up, compared step by step with it.
   struct Replay {
      int         demonstration = 0;
      std::string quantity;
      double      rmse = 0.0;     // in the quantity's unit (geodesic angle for orientations)
      double      extent = 0.0;   // euclidean: the demonstration's bounding-box diagonal; else 0
      double      relative = 0.0; // rmse / extent (euclidean), else rmse
      bool        drifts = false; // relative > replay_tolerance (or, for orientations, > 0.1 rad)
      int         steps = 0;      // of the replay compared with the demonstration's rows
      // The steps where the model drives the quantity (its skills' total weight ≥ the executor's
      // quantity_weight_floor, and for the executor's settling time after it was below): the RMSE
      // is over these only (docs/learning.md, "Diagnostics").
      int compared_steps = 0;
   };
   // The solution loss on the skill weights (W's diagonal), with and without one skill.
   struct SkillUse {
      std::string skill;
      double      max_weight = 0.0;    // over the demonstrated phases
      double      loss_without = 0.0;  // that skill's weight removed, its group renormalised
      bool        idle_weight = false; // carries weight without lowering the residual
   };
   std::vector<Replay>      replays;
   std::vector<SkillUse>    skills;
   double                   loss = 0.0;             // solution loss of the model's skill weights
   double                   phase_table_loss = 0.0; // the same for the per-phase fit
   bool                     far_from_phase_fit = false;
   std::vector<std::string> warnings; // one line each, for stderr and --json

   nlohmann::ordered_json to_json() const;
};

inline constexpr double replay_tolerance = 0.02; // of the demonstration's extent

// Throws what load_task / run_task throw (a set-up's skills, the executor).
Diagnostics diagnose(Task &task, const Dataset &data, const weights::WeightModel &model);

// What `segue train` (and segue.Task.train in Python) reports once the model is trained:
// diagnose(), where a diagnosis that cannot be made (a skill failing in a replay) is a warning
// ("no diagnosis of the model: ..."), not a failed training.
Diagnostics diagnose_trained(Task &task, const Dataset &data, const weights::WeightModel &model);

} // namespace segue::task
