#include "segue/task/task.hpp"

#include "segue/files/files.hpp"
#include "segue/host/errors.hpp"
#include "segue/robot/description.hpp"
#include "segue/task/config_files.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

namespace segue::task {

Geometry to_geometry(segue_geometry_t geometry) {
   switch (geometry) {
   case SEGUE_GEOMETRY_UNIT_QUATERNION:
      return Geometry::unit_quaternion;
   case SEGUE_GEOMETRY_UNIT_VECTOR:
      return Geometry::unit_vector;
   default:
      return Geometry::euclidean;
   }
}

double skill_call_limit(const ExecutionEntry &execution) {
   const double by_period = std::clamp(100.0 * execution.dt, 0.5, 1.5);
   return std::max(by_period, 2e-6 * execution.skill_time_budget_us);
}

std::unique_ptr<host::SkillInstance>
create_skill(const Task &task, const Manifest &m, const SkillEntry &entry) {
   // A plugin reads its "_file" values itself: /dev/zero or a FIFO there would make it read
   // without end or block, so the host checks them first, as it checks its own inputs.
   for_each_file_value(entry.config, [&](const nlohmann::json &path) {
      try {
         files::check_input(path.get<std::string>(), "a file");
      } catch (const files::FileError &e) {
         throw InputError(fmt::format("{}: {}/config: {}", m.file, entry.pointer, e.what()));
      }
   });
   try {
      const auto &in_process = task.options.in_process_skills;
      if (auto it = in_process.find(entry.plugin); it != in_process.end()) {
         if (entry.isolated)
            throw InputError(fmt::format("{}: {}/isolation: '{}' is made in this process, not by a "
                                         "plugin library, and cannot run in a process of its own",
                                         m.file, entry.pointer, entry.plugin));
         return it->second(entry.config);
      }
      if (entry.isolated) {
         host::IsolationOptions isolation;
         isolation.call_timeout_seconds = 0.5 * skill_call_limit(m.execution);
         return task.registry->create_isolated(entry.plugin, entry.config.dump(), isolation);
      }
      return task.registry->create(entry.plugin, entry.config.dump());
   } catch (const host::SkillNotFoundError &e) {
      throw InputError(fmt::format("{}: {}/plugin: {}", m.file, entry.pointer, e.what()));
   } catch (const host::ConfigError &e) {
      throw InputError(fmt::format("{}: {}/config: {}", m.file, entry.pointer, e.what()));
   } catch (const host::Error &e) {
      throw PluginFailure(
          fmt::format("{}: {}: plugin '{}': {}", m.file, entry.pointer, entry.plugin, e.what()));
   }
}

namespace {

// The robot, the skills and their layout of `task`, whose manifest is read.
void build(Task &task) {
   const Manifest &m = task.manifest;

   try {
      // A URDF "file" inside the robot description is relative to the file that holds it.
      task.robot = robot::parse_robot(m.robot, m.robot_file == m.file ? "/robot" : "",
                                      std::filesystem::path(m.robot_file).parent_path().string());
   } catch (const std::exception &e) {
      throw InputError(fmt::format("{}: {}", m.robot_file, e.what()));
   }
   std::vector<robot::TaskQuantity> task_quantities;
   for (const auto &q : m.quantities) {
      try {
         task_quantities.push_back({q.spec.name, q.spec.geometry, q.spec.dim,
                                    robot::parse_binding(q.robot, q.pointer + "/robot")});
      } catch (const std::exception &e) {
         throw InputError(fmt::format("{}: {}", m.file, e.what()));
      }
   }
   for (const auto &q : task_quantities)
      task.bindings.push_back(q.binding);
   try {
      const robot::TaskMap check(task.robot,
                                 std::move(task_quantities)); // frames, joints, geometries
   } catch (const std::exception &e) {
      throw InputError(fmt::format("{}: /quantities: {}", m.file, e.what()));
   }
   if (int(m.execution.q0.size()) != task.robot->dof())
      throw InputError(fmt::format("{}: /execution/q0: {} values, the robot has {} joints", m.file,
                                   m.execution.q0.size(), task.robot->dof()));

   task.registry = std::make_unique<host::PluginRegistry>(
       host::PluginRegistry::discover(task.options.plugin_paths));
   std::vector<SkillSpec> specs;
   for (const auto &entry : m.skills) {
      task.skills.push_back(create_skill(task, m, entry));
      const auto              &info = task.skills.back()->info();
      SkillSpec                spec{entry.name, {}, entry.group};
      std::vector<std::string> channel_names;
      for (const auto &c : info.channels)
         channel_names.push_back(c.name);
      for (const auto &[channel, quantity] : entry.bind) {
         if (info.channel(channel))
            continue;
         const std::string hint = closest_match(channel, channel_names);
         throw InputError(
             fmt::format("{}: {}/bind/{}: skill '{}' has no channel '{}' (its channels: {}){}",
                         m.file, entry.pointer, pointer_token(channel), entry.plugin, channel,
                         fmt::join(channel_names, ", "),
                         hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)));
      }
      for (const auto &c : info.channels) {
         auto bound = entry.bind.find(c.name);
         if (bound == entry.bind.end())
            throw InputError(
                fmt::format("{}: {}/bind: channel '{}' of skill '{}' is not bound to a quantity",
                            m.file, entry.pointer, c.name, entry.plugin));
         const auto &q =
             *std::find_if(m.quantities.begin(), m.quantities.end(),
                           [&](const QuantityEntry &e) { return e.spec.name == bound->second; });
         const Geometry g = to_geometry(c.geometry);
         if (g != q.spec.geometry || c.dim != q.spec.dim)
            throw InputError(fmt::format("{}: {}/bind/{}: channel '{}' is {} of dimension {}, "
                                         "quantity '{}' is {} of dimension {}",
                                         m.file, entry.pointer, pointer_token(c.name), c.name,
                                         to_string(g), c.dim, q.spec.name,
                                         to_string(q.spec.geometry), q.spec.dim));
         spec.channels.push_back({c.name, g, c.dim,
                                  c.level == SEGUE_LEVEL_VELOCITY ? Level::velocity : Level::target,
                                  bound->second});
      }
      specs.push_back(std::move(spec));
   }
   try {
      task.layout = compose(m.quantity_specs(), specs);
   } catch (const CompositionError &e) {
      throw InputError(fmt::format("{}: /skills: {}", m.file, e.what()));
   }
}

} // namespace

Task load_task(const std::string              &manifest_path,
               const std::vector<std::string> &plugin_paths,
               const Variables                &variables,
               const std::string              &variables_file) {
   TaskOptions options;
   options.plugin_paths = plugin_paths;
   options.variables = variables;
   options.variables_file = variables_file;
   return load_task(manifest_path, options);
}

Task load_task(const std::string &manifest_path, const TaskOptions &options) {
   return load_task(load_manifest(manifest_path, options.variables, options.variables_file),
                    options);
}

Task load_task(Manifest manifest, const TaskOptions &options) {
   Task task;
   task.manifest = std::move(manifest);
   task.options = options;
   try {
      build(task);
   } catch (const InputError &e) { // a skill config rejecting a value set by --variables
      throw InputError(task.manifest.with_variable_origin(e.what()));
   }
   return task;
}

} // namespace segue::task
