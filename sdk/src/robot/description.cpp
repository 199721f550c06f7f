#include "segue/robot/description.hpp"

#include "segue/robot/planar_tree.hpp"
#include "segue/robot/urdf_chain.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <initializer_list>
#include <map>
#include <optional>

namespace segue::robot {

namespace {

using nlohmann::json;

// RFC 6901: "~" → "~0", "/" → "~1".
std::string child(const std::string &pointer, const std::string &key) {
   std::string escaped;
   for (const char c : key) {
      if (c == '~')
         escaped += "~0";
      else if (c == '/')
         escaped += "~1";
      else
         escaped += c;
   }
   return pointer + "/" + escaped;
}
std::string child(const std::string &pointer, std::size_t index) {
   return pointer + "/" + std::to_string(index);
}

[[noreturn]] void fail(const std::string &pointer, const std::string &what) {
   throw ModelError(fmt::format("{}: {}", pointer.empty() ? "/" : pointer, what));
}

const char *type_name(const json &j) {
   return j.type_name();
}

void expect_object(const json                         &j,
                   const std::string                  &pointer,
                   std::initializer_list<const char *> keys) {
   if (!j.is_object())
      fail(pointer, fmt::format("expected an object, got {}", type_name(j)));
   for (const auto &item : j.items()) {
      bool known = false;
      for (const char *k : keys)
         known = known || item.key() == k;
      if (!known) {
         std::string list;
         for (const char *k : keys)
            list += (list.empty() ? "" : ", ") + std::string(k);
         fail(child(pointer, item.key()), fmt::format("unknown key (expected one of: {})", list));
      }
   }
}

double number(const json &j, const std::string &pointer) {
   if (!j.is_number())
      fail(pointer, fmt::format("expected a number, got {}", type_name(j)));
   const double v = j.get<double>();
   if (!std::isfinite(v))
      fail(pointer, "expected a finite number");
   return v;
}

double positive(const json &j, const std::string &pointer) {
   if (!j.is_number() || !(j.get<double>() > 0.0) || !std::isfinite(j.get<double>()))
      fail(pointer, fmt::format("expected a positive number, got {}", j.dump()));
   return j.get<double>();
}

std::string string(const json &j, const std::string &pointer) {
   if (!j.is_string())
      fail(pointer, fmt::format("expected a string, got {}", type_name(j)));
   std::string s = j.get<std::string>();
   if (s.empty())
      fail(pointer, "expected a non-empty string");
   return s;
}

// "limits": [lower, upper] or a number a meaning [−a, a].
std::pair<double, double> limits(const json &j, const std::string &pointer) {
   if (j.is_number()) {
      const double a = positive(j, pointer);
      return {-a, a};
   }
   if (!j.is_array() || j.size() != 2)
      fail(pointer,
           fmt::format("expected [lower, upper] or a positive number a for [-a, a], got {}",
                       j.dump()));
   const double lower = number(j[0], child(pointer, 0)), upper = number(j[1], child(pointer, 1));
   if (lower > upper)
      fail(pointer, fmt::format("lower limit {} is above upper limit {}", lower, upper));
   return {lower, upper};
}

struct Defaults {
   std::optional<std::pair<double, double>> limits;
   std::optional<double>                    velocity;
};

struct Parser {
   std::vector<PlanarJoint>           joints;
   std::map<std::string, std::string> declared_at; // joint name → pointer of its declaration

   JointLimits joint_limits(const json &j, const std::string &pointer, const Defaults &defaults) {
      Defaults d = defaults;
      if (j.contains("limits"))
         d.limits = limits(j["limits"], child(pointer, "limits"));
      if (j.contains("velocity_limit"))
         d.velocity = positive(j["velocity_limit"], child(pointer, "velocity_limit"));
      if (!d.limits)
         fail(pointer, "no position limits: give \"limits\": [lower, upper] here or on the robot");
      if (!d.velocity)
         fail(pointer, "no velocity limit: give \"velocity_limit\" here or on the robot");
      return {d.limits->first, d.limits->second, *d.velocity};
   }

