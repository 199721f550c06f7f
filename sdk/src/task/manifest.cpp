#include "segue/task/manifest.hpp"

#include "manifest_refs.hpp"
#include "segue/robot/description.hpp"
#include "segue/robot/task_map.hpp"
#include "segue/task/checks.hpp"
#include "segue/task/config_files.hpp"
#include "segue/task/json_reader.hpp"
#include "segue/weights/full_weights.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <utility>

namespace segue::task {
namespace fs = std::filesystem;
namespace {

std::string resolve(const std::string &folder, const std::string &path) {
   if (path.empty() || fs::path(path).is_absolute())
      return path;
   return (fs::path(folder) / path).lexically_normal().string();
}

// Plugin configs are opaque to the host, except for their "_file" keys (config_files.hpp):
// resolved here so plugins only ever see absolute paths.
void resolve_file_keys(nlohmann::json &config, const std::string &folder) {
   for_each_file_value(
       config, [&](nlohmann::json &path) { path = resolve(folder, path.get<std::string>()); });
}

// The value of the optional string `key` of `node` read by `from_string` (the owning library's
// parser, nullopt for an unknown name); `fallback` when absent. Unknown: `expected` at the key.
template <class Parser, class T>
T parsed(
    const JsonNode &node, const char *key, Parser from_string, T fallback, const char *expected) {
   const auto value = node.find(key);
   if (!value)
      return fallback;
   const auto result = from_string(value->as_string());
   if (!result)
      value->fail(expected);
   return *result;
}

// A manifest offers the MLP's smooth activations only: its layers have no slope to set.
std::optional<weights::Activation> manifest_activation(std::string_view name) {
   try {
      const auto activation = weights::activation_from_string(name);
      if (activation == weights::Activation::silu || activation == weights::Activation::tanh)
         return activation;
   } catch (const std::invalid_argument &) { // the manifest's message lists what it offers
   }
   return std::nullopt;
}

std::vector<std::string> names_of(const Variables &variables) {
   std::vector<std::string> names;
   for (const auto &[name, value] : variables)
      names.push_back(name);
   return names;
}

// The name part of "$name"; "$$..." is the literal string "$...", not a variable.
bool is_reference(const nlohmann::json &value) {
   if (!value.is_string())
      return false;
   const auto &text = value.get_ref<const std::string &>();
   return text.size() > 1 && text[0] == '$' && text[1] != '$';
}

// Replaces every "$name" string below `value` by the variable's value, and "$$x" by "$x". The
// variables' own definitions (/variables, /training/demonstrations/N/variables) are left alone.
void substitute(nlohmann::json           &value,
                const Variables          &variables,
                const std::string        &file,
                const std::string        &pointer,
                std::vector<VariableUse> &uses) {
   if (is_reference(value)) {
      const std::string name = value.get<std::string>().substr(1);
      uses.push_back({pointer, name});
      const auto found = variables.find(name);
      if (found == variables.end()) {
         const std::string hint = closest_match(name, names_of(variables));
         JsonNode(value, file, pointer)
             .fail(
                 variables.empty()
                     ? fmt::format("'${}' names a variable, but the manifest declares no "
                                   "/variables",
                                   name)
                     : fmt::format("unknown variable '{}' (declared in /variables: {}){}", name,
                                   fmt::join(names_of(variables), ", "),
                                   hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)));
      }
      value = found->second;
   } else if (value.is_string()) {
      const auto &text = value.get_ref<const std::string &>();
      if (text.starts_with("$$"))
         value = text.substr(1);
   } else if (value.is_object()) {
      for (auto it = value.begin(); it != value.end(); ++it) {
         const std::string child = pointer + "/" + pointer_token(it.key());
         const bool        definition =
             child == "/variables" ||
             (it.key() == "variables" && pointer.starts_with("/training/demonstrations/"));
         if (!definition)
            substitute(*it, variables, file, child, uses);
      }
   } else if (value.is_array()) {
      for (std::size_t i = 0; i < value.size(); ++i)
         substitute(value[i], variables, file, pointer + "/" + std::to_string(i), uses);
   }
}

// Values for declared variables: every name must be one of `declared`.
Variables checked_overrides(const JsonNode &node, const Variables &declared) {
   node.expect_object();
   Variables values;
   for (auto it = node.value().begin(); it != node.value().end(); ++it) {
      if (!declared.contains(it.key())) {
         const std::string hint = closest_match(it.key(), names_of(declared));
         node.find(it.key())->fail(
             declared.empty()
                 ? fmt::format("'{}' is not a variable: the manifest declares no /variables",
                               it.key())
                 : fmt::format("'{}' is not declared in /variables ({}){}", it.key(),
                               fmt::join(names_of(declared), ", "),
                               hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)));
      }
      values[it.key()] = it.value();
   }
   return values;
}

} // namespace

