// The manifest's `simulation` section (segue/task/simulation.hpp).
#include "segue/task/simulation.hpp"

#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace segue::task {
namespace {

double positive(const JsonNode &node, std::string_view key, double fallback) {
   const auto value = node.find(key);
   if (!value)
      return fallback;
   const double v = value->as_number();
   if (!(v > 0.0) || !std::isfinite(v))
      value->fail("expected a positive number");
   return v;
}

double non_negative(const JsonNode &node, std::string_view key, double fallback) {
   const auto value = node.find(key);
   if (!value)
      return fallback;
   const double v = value->as_number();
   if (!(v >= 0.0) || !std::isfinite(v))
      value->fail("expected a number >= 0");
   return v;
}

// Physical honesty (issue 18): one friction model, coefficients at most 1.
double friction_coefficient(const JsonNode &node, std::string_view key, double fallback) {
   const auto value = node.find(key);
   if (!value)
      return fallback;
   const double v = value->as_number();
   if (!(v > 0.0 && v <= 1.0))
      value->fail("expected a friction coefficient in (0, 1]");
   return v;
}

std::array<double, 3> point3(const JsonNode &node) {
   const auto v = node.as_numbers();
   if (v.size() != 3)
      node.fail(fmt::format("expected 3 numbers [m] (x, y, z), got {}", v.size()));
   for (double x : v)
      if (!std::isfinite(x))
         node.fail("expected finite numbers");
   return {v[0], v[1], v[2]};
}

BodyShape parse_shape(const JsonNode &node) {
   const std::string s = node.as_string();
   if (s == "box")
      return BodyShape::box;
   if (s == "sphere")
      return BodyShape::sphere;
   if (s == "cylinder")
      return BodyShape::cylinder;
   if (s == "capsule")
      return BodyShape::capsule;
   node.fail("expected \"box\", \"sphere\", \"cylinder\" or \"capsule\"");
}

// A shape's half sizes [m] (/size): box 3, sphere 1, cylinder and capsule 2.
std::vector<double> half_sizes(const JsonNode &node, BodyShape shape) {
   const auto        size = node.at("size");
   auto              out = size.as_numbers();
   const std::size_t expected = shape == BodyShape::box ? 3 : shape == BodyShape::sphere ? 1 : 2;
   if (out.size() != expected)
      size.fail(fmt::format("a {} has {} half size{} [m], got {}", to_string(shape), expected,
                            expected == 1 ? "" : "s", out.size()));
   for (double s : out)
      if (!(s > 0.0) || !std::isfinite(s))
         size.fail("expected positive half sizes [m]");
   return out;
}

// /quaternion (w, x, y, z), normalised; identity when absent.
std::array<double, 4> unit_quaternion(const JsonNode &node) {
   const auto q = node.find("quaternion");
   if (!q)
      return {1, 0, 0, 0};
   const auto v = q->as_numbers();
   if (v.size() != 4)
      q->fail("expected 4 numbers (w, x, y, z)");
   const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
   if (!(n > 1e-9) || !std::isfinite(n))
      q->fail("expected a non-zero quaternion");
   return {v[0] / n, v[1] / n, v[2] / n, v[3] / n};
}

SimulationBody parse_body(const JsonNode &node) {
   node.expect_object();
   node.allow_only(
       {"name", "shape", "size", "mass", "friction", "position", "quaternion", "fixed"});
   SimulationBody b;
   b.pointer = node.pointer();
   b.name = node.get_string("name");
   if (b.name.empty())
      node.at("name").fail("expected a non-empty name");
   b.shape = parse_shape(node.at("shape"));
   b.size = half_sizes(node, b.shape);
   b.fixed = node.get_bool("fixed", false);
   b.mass = positive(node, "mass", 0.1);
   b.friction = friction_coefficient(node, "friction", 0.8);
   b.position = point3(node.at("position"));
   b.quaternion = unit_quaternion(node);
   return b;
}

SimulationTool parse_tool(const JsonNode &node) {
   node.expect_object();
   node.allow_only({"name", "frame", "shape", "size", "mass", "position", "quaternion"});
   SimulationTool t;
   t.pointer = node.pointer();
   t.name = node.get_string("name");
   if (t.name.empty())
      node.at("name").fail("expected a non-empty name");
   t.frame = node.get_string("frame");
   t.shape = parse_shape(node.at("shape"));
   t.size = half_sizes(node, t.shape);
   t.mass = positive(node, "mass", t.mass);
   if (node.has("position"))
      t.position = point3(node.at("position"));
   t.quaternion = unit_quaternion(node);
   return t;
}

SimulationRobot parse_robot_options(const JsonNode &node) {
   node.expect_object();
   node.allow_only({"length_unit", "radius_ratio", "finger_depth", "fingers", "density", "damping",
                    "armature", "kp", "kv", "finger_kp", "finger_kv", "windup", "friction",
                    "tools"});
   SimulationRobot r;
   r.length_unit = positive(node, "length_unit", r.length_unit);
   r.radius_ratio = positive(node, "radius_ratio", r.radius_ratio);
   if (r.radius_ratio >= 0.5)
      node.at("radius_ratio").fail("expected a ratio below 0.5 (a link thinner than long)");
   r.finger_depth = positive(node, "finger_depth", r.finger_depth);
   if (const auto f = node.find("fingers"))
      r.fingers = f->as_strings();
   r.density = positive(node, "density", r.density);
   r.damping = non_negative(node, "damping", r.damping);
   r.armature = non_negative(node, "armature", r.armature);
   r.kp = positive(node, "kp", r.kp);
   r.kv = non_negative(node, "kv", r.kv);
   r.finger_kp = positive(node, "finger_kp", r.finger_kp);
   r.finger_kv = non_negative(node, "finger_kv", r.finger_kv);
   r.windup = positive(node, "windup", r.windup);
   r.friction = friction_coefficient(node, "friction", r.friction);
   if (const auto tools = node.find("tools")) {
      tools->expect_array();
      std::set<std::string> names;
      for (std::size_t i = 0; i < tools->size(); ++i) {
         r.tools.push_back(parse_tool((*tools)[i]));
         if (!names.insert(r.tools.back().name).second)
            (*tools)[i].at("name").fail("tool name used twice");
      }
   }
   return r;
}

SimulationCheck parse_sim_check(const JsonNode &node, const SimulationEntry &s) {
   node.expect_object();
   SimulationCheck c;
   c.pointer = node.pointer();
   c.name = node.get_string("name");
   const std::string type = node.get_string("type");
   if (type == "object_at_end") {
      c.type = SimulationCheckType::object_at_end;
      node.allow_only({"name", "type", "body", "point", "radius"});
      c.point = point3(node.at("point"));
      c.radius = positive(node, "radius", c.radius);
   } else if (type == "object_lifted") {
      c.type = SimulationCheckType::object_lifted;
      node.allow_only({"name", "type", "body", "height", "from", "to"});
      c.height = node.at("height").as_number();
   } else if (type == "object_never_dropped") {
      c.type = SimulationCheckType::object_never_dropped;
      node.allow_only({"name", "type", "body", "from", "to", "max_fall"});
      c.max_fall = positive(node, "max_fall", c.max_fall);
   } else if (type == "object_off_fixtures") {
      c.type = SimulationCheckType::object_off_fixtures;
      node.allow_only({"name", "type", "body", "from", "to", "min_seconds"});
      c.min_seconds = positive(node, "min_seconds", c.min_seconds);
   } else if (type == "object_contact_force") {
      c.type = SimulationCheckType::object_contact_force;
      node.allow_only({"name", "type", "body", "max"});
      c.max_force = positive(node, "max", 1e300);
      if (!node.has("max"))
         node.fail("an object_contact_force check needs \"max\" [N]");
   } else if (type == "objects_in_region") {
      c.type = SimulationCheckType::objects_in_region;
      node.allow_only({"name", "type", "bodies", "lower", "upper", "min_fraction"});
      c.lower = point3(node.at("lower"));
      c.upper = point3(node.at("upper"));
      for (int i = 0; i < 3; ++i)
         if (!(c.upper[std::size_t(i)] > c.lower[std::size_t(i)]))
            node.at("upper").fail("expected each coordinate above /lower's (an x, y, z box)");
      if (const auto f = node.find("min_fraction")) {
         c.min_fraction = f->as_number();
         if (!(c.min_fraction >= 0.0 && c.min_fraction <= 1.0))
            f->fail("expected a fraction in [0, 1]");
      }
   } else {
      node.at("type").fail("expected \"object_at_end\", \"object_lifted\", "
                           "\"object_never_dropped\", \"object_off_fixtures\", "
                           "\"object_contact_force\" or \"objects_in_region\"");
   }
   c.from = non_negative(node, "from", 0.0);
   c.to = non_negative(node, "to", 1e300);
   if (c.to <= c.from)
      node.at("to").fail("expected a window end after /from");
   // A free body of the scene, by name.
   const auto free_body = [&](const JsonNode &name) {
      const int index = s.body_index(name.as_string());
      if (index < 0)
         name.fail(fmt::format("no body '{}' in /simulation/bodies", name.as_string()));
      if (s.bodies[std::size_t(index)].fixed)
         name.fail("a fixed body does not move: check a free one");
      return index;
   };
   if (c.type == SimulationCheckType::objects_in_region) {
      const auto bodies = node.at("bodies");
      bodies.expect_array();
      if (bodies.size() == 0)
         bodies.fail("expected at least one body");
      for (std::size_t i = 0; i < bodies.size(); ++i) {
         const int index = free_body(bodies[i]);
         if (std::find(c.bodies.begin(), c.bodies.end(), index) != c.bodies.end())
            bodies[i].fail("body listed twice");
         c.bodies.push_back(index);
      }
      c.body = c.bodies.front();
   } else {
      c.body = free_body(node.at("body"));
   }
   return c;
}

SimulationRender parse_render(const JsonNode &node) {
   node.expect_object();
   node.allow_only({"phases", "times", "width", "height", "camera"});
   SimulationRender r;
   r.given = true;
   r.pointer = node.pointer();
   if (const auto phases = node.find("phases")) {
      r.phases = phases->as_numbers();
      for (double p : r.phases)
         if (!(p >= 0.0 && p <= 1.0))
            phases->fail("expected phases in [0, 1]");
   }
   if (const auto times = node.find("times")) {
      r.times = times->as_numbers();
      for (double t : r.times)
         if (!(t >= 0.0) || !std::isfinite(t))
            times->fail("expected times [s] >= 0");
   }
   for (auto *list : {&r.phases, &r.times}) {
      std::sort(list->begin(), list->end());
      if (std::adjacent_find(list->begin(), list->end()) != list->end())
         node.at(list == &r.phases ? "phases" : "times").fail("a value listed twice");
   }
   if (r.phases.size() + r.times.size() > 100)
      node.fail("at most 100 frames (phases and times)");
   const auto pixels = [&](std::string_view key, int fallback) {
      const auto value = node.find(key);
      if (!value)
         return fallback;
      const double v = value->as_number();
      if (!(v >= 16.0 && v <= 4096.0) || v != std::floor(v))
         value->fail("expected a whole number of pixels in [16, 4096]");
      return int(v);
   };
   r.width = pixels("width", r.width);
   r.height = pixels("height", r.height);
   if (const auto camera = node.find("camera")) {
      camera->expect_object();
      camera->allow_only({"lookat", "distance", "azimuth", "elevation", "fovy"});
      auto &c = r.camera;
      if (const auto lookat = camera->find("lookat"))
         c.lookat = point3(*lookat);
      if (camera->has("distance"))
         c.distance = positive(*camera, "distance", 1.0);
      const auto degrees = [&](std::string_view key, double lo, double hi) {
         std::optional<double> out;
         if (const auto value = camera->find(key)) {
            const double v = value->as_number();
            if (!(v >= lo && v <= hi))
               value->fail(fmt::format("expected degrees in [{:g}, {:g}]", lo, hi));
            out = v;
         }
         return out;
      };
      c.azimuth = degrees("azimuth", -360.0, 360.0);
      c.elevation = degrees("elevation", -90.0, 90.0);
      if (const auto fovy = degrees("fovy", 1.0, 170.0))
         c.fovy = *fovy;
   }
   return r;
}

} // namespace

