// A task made ready to train or run: manifest read, plugins discovered, skills created with their
// configs, the blend problem composed from the bindings, the robot and its task map built.
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/host/plugin_registry.hpp"
#include "segue/host/skill_instance.hpp"
#include "segue/robot/model.hpp"
#include "segue/robot/task_map.hpp"
#include "segue/task/manifest.hpp"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace segue::task {

// A skill made in this process instead of by a plugin library (the Python package's segue.Skill,
// docs/python.md): it creates the instance from the skill entry's config, throwing
// host::ConfigError for a config it rejects (an InputError at /skills/N/config) or
// host::PluginError (a PluginFailure).
using InProcessSkill =
    std::function<std::unique_ptr<host::SkillInstance>(const nlohmann::json &config)>;

// How a task is loaded besides its manifest.
struct TaskOptions {
   std::vector<std::string> plugin_paths; // searched before SEGUE_PLUGIN_PATH
   Variables                variables;    // values of the manifest's /variables
   std::string variables_file; // the file `variables` were read from, named in errors (or empty)
   // By skill id: a manifest skill whose "plugin" is one of these ids is made by it, not by a
   // plugin (an id here hides a plugin's).
   std::map<std::string, InProcessSkill> in_process_skills;
};

struct Task {
   Manifest                                          manifest;
   std::unique_ptr<host::PluginRegistry>             registry;
   std::vector<std::unique_ptr<host::SkillInstance>> skills; // manifest order
   BlendLayout                                       layout;
   std::shared_ptr<const robot::RobotModel>          robot;
   std::vector<robot::QuantityBinding>               bindings; // per quantity, manifest order
   TaskOptions options; // what it was loaded with (a demonstration's own set-up is loaded so too)
};

// Throws InputError (bad manifest, unknown plugin id, rejected config, binding mismatch: exit 2) or
// PluginFailure (a plugin misbehaved while being created: exit 3). `plugin_paths` are searched
// before SEGUE_PLUGIN_PATH; `variables` set the manifest's /variables (load_manifest), read from
// `variables_file` (named in errors about their values).
Task load_task(const std::string              &manifest_path,
               const std::vector<std::string> &plugin_paths = {},
               const Variables                &variables = {},
               const std::string              &variables_file = {});
Task load_task(const std::string &manifest_path, const TaskOptions &options);
// A manifest already read (parse_manifest, with_variables); options.variables are not used.
Task load_task(Manifest manifest, const TaskOptions &options);

// One skill of the manifest created with its config, by the task's in-process skills or its
// registry; errors as load_task's.
std::unique_ptr<host::SkillInstance>
create_skill(const Task &task, const Manifest &m, const SkillEntry &entry);

// How long one skill call (evaluate, reset) may take before the host gives up on it
// (docs/robustness.md): 100 control periods, within [0.5 s, 1.5 s] (a floor for a loaded machine, a
// ceiling so a hung call ends soon); at least twice execution.skill_time_budget_us when the
// manifest sets one (the executor excludes a skill that overruns that budget once the call
// returns). The `segue` CLI's watchdog ends the command after it; an isolated skill's process is
// stopped after half of it, so that the skill alone is excluded.
double skill_call_limit(const ExecutionEntry &execution);

// Geometry of an ABI channel as the SDK's enum.
Geometry to_geometry(segue_geometry_t geometry);

} // namespace segue::task