const QuantityEntry *find_quantity(const std::vector<QuantityEntry> &quantities,
                                   const std::string                &name) {
   for (const auto &q : quantities)
      if (q.spec.name == name)
         return &q;
   return nullptr;
}

namespace {

std::vector<std::string> quantity_names(const std::vector<QuantityEntry> &quantities) {
   std::vector<std::string> names;
   for (const auto &q : quantities)
      names.push_back(q.spec.name);
   return names;
}

} // namespace

void expect_quantity(const JsonNode &node, const std::vector<QuantityEntry> &quantities) {
   const std::string name = node.as_string();
   if (find_quantity(quantities, name))
      return;
   const std::string hint = closest_match(name, quantity_names(quantities));
   node.fail(hint.empty()
                 ? fmt::format("quantity '{}' is not declared in /quantities", name)
                 : fmt::format("quantity '{}' is not declared in /quantities (did you mean '{}'?)",
                               name, hint));
}

namespace {

// /quantities/<name>/bounds: {"lower": [...], "upper": [...]}, one number or null per component.
void parse_bounds(const JsonNode &node, QuantityEntry &q) {
   node.expect_object();
   node.allow_only({"lower", "upper"});
   if (q.spec.geometry != Geometry::euclidean)
      node.fail(fmt::format("bounds are per component of a euclidean quantity; this one is {}",
                            to_string(q.spec.geometry)));
   if (node.size() == 0)
      node.fail("expected \"lower\" and/or \"upper\"");
   constexpr double infinity = std::numeric_limits<double>::infinity();
   q.lower.assign(std::size_t(q.spec.dim), -infinity);
   q.upper.assign(std::size_t(q.spec.dim), infinity);
   for (const auto &[key, into] : {std::pair{"lower", &q.lower}, std::pair{"upper", &q.upper}}) {
      const auto side = node.find(key);
      if (!side)
         continue;
      side->expect_array();
      if (int(side->size()) != q.spec.dim)
         side->fail(fmt::format("expected {} entries (one per component, null: no bound), found {}",
                                q.spec.dim, side->size()));
      for (std::size_t i = 0; i < side->size(); ++i) {
         const auto entry = (*side)[i];
         if (entry.value().is_null())
            continue;
         if (!entry.value().is_number() || !std::isfinite(entry.value().get<double>()))
            entry.fail("expected a finite number or null (no bound)");
         (*into)[i] = entry.value().get<double>();
      }
   }
   for (std::size_t i = 0; i < q.lower.size(); ++i)
      if (q.lower[i] > q.upper[i])
         node.fail(fmt::format("component {}: lower bound {} is above upper bound {}", i,
                               q.lower[i], q.upper[i]));
}

QuantityEntry parse_quantity(const JsonNode &node, const std::string &name) {
   node.allow_only({"geometry", "dim", "robot", "bounds"});
   QuantityEntry q;
   q.spec.name = name;
   q.pointer = node.pointer();
   const auto geometry_node = node.at("geometry");
   const auto geometry = geometry_from_string(geometry_node.as_string());
   if (!geometry)
      geometry_node.fail("expected one of euclidean, unit_quaternion, unit_vector");
   q.spec.geometry = *geometry;
   const auto dim = node.at("dim");
   q.spec.dim = dim.as_int();
   if (!valid_dimension(q.spec.geometry, q.spec.dim))
      dim.fail(
          fmt::format("dimension {} is not valid for {}", q.spec.dim, to_string(q.spec.geometry)));
   auto robot = node.at("robot");
   robot.expect_object();
   robot.allow_only({"position", "orientation", "joints"});
   if (robot.size() != 1)
      robot.fail("expected exactly one of position, orientation, joints");
   if (robot.has("joints")) {
      const auto joints = robot.at("joints").as_strings();
      if (int(joints.size()) != q.spec.dim || q.spec.geometry != Geometry::euclidean)
         robot.at("joints").fail(fmt::format(
             "a joints quantity is euclidean with one dimension per joint ({} joints, dim {})",
             joints.size(), q.spec.dim));
   } else {
      robot.at(robot.has("position") ? "position" : "orientation").as_string();
   }
   q.robot = robot.value();
   if (const auto bounds = node.find("bounds"))
      parse_bounds(*bounds, q);
   return q;
}

SkillEntry parse_skill(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "plugin", "config", "config_file", "bind", "group", "isolation"});
   SkillEntry s;
   s.pointer = node.pointer();
   s.name = node.get_string("name");
   if (s.name.empty())
      node.at("name").fail("a skill name must not be empty");
   s.plugin = node.get_string("plugin");
   s.config = nlohmann::json::object();
   // config_file: a JSON object (what `segue fit` writes), its *_file keys relative to itself; the
   // keys of an inline config replace the file's.
   if (auto file = node.find("config_file")) {
      const std::string path = resolve(m.folder, file->as_string());
      try {
         s.config = read_json_file(path);
         JsonNode(s.config, path).expect_object();
      } catch (const InputError &e) { // "FILE: what": say which manifest entry named the file
         file->fail(e.what());
      }
      resolve_file_keys(s.config, fs::path(path).parent_path().string());
   }
   if (auto config = node.find("config")) {
      config->expect_object();
      nlohmann::json inline_config = config->value();
      resolve_file_keys(inline_config, m.folder);
      for (auto it = inline_config.begin(); it != inline_config.end(); ++it)
         s.config[it.key()] = it.value();
   }
   auto bind = node.at("bind");
   bind.expect_object();
   if (bind.size() == 0)
      bind.fail("a skill binds at least one channel to a quantity");
   for (auto it = bind.value().begin(); it != bind.value().end(); ++it) {
      const auto channel = *bind.find(it.key());
      expect_quantity(channel, m.quantities);
      s.bind[it.key()] = channel.as_string();
   }
   s.group = node.get_int("group", -1);
   if (auto isolation = node.find("isolation")) {
      const std::string mode = isolation->as_string();
      if (mode != "none" && mode != "process")
         isolation->fail("expected 'none' (in the host's process) or 'process' (a child process of "
                         "its own)");
      s.isolated = mode == "process";
   }
   return s;
}