std::string to_string(BodyShape shape) {
   switch (shape) {
   case BodyShape::box:
      return "box";
   case BodyShape::sphere:
      return "sphere";
   case BodyShape::cylinder:
      return "cylinder";
   case BodyShape::capsule:
      return "capsule";
   }
   return "box";
}

int SimulationEntry::body_index(const std::string &name) const noexcept {
   for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].name == name)
         return int(i);
   return -1;
}

SimulationEntry parse_simulation(const JsonNode &node, double dt) {
   node.expect_object();
   node.allow_only({"timestep", "robot", "bodies", "checks", "perturbations", "render"});
   SimulationEntry s;
   s.pointer = node.pointer();
   s.timestep = positive(node, "timestep", s.timestep);
   const double ratio = dt / s.timestep;
   s.substeps = int(std::lround(ratio));
   if (s.substeps < 1 || std::abs(ratio - double(s.substeps)) > 1e-9 * ratio)
      node.at("timestep")
          .fail(fmt::format(
              "the physics step must divide the control period /execution/dt = {:g} s", dt));
   if (const auto robot = node.find("robot"))
      s.robot = parse_robot_options(*robot);
   if (const auto render = node.find("render"))
      s.render = parse_render(*render);
   std::set<std::string> names;
   if (const auto bodies = node.find("bodies")) {
      bodies->expect_array();
      for (std::size_t i = 0; i < bodies->size(); ++i) {
         s.bodies.push_back(parse_body((*bodies)[i]));
         if (!names.insert(s.bodies.back().name).second)
            (*bodies)[i].at("name").fail("body name used twice");
      }
   }
   if (const auto perturbations = node.find("perturbations")) {
      perturbations->expect_array();
      for (std::size_t i = 0; i < perturbations->size(); ++i) {
         const auto p = (*perturbations)[i];
         p.expect_object();
         p.allow_only({"body", "force", "from", "duration"});
         SimulationPerturbation push;
         push.pointer = p.pointer();
         push.body = p.get_string("body");
         push.force = point3(p.at("force"));
         push.from = non_negative(p, "from", 0.0);
         push.duration = positive(p, "duration", push.duration);
         s.perturbations.push_back(push);
      }
   }
   if (const auto checks = node.find("checks")) {
      checks->expect_array();
      std::set<std::string> check_names;
      for (std::size_t i = 0; i < checks->size(); ++i) {
         s.checks.push_back(parse_sim_check((*checks)[i], s));
         if (!check_names.insert(s.checks.back().name).second)
            (*checks)[i].at("name").fail("check name used twice");
      }
   }
   return s;
}

} // namespace segue::task
