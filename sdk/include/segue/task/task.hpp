// A task made ready to train or run: manifest read, plugins discovered, skills created with their
// configs, the blend problem composed from the bindings, the robot and its task map built.
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/host/plugin_registry.hpp"
#include "segue/host/skill_instance.hpp"
#include "segue/robot/model.hpp"
#include "segue/robot/task_map.hpp"
#include "segue/task/manifest.hpp"

#include <memory>
#include <string>
#include <vector>

namespace segue::task {

struct Task {
   Manifest                                          manifest;
   std::unique_ptr<host::PluginRegistry>             registry;
   std::vector<std::unique_ptr<host::SkillInstance>> skills; // manifest order
   BlendLayout                                       layout;
   std::shared_ptr<const robot::RobotModel>          robot;
   std::vector<robot::QuantityBinding>               bindings; // per quantity, manifest order
};

// Throws InputError (bad manifest, unknown plugin id, rejected config, binding mismatch: exit 2) or
// PluginFailure (a plugin misbehaved while being created: exit 3). `plugin_paths` are searched
// before SEGUE_PLUGIN_PATH; `variables` set the manifest's /variables (load_manifest), read from
// `variables_file` (named in errors about their values).
Task load_task(const std::string              &manifest_path,
               const std::vector<std::string> &plugin_paths = {},
               const Variables                &variables = {},
               const std::string              &variables_file = {});

// One skill of the manifest created with its config; errors as load_task's.
std::unique_ptr<host::SkillInstance>
create_skill(host::PluginRegistry &registry, const Manifest &m, const SkillEntry &entry);

// Geometry of an ABI channel as the SDK's enum.
Geometry to_geometry(segue_geometry_t geometry);

} // namespace segue::task