WeightsEntry parse_weights(const JsonNode &node) {
   node.allow_only({"type", "hidden", "activation", "max_correlation", "coupling"});
   WeightsEntry w;
   w.type = parsed(node, "type", weights::weight_type_from_string, w.type,
                   "expected 'diagonal', 'full' or 'phase_table'");
   if (auto hidden = node.find("hidden")) {
      w.hidden.clear();
      for (double h : hidden->as_numbers()) {
         if (h < 1 || h > 1e9 || h != double(int(h))) // int(h) of 1e300 is undefined
            hidden->fail("expected positive integer layer widths");
         w.hidden.push_back(int(h));
      }
   }
   w.activation =
       parsed(node, "activation", manifest_activation, w.activation, "expected 'silu' or 'tanh'");
   w.max_correlation = node.get_number("max_correlation", w.max_correlation);
   if (w.max_correlation <= 0.0 || w.max_correlation >= 1.0)
      node.at("max_correlation").fail("expected a number in (0, 1)");
   w.coupling = parsed(node, "coupling", weights::coupling_from_string, w.coupling,
                       "expected 'all' or 'groups'");
   return w;
}

DemonstrationEntry
parse_demonstration(const JsonNode &node, const Manifest &m, const JsonNode *shared_columns) {
   DemonstrationEntry d;
   d.pointer = node.pointer();
   std::optional<JsonNode> columns;
   if (node.value().is_string()) {
      d.file = resolve(m.folder, node.as_string());
   } else {
      node.allow_only({"file", "phase_column", "columns", "variables"});
      d.file = resolve(m.folder, node.get_string("file"));
      columns = node.find("columns");
      d.phase_column = node.get_string("phase_column", std::string("s"));
      if (auto variables = node.find("variables")) {
         if (variables->value().is_string()) { // a variables file, like segue run --variables
            const std::string    path = resolve(m.folder, variables->as_string());
            const nlohmann::json document = read_json_file(path);
            d.variables = checked_overrides(JsonNode(document, path), m.variables);
         } else {
            d.variables = checked_overrides(*variables, m.variables);
         }
      }
   }
   if (!columns && shared_columns)
      columns = *shared_columns;
   if (!columns)
      node.fail("no column mapping: give /training/columns or a per-demonstration 'columns'");
   columns->expect_object();
   for (const auto &q : m.quantities) {
      auto entry = columns->find(q.spec.name);
      if (!entry)
         columns->fail(fmt::format("no columns for quantity '{}'", q.spec.name));
      auto names = entry->as_strings();
      if (int(names.size()) != q.spec.dim)
         entry->fail(fmt::format("quantity '{}' has dimension {}, {} columns given", q.spec.name,
                                 q.spec.dim, names.size()));
      d.columns[q.spec.name] = std::move(names);
   }
   for (auto it = columns->value().begin(); it != columns->value().end(); ++it)
      if (it.key() != "phase" && !find_quantity(m.quantities, it.key()))
         columns->find(it.key())->fail(
             fmt::format("'{}' is not a declared quantity (nor 'phase')", it.key()));
   if (columns->has("phase"))
      d.phase_column = columns->get_string("phase");
   return d;
}