   // The parent a joint entry names, "" for the base; `previous` when the key is absent.
   std::string parent(const json &j, const std::string &pointer, const std::string &previous) {
      if (!j.contains("parent"))
         return previous;
      const json       &p = j["parent"];
      const std::string where = child(pointer, "parent");
      if (p.is_null())
         return "";
      const std::string name = string(p, where);
      if (name == "base")
         return "";
      if (!declared_at.count(name))
         fail(where,
              fmt::format("'{}' is not a joint declared before this one (or \"base\")", name));
      return name;
   }

   void add(std::string        name,
            std::string        parent,
            double             length,
            JointLimits        l,
            const std::string &name_pointer) {
      if (name == "base")
         fail(name_pointer, "\"base\" is reserved for the robot's base");
      if (const auto it = declared_at.find(name); it != declared_at.end())
         fail(name_pointer,
              fmt::format("'{}' is already the name of the joint at {}", name, it->second));
      declared_at[name] = name_pointer;
      joints.push_back({std::move(name), std::move(parent), length, l});
   }

   void entry(const json &j, const std::string &pointer, const Defaults &defaults) {
      const std::string previous = joints.empty() ? "" : joints.back().name;
      if (j.is_object() && j.contains("chain")) {
         expect_object(
             j, pointer,
             {"chain", "count", "length", "lengths", "parent", "limits", "velocity_limit"});
         const std::string   prefix = string(j["chain"], child(pointer, "chain"));
         std::vector<double> lengths;
         if (j.contains("lengths")) {
            if (j.contains("count") || j.contains("length"))
               fail(pointer, "give either \"lengths\" or \"count\" + \"length\", not both");
            const json &ls = j["lengths"];
            if (!ls.is_array() || ls.empty())
               fail(child(pointer, "lengths"), "expected a non-empty array of positive numbers");
            for (std::size_t i = 0; i < ls.size(); ++i)
               lengths.push_back(positive(ls[i], child(child(pointer, "lengths"), i)));
         } else {
            if (!j.contains("count"))
               fail(pointer, "a chain needs \"count\" and \"length\" (or \"lengths\")");
            if (!j["count"].is_number_integer() || j["count"].get<long long>() < 1 ||
                j["count"].get<long long>() > 10000)
               fail(child(pointer, "count"),
                    fmt::format("expected a positive integer, got {}", j["count"].dump()));
            if (!j.contains("length"))
               fail(pointer, "a chain needs \"length\" with its \"count\"");
            lengths.assign(std::size_t(j["count"].get<long long>()),
                           positive(j["length"], child(pointer, "length")));
         }
         const JointLimits l = joint_limits(j, pointer, defaults);
         std::string       up = parent(j, pointer, previous);
         for (std::size_t i = 0; i < lengths.size(); ++i) {
            add(prefix + std::to_string(i), up, lengths[i], l, child(pointer, "chain"));
            up = joints.back().name;
         }
         return;
      }
      expect_object(j, pointer, {"name", "type", "parent", "length", "limits", "velocity_limit"});
      if (!j.contains("name"))
         fail(pointer, "a joint needs a \"name\" (or use {\"chain\": prefix, ...})");
      const std::string name = string(j["name"], child(pointer, "name"));
      if (j.contains("type") && j["type"] != "revolute")
         fail(child(pointer, "type"),
              fmt::format("only \"revolute\" joints are supported, got {}", j["type"].dump()));
      if (!j.contains("length"))
         fail(pointer, "a joint needs the \"length\" of its link");
      const double      length = positive(j["length"], child(pointer, "length"));
      const JointLimits l = joint_limits(j, pointer, defaults);
      add(name, parent(j, pointer, previous), length, l, child(pointer, "name"));
   }
};

// {"type": "urdf", "file", "base", "tip" | "chains": [{"tip", "base"?}], "frames",
// "velocity_limit"}
std::shared_ptr<RobotModel>
parse_urdf(const json &j, const std::string &pointer, const std::filesystem::path &base_folder) {
   expect_object(j, pointer,
                 {"name", "type", "file", "base", "tip", "chains", "frames", "velocity_limit",
                  "extra_joints"});
   if (j.contains("name"))
      string(j["name"], child(pointer, "name"));
   if (!j.contains("file"))
      fail(pointer, "missing \"file\": the URDF file (relative to the robot description's folder)");
   std::filesystem::path file = string(j["file"], child(pointer, "file"));
   if (file.is_relative() && !base_folder.empty())
      file = base_folder / file;

   UrdfOptions options;
   // Where each UrdfError field sits in the document.
   std::map<std::string, std::string> where{
       {"file", child(pointer, "file")}, {"", child(pointer, "file")}, {"chains", pointer}};
   if (j.contains("base")) {
      options.base = string(j["base"], child(pointer, "base"));
      where["base"] = child(pointer, "base");
   }
   if (j.contains("tip") == j.contains("chains"))
      fail(pointer, "give either \"tip\": link (one chain) or \"chains\": [{\"tip\": link}, ...]");
   if (j.contains("tip")) {
      options.tips.push_back(string(j["tip"], child(pointer, "tip")));
      where["chains/0/tip"] = child(pointer, "tip");
   } else {
      const json       &list = j["chains"];
      const std::string list_pointer = child(pointer, "chains");
      if (!list.is_array() || list.empty())
         fail(list_pointer, "expected a non-empty array of {\"tip\": link, \"base\"?: link}");
      for (std::size_t i = 0; i < list.size(); ++i) {
         const std::string at = child(list_pointer, i);
         expect_object(list[i], at, {"base", "tip"});
         if (!list[i].contains("tip"))
            fail(at, "a chain needs a \"tip\" link");
         options.tips.push_back(string(list[i]["tip"], child(at, "tip")));
         where[fmt::format("chains/{}/tip", i)] = child(at, "tip");
         if (!list[i].contains("base"))
            continue;
         const std::string base = string(list[i]["base"], child(at, "base"));
         if (options.base.empty()) {
            options.base = base;
            where["base"] = child(at, "base");
         } else if (base != options.base) {
            fail(child(at, "base"),
                 fmt::format("'{}' differs from the base '{}' at {}: all chains start from one "
                             "base link",
                             base, options.base, where["base"]));
         }
      }
   }
   if (options.base.empty())
      fail(pointer, "missing \"base\": the link the chains start from");
   if (j.contains("velocity_limit"))
      options.default_velocity = positive(j["velocity_limit"], child(pointer, "velocity_limit"));
   if (j.contains("frames")) {
      const json       &f = j["frames"];
      const std::string frames_pointer = child(pointer, "frames");
      if (!f.is_object())
         fail(frames_pointer,
              fmt::format("expected an object {{\"frame\": \"link\"}}, got {}", type_name(f)));
      for (const auto &item : f.items()) {
         const std::string at = child(frames_pointer, item.key());
         options.frames.push_back({item.key(), string(item.value(), at)});
         where["frames/" + item.key()] = at;
      }
   }
   if (j.contains("extra_joints")) {
      const json       &list = j["extra_joints"];
      const std::string list_pointer = child(pointer, "extra_joints");
      if (!list.is_array())
         fail(list_pointer, "expected an array of {\"name\", \"limits\", \"velocity_limit\"?}");
      for (std::size_t i = 0; i < list.size(); ++i) {
         const std::string at = child(list_pointer, i);
         expect_object(list[i], at, {"name", "limits", "velocity_limit"});
         if (!list[i].contains("name") || !list[i].contains("limits"))
            fail(at, "an extra joint needs a \"name\" and \"limits\": [lower, upper]");
         const auto [lower, upper] = limits(list[i]["limits"], child(at, "limits"));
         const double velocity =
             list[i].contains("velocity_limit")
                 ? positive(list[i]["velocity_limit"], child(at, "velocity_limit"))
                 : options.default_velocity;
         options.extra_joints.push_back(
             {string(list[i]["name"], child(at, "name")), {lower, upper, velocity}});
         where[fmt::format("extra_joints/{}", i)] = child(at, "name");
      }
   }
   try {
      return UrdfChain::load(file, options);
   } catch (const UrdfError &e) {
      const auto it = where.find(e.field);
      fail(it != where.end() ? it->second : pointer, e.what());
   }
}

} // namespace

std::shared_ptr<RobotModel>
parse_robot(const json &j, const std::string &pointer, const std::filesystem::path &base_folder) {
   if (j.is_object() && j.contains("type") && j["type"] == "urdf")
      return parse_urdf(j, pointer, base_folder);
   expect_object(j, pointer, {"name", "type", "limits", "velocity_limit", "joints", "frames"});
   if (!j.contains("type"))
      fail(pointer, "missing \"type\" (supported: \"planar\", \"urdf\")");
   if (j["type"] != "planar")
      fail(child(pointer, "type"),
           fmt::format("unsupported robot type {} (supported: \"planar\", \"urdf\")",
                       j["type"].dump()));
   if (j.contains("name"))
      string(j["name"], child(pointer, "name"));
   Defaults defaults;
   if (j.contains("limits"))
      defaults.limits = limits(j["limits"], child(pointer, "limits"));
   if (j.contains("velocity_limit"))
      defaults.velocity = positive(j["velocity_limit"], child(pointer, "velocity_limit"));

   if (!j.contains("joints"))
      fail(pointer, "missing \"joints\"");
   const json       &list = j["joints"];
   const std::string list_pointer = child(pointer, "joints");
   if (!list.is_array() || list.empty())
      fail(list_pointer, "expected a non-empty array of joints or chains");
   Parser parser;
   for (std::size_t i = 0; i < list.size(); ++i)
      parser.entry(list[i], child(list_pointer, i), defaults);

   std::vector<FrameAlias> frames;
   if (j.contains("frames")) {
      const json       &f = j["frames"];
      const std::string frames_pointer = child(pointer, "frames");
      if (!f.is_object())
         fail(frames_pointer,
              fmt::format("expected an object {{\"frame\": \"joint\"}}, got {}", type_name(f)));
      for (const auto &item : f.items()) {
         const std::string where = child(frames_pointer, item.key());
         const std::string joint = string(item.value(), where);
         if (!parser.declared_at.count(joint))
            fail(where, fmt::format("'{}' is not a joint of this robot", joint));
         if (parser.declared_at.count(item.key()))
            fail(where, fmt::format("'{}' is already a joint name", item.key()));
         frames.push_back({item.key(), joint});
      }
   }
   try {
      return std::make_shared<PlanarTree>(std::move(parser.joints), std::move(frames));
   } catch (const ModelError &e) {
      fail(pointer, e.what());
   }
}

QuantityBinding parse_binding(const json &j, const std::string &pointer) {
   expect_object(j, pointer, {"position", "orientation", "joints"});
   if (j.size() != 1)
      fail(pointer, "expected exactly one of \"position\": frame, \"orientation\": frame, "
                    "\"joints\": [names]");
   QuantityBinding b;
   if (j.contains("position")) {
      b.kind = BindingKind::position;
      b.frame = string(j["position"], child(pointer, "position"));
   } else if (j.contains("orientation")) {
      b.kind = BindingKind::orientation;
      b.frame = string(j["orientation"], child(pointer, "orientation"));
   } else {
      b.kind = BindingKind::joints;
      const json       &list = j["joints"];
      const std::string where = child(pointer, "joints");
      if (!list.is_array() || list.empty())
         fail(where, "expected a non-empty array of joint names");
      for (std::size_t i = 0; i < list.size(); ++i)
         b.joints.push_back(string(list[i], child(where, i)));
   }
   return b;
}

} // namespace segue::robot