TrainingEntry parse_training(const JsonNode &node, const Manifest &m) {
   node.allow_only({"demonstrations", "columns", "gain", "loss", "epochs", "full_epochs", "batch",
                    "learning_rate", "schedule", "seed", "solver", "restarts", "restart_epochs",
                    "init", "init_epochs", "bounds"});
   TrainingEntry t;
   const auto    shared = node.find("columns");
   auto          demos = node.at("demonstrations");
   demos.expect_array();
   if (demos.size() == 0)
      demos.fail("at least one demonstration is needed");
   for (std::size_t i = 0; i < demos.size(); ++i)
      t.demonstrations.push_back(parse_demonstration(demos[i], m, shared ? &*shared : nullptr));
   t.gain = node.get_number("gain", t.gain);
   if (t.gain <= 0.0)
      node.at("gain").fail("the gain must be positive");
   t.loss = parsed(node, "loss", train::loss_from_string, t.loss,
                   "expected 'solution', 'paper' or 'reference'");
   t.epochs = node.get_int("epochs", t.epochs);
   if (t.epochs < 0)
      node.at("epochs").fail("expected a non-negative integer");
   t.full_epochs = node.get_int("full_epochs", t.full_epochs);
   if (t.full_epochs < 0)
      node.at("full_epochs").fail("expected a non-negative integer");
   t.batch = node.get_int("batch", t.batch);
   if (t.batch < 1)
      node.at("batch").fail("expected a positive integer");
   t.learning_rate = node.get_number("learning_rate", t.learning_rate);
   if (t.learning_rate <= 0.0)
      node.at("learning_rate").fail("expected a positive number");
   t.schedule = parsed(node, "schedule", train::decay_from_string, t.schedule,
                       "expected 'constant', 'cosine' or 'step'");
   if (auto seed = node.find("seed")) {
      if (!seed->value().is_number_unsigned())
         seed->fail("expected a non-negative integer");
      t.seed = seed->value().get<std::uint64_t>();
   }
   if (auto init = node.find("init")) {
      const std::string name = init->value().is_string() ? init->value().get<std::string>() : "";
      if (name != "phase_table" && name != "random")
         init->fail("expected 'phase_table' or 'random'");
      t.init_from_phase_table = name == "phase_table";
   }
   t.init_epochs = node.get_int("init_epochs", t.init_epochs);
   if (t.init_epochs < 1)
      node.at("init_epochs").fail("expected a positive number of epochs");
   t.restarts = node.get_int("restarts", t.restarts);
   if (t.restarts < 1)
      node.at("restarts").fail("expected a positive number of initialisations");
   t.restart_epochs = node.get_int("restart_epochs", std::max(1, t.epochs / 10));
   if (t.restart_epochs < 1)
      node.at("restart_epochs").fail("expected a positive number of epochs");
   t.solver = parsed(node, "solver", train::solver_path_from_string, t.solver,
                     "expected 'auto', 'closed_form' or 'qp'");
   t.bounds = node.get_bool("bounds", t.bounds);
   const bool bounded = std::any_of(m.quantities.begin(), m.quantities.end(),
                                    [](const QuantityEntry &q) { return !q.lower.empty(); });
   if (bounded && t.bounds && t.solver == train::SolverPath::closed_form)
      node.at("solver").fail("the quantities' bounds make the blend a QP with no closed form; "
                             "use 'auto' or 'qp' (or \"bounds\": false)");
   return t;
}

ExecutionEntry parse_execution(const JsonNode &node, const Manifest &m) {
   node.allow_only({"steps", "extra_steps", "dt", "gain", "damping", "quantity_weight_floor", "q0",
                    "skill_time_budget_us", "exclude_faulty_skills", "manual"});
   ExecutionEntry e;
   e.steps = node.get_int("steps", e.steps);
   if (e.steps < 2)
      node.at("steps").fail("expected at least 2 steps");
   e.extra_steps = node.get_int("extra_steps", e.extra_steps);
   if (e.extra_steps < 0)
      node.at("extra_steps").fail("expected a non-negative integer");
   e.dt = node.get_number("dt", e.dt);
   if (!(e.dt > 0.0 && e.dt <= 1.0)) // NaN too; a period beyond 1 s is no control loop
      node.at("dt").fail("expected a control period in (0, 1] seconds");
   e.gain = node.get_number("gain", e.gain);
   if (e.gain <= 0.0 || e.gain > 1.0)
      node.at("gain").fail("expected a number in (0, 1]");
   e.damping = node.get_number("damping", e.damping);
   if (e.damping < 0.0)
      node.at("damping").fail("expected a non-negative number");
   e.quantity_weight_floor = node.get_number("quantity_weight_floor", e.quantity_weight_floor);
   if (e.quantity_weight_floor < 0.0 || e.quantity_weight_floor > 1.0)
      node.at("quantity_weight_floor").fail("expected a number in [0, 1] (0: no floor)");
   e.skill_time_budget_us = node.get_number("skill_time_budget_us", e.skill_time_budget_us);
   if (e.skill_time_budget_us < 0.0)
      node.at("skill_time_budget_us").fail("expected a non-negative number (0: no budget)");
   e.exclude_faulty_skills = node.get_bool("exclude_faulty_skills", e.exclude_faulty_skills);
   e.q0 = node.at("q0").as_numbers();
   if (auto manual = node.find("manual")) {
      manual->allow_only({"order", "speed_fraction", "min_steps"});
      if (auto order = manual->find("order")) {
         e.manual_order = order->as_strings();
         if (e.manual_order.empty())
            order->fail("expected at least one skill name");
         std::vector<std::string> names;
         for (const auto &s : m.skills)
            names.push_back(s.name);
         for (std::size_t i = 0; i < e.manual_order.size(); ++i)
            if (std::find(names.begin(), names.end(), e.manual_order[i]) == names.end()) {
               const std::string hint = closest_match(e.manual_order[i], names);
               (*order)[i].fail(
                   fmt::format("no skill named '{}'{}", e.manual_order[i],
                               hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint)));
            }
      }
      e.manual_speed_fraction = manual->get_number("speed_fraction", e.manual_speed_fraction);
      if (!(e.manual_speed_fraction > 0.0 && e.manual_speed_fraction < 1.0))
         manual->at("speed_fraction").fail("expected a fraction of the peak speed in (0, 1)");
      e.manual_min_steps = manual->get_int("min_steps", e.manual_min_steps);
      if (e.manual_min_steps < 1)
         manual->at("min_steps").fail("expected a positive number of steps");
   }
   return e;
}

} // namespace

int Manifest::skill_index(const std::string &name) const noexcept {
   for (std::size_t k = 0; k < skills.size(); ++k)
      if (skills[k].name == name)
         return int(k);
   return -1;
}

int Manifest::quantity_index(const std::string &name) const noexcept {
   const QuantityEntry *q = find_quantity(quantities, name);
   return q ? int(q - quantities.data()) : -1;
}

std::vector<QuantitySpec> Manifest::quantity_specs() const {
   std::vector<QuantitySpec> specs;
   for (const auto &q : quantities)
      specs.push_back(q.spec);
   return specs;
}

Variables read_variables_file(const std::string &path) {
   const nlohmann::json document = read_json_file(path);
   const JsonNode       root(document, path);
   root.expect_object();
   Variables variables;
   for (auto it = document.begin(); it != document.end(); ++it)
      variables[it.key()] = it.value();
   return variables;
}

namespace {

// The manifest's /variables, with the values of `overrides` (each must name one of them).
Variables
declared_variables(nlohmann::json &document, const std::string &path, const Variables &overrides) {
   Variables variables;
   if (document.is_object() && document.contains("variables")) {
      const JsonNode declared(document["variables"], path, "/variables");
      declared.expect_object();
      for (auto it = document["variables"].begin(); it != document["variables"].end(); ++it) {
         if (it.key().empty() || is_reference(nlohmann::json(it.key())) ||
             it.key().find_first_of(" $/") != std::string::npos)
            declared.find(it.key())->fail(
                "a variable name is not empty and has no ' ', '$' or '/'");
         variables[it.key()] = it.value();
      }
   }
   for (const auto &[name, value] : overrides) {
      if (!variables.contains(name)) {
         const std::string hint = closest_match(name, names_of(variables));
         throw InputError(
             fmt::format("{}: /variables: no variable '{}' to set{}", path, name,
                         hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint)));
      }
      variables[name] = value;
   }
   return variables;
}

// /robot: a file (relative to the manifest's folder) or the robot's object inline.
void parse_robot(const JsonNode &root, Manifest &m) {
   const auto robot = root.at("robot");
   if (robot.value().is_string()) {
      m.robot_file = resolve(m.folder, robot.as_string());
      m.robot = read_json_file(m.robot_file);
   } else {
      robot.expect_object();
      m.robot = robot.value();
      m.robot_file = m.file;
   }
}

void parse_quantities(const JsonNode &root, Manifest &m) {
   auto quantities = root.at("quantities");
   quantities.expect_object();
   if (quantities.size() == 0)
      quantities.fail("at least one quantity is needed");
   for (auto it = quantities.value().begin(); it != quantities.value().end(); ++it)
      m.quantities.push_back(parse_quantity(*quantities.find(it.key()), it.key()));
}

// Each quantity's declared geometry and dim against what its robot binding gives, before anything
// is counted against that dim (a demonstration's columns, a check's points), so that a position
// of a planar robot declared with dim 3 is named as such. A robot or a binding that does not parse
// is left to load_task, which reports it.
void check_against_robot(const JsonNode &root, const Manifest &m) {
   std::shared_ptr<robot::RobotModel> model;
   try {
      model = robot::parse_robot(m.robot, m.robot_file == m.file ? "/robot" : "",
                                 fs::path(m.robot_file).parent_path().string());
   } catch (const std::exception &) {
      return;
   }
   const auto quantities = root.at("quantities");
   for (const auto &q : m.quantities) {
      robot::QuantityBinding binding;
      try {
         binding = robot::parse_binding(q.robot, q.pointer + "/robot");
      } catch (const std::exception &) {
         continue;
      }
      if (binding.kind == robot::BindingKind::joints) // checked with the quantity
         continue;
      const bool position = binding.kind == robot::BindingKind::position;
      const auto geometry = position ? Geometry::euclidean : model->orientation_geometry();
      const int  dim = position ? model->workspace_dim() : model->orientation_dim();
      const auto node = quantities.find(q.spec.name);
      const auto what = fmt::format("the {} of frame '{}'", to_string(binding.kind), binding.frame);
      if (q.spec.geometry != geometry)
         node->at("geometry")
             .fail(fmt::format("{} of this {}-D robot is {}, not {}", what, model->workspace_dim(),
                               to_string(geometry), to_string(q.spec.geometry)));
      if (q.spec.dim != dim)
         node->at("dim").fail(fmt::format("{} of this {}-D robot has dimension {}, not {}", what,
                                          model->workspace_dim(), dim, q.spec.dim));
   }
}

// /skills, each with its own name; then every quantity must be bound to one of them.
void parse_skills(const JsonNode &root, Manifest &m) {
   auto skills = root.at("skills");
   skills.expect_array();
   if (skills.size() == 0)
      skills.fail("at least one skill is needed");
   std::set<std::string> names;
   for (std::size_t i = 0; i < skills.size(); ++i) {
      m.skills.push_back(parse_skill(skills[i], m));
      if (!names.insert(m.skills.back().name).second)
         skills[i].at("name").fail(
             fmt::format("skill name '{}' is used twice", m.skills.back().name));
   }
   const auto quantities = root.at("quantities");
   for (const auto &q : m.quantities) {
      const bool driven = std::any_of(m.skills.begin(), m.skills.end(), [&](const SkillEntry &s) {
         return std::any_of(s.bind.begin(), s.bind.end(),
                            [&](const auto &b) { return b.second == q.spec.name; });
      });
      if (!driven)
         quantities.find(q.spec.name)->fail("no skill is bound to this quantity");
   }
}

void parse_checks(const JsonNode &checks, Manifest &m) {
   checks.expect_array();
   std::set<std::string> check_names;
   for (std::size_t i = 0; i < checks.size(); ++i) {
      m.checks.push_back(parse_check(checks[i], m));
      if (!check_names.insert(m.checks.back().name).second)
         checks[i].at("name").fail("check name used twice");
   }
}

// The manifest's parts, read from its document after the substitution of variables.
void parse_document(const nlohmann::json &document, Manifest &m) {
   const std::string &path = m.file;
   const JsonNode     root(document, path);
   root.allow_only({"format", "version", "name", "description", "variables", "robot", "quantities",
                    "skills", "weights", "training", "execution", "checks", "simulation"});
   if (root.get_string("format", std::string("segue.task")) != "segue.task")
      root.at("format").fail("expected \"segue.task\"");
   if (root.get_int("version", 1) != 1)
      root.at("version").fail("this segue reads task manifests of version 1");
   m.name = root.get_string("name", fs::path(path).stem().string());
   parse_robot(root, m);
   parse_quantities(root, m);
   check_against_robot(root, m);
   parse_skills(root, m);
   if (auto weights = root.find("weights"))
      m.weights = parse_weights(*weights);
   if (auto training = root.find("training"))
      m.training = parse_training(*training, m);
   m.execution = parse_execution(root.at("execution"), m);
   if (auto checks = root.find("checks"))
      parse_checks(*checks, m);
   if (auto simulation = root.find("simulation")) {
      m.simulation = parse_simulation(*simulation, m.execution.dt);
      for (std::size_t i = 0; i < m.simulation->checks.size(); ++i)
         for (const auto &c : m.checks)
            if (c.name == m.simulation->checks[i].name)
               simulation->at("checks")[i].at("name").fail(
                   fmt::format("check name '{}' is also a name in /checks", c.name));
   }
}

} // namespace

std::string Manifest::with_variable_origin(const std::string &message) const {
   const std::string prefix = file + ": /";
   if (overrides_file.empty() || !message.starts_with(prefix))
      return message;
   const std::string pointer =
       message.substr(prefix.size() - 1, message.find(": ", prefix.size()) - (prefix.size() - 1));
   std::vector<std::string> names;
   for (const auto &use : variable_uses) {
      const bool related = (use.pointer + "/").starts_with(pointer + "/") ||
                           (pointer + "/").starts_with(use.pointer + "/");
      if (related &&
          std::find(overridden.begin(), overridden.end(), use.name) != overridden.end() &&
          std::find(names.begin(), names.end(), use.name) == names.end())
         names.push_back(use.name);
   }
   if (names.empty())
      return message;
   return fmt::format("{}; the value is {} '{}' of {}", message,
                      names.size() == 1 ? "variable" : "one of the variables",
                      fmt::join(names, "', '"), overrides_file);
}

Manifest load_manifest(const std::string &path,
                       const Variables   &overrides,
                       const std::string &overrides_file) {
   return parse_manifest(read_json_file(path), path,
                         fs::absolute(fs::path(path)).parent_path().lexically_normal().string(),
                         overrides, overrides_file);
}

Manifest with_variables(const Manifest &m, const Variables &overrides) {
   if (!m.source)
      return load_manifest(m.file, overrides);
   return parse_manifest(*m.source, m.file, m.folder, overrides);
}

Manifest parse_manifest(nlohmann::json     document,
                        const std::string &file,
                        const std::string &folder,
                        const Variables   &overrides,
                        const std::string &overrides_file) {
   Manifest m;
   m.file = file;
   m.folder = fs::absolute(fs::path(folder)).lexically_normal().string();
   m.source = std::make_shared<const nlohmann::json>(document);
   m.declared_variables = declared_variables(document, file, {});
   m.variables = declared_variables(document, file, overrides);
   for (const auto &[name, value] : overrides)
      m.overridden.push_back(name);
   m.overrides_file = overrides_file;
   substitute(document, m.variables, file, "", m.variable_uses);
   try {
      parse_document(document, m);
   } catch (const InputError &e) {
      throw InputError(m.with_variable_origin(e.what()));
   }
   return m;
}

} // namespace segue::task
