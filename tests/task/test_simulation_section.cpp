// The manifest's `simulation` section (segue/task/simulation.hpp, docs/simulation.md): read with
// the manifest, defaults, variables in it, and one-line errors naming the file and JSON pointer.
// The simulation itself (MuJoCo) is tested in tests/sim; this part runs in every build, ASan
// included.
#include <segue/task/errors.hpp>
#include <segue/task/manifest.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;
using segue::task::InputError;
using segue::task::load_manifest;

namespace {

// A two-joint planar arm driven by one gripper skill, with a simulation section `simulation`.
fs::path write_manifest(const std::string &name, const json &simulation) {
   const fs::path dir = fs::temp_directory_path() / ("segue_test_simulation_" + name);
   fs::remove_all(dir);
   fs::create_directories(dir);
   json m = {
       {"variables", {{"box_x", 0.3}}},
       {"robot",
        {{"type", "planar"},
         {"joints", json::array({{{"name", "a"}, {"length", 1.0}},
                                 {{"name", "b"}, {"parent", "a"}, {"length", 1.0}}})}}},
       {"quantities",
        {{"q", {{"geometry", "euclidean"}, {"dim", 2}, {"robot", {{"joints", {"a", "b"}}}}}}}},
       {"skills", json::array({{{"name", "hold"},
                                {"plugin", "segue.gripper"},
                                {"config", {{"targets", {{"t", {0.1, 0.2}}}}, {"target", "t"}}},
                                {"bind", {{"joints", "q"}}}}})},
       {"execution", {{"steps", 10}, {"dt", 0.01}, {"q0", {0.0, 0.0}}}},
       {"checks", json::array({{{"name", "taken"},
                                {"type", "final_distance"},
                                {"quantity", "q"},
                                {"point", {0.1, 0.2}}}})},
       {"simulation", simulation}};
   const fs::path file = dir / "m.json";
   std::ofstream(file) << m.dump(1);
   return file;
}

json box() {
   return {{"name", "box"},
           {"shape", "box"},
           {"size", {0.02, 0.02, 0.02}},
           {"position", {"$box_x", 0.0, 0.0}}};
}

json box_with(const std::string &key, const json &value) {
   json b = box();
   b[key] = value;
   return b;
}

std::string error_of(const std::string &name, const json &simulation) {
   const auto file = write_manifest(name, simulation);
   try {
      load_manifest(file.string());
   } catch (const InputError &e) {
      const std::string what = e.what();
      CHECK(what.find('\n') == std::string::npos);
      CHECK(what.starts_with(file.string() + ": "));
      return what.substr(file.string().size() + 2);
   }
   FAIL("accepted");
   return "";
}

} // namespace

TEST_CASE("a simulation section is read with its defaults and variables") {
   const auto m =
       load_manifest(write_manifest("ok", {{"bodies", json::array({box(),
                                                                   {{"name", "table"},
                                                                    {"shape", "box"},
                                                                    {"size", {1, 1, 0.1}},
                                                                    {"position", {0, -0.5, 0}},
                                                                    {"fixed", true}}})},
                                           {"checks", json::array({{{"name", "at"},
                                                                    {"type", "object_at_end"},
                                                                    {"body", "box"},
                                                                    {"point", {0, 0, 0}}}})}})
                         .string());
   REQUIRE(m.simulation);
   const auto &s = *m.simulation;
   CHECK(s.timestep == 0.002);
   CHECK(s.substeps == 5);
   REQUIRE(s.bodies.size() == 2);
   CHECK(s.bodies[0].position[0] == 0.3);
   CHECK(s.bodies[0].mass == 0.1);
   CHECK(s.bodies[0].friction == 0.8);
   CHECK(s.bodies[1].fixed);
   REQUIRE(s.checks.size() == 1);
   CHECK(s.checks[0].radius == 0.02);
   CHECK(s.robot.kp == 400.0);
   CHECK_FALSE(
       load_manifest(write_manifest("none", json::object()).string()).simulation->bodies.size());
}

TEST_CASE("a bad simulation section is a one-line error naming its JSON pointer") {
   CHECK(error_of("timestep", {{"timestep", 0.003}}) ==
         "/simulation/timestep: the physics step must divide the control period /execution/dt = "
         "0.01 s");
   CHECK(error_of("unknown", {{"bodies", json::array({box_with("frction", 1)})}}) ==
         "/simulation/bodies/0/frction: unknown key 'frction' (did you mean 'friction'?)");
   CHECK(error_of("friction", {{"bodies", json::array({box_with("friction", 1.2)})}}) ==
         "/simulation/bodies/0/friction: expected a friction coefficient in (0, 1]");
   CHECK(error_of("size", {{"bodies", json::array({box_with("size", json::array({0.1}))})}}) ==
         "/simulation/bodies/0/size: a box has 3 half sizes [m], got 1");
   CHECK(error_of("shape", {{"bodies", json::array({box_with("shape", "mesh")})}}) ==
         "/simulation/bodies/0/shape: expected \"box\", \"sphere\", \"cylinder\" or \"capsule\"");
   CHECK(error_of("twice", {{"bodies", json::array({box(), box()})}}) ==
         "/simulation/bodies/1/name: body name used twice");
   CHECK(error_of("body", {{"bodies", json::array({box()})},
                           {"checks", json::array({{{"name", "c"},
                                                    {"type", "object_at_end"},
                                                    {"body", "bx"},
                                                    {"point", {0, 0, 0}}}})}}) ==
         "/simulation/checks/0/body: no body 'bx' in /simulation/bodies");
   CHECK(error_of("clash", {{"bodies", json::array({box()})},
                            {"checks", json::array({{{"name", "taken"},
                                                     {"type", "object_never_dropped"},
                                                     {"body", "box"}}})}}) ==
         "/simulation/checks/0/name: check name 'taken' is also a name in /checks");
   CHECK(error_of("window", {{"bodies", json::array({box()})},
                             {"checks", json::array({{{"name", "c"},
                                                      {"type", "object_lifted"},
                                                      {"body", "box"},
                                                      {"height", 0.1},
                                                      {"from", 2.0},
                                                      {"to", 1.0}}})}}) ==
         "/simulation/checks/0/to: expected a window end after /from");
   CHECK(error_of("kp", {{"robot", {{"kp", -1}}}}) ==
         "/simulation/robot/kp: expected a positive number");
}

TEST_CASE("/simulation/render: its defaults, the frames asked for, bad values") {
   const auto none = load_manifest(write_manifest("no_render", json::object()).string());
   CHECK_FALSE(none.simulation->render.given);
   CHECK(none.simulation->render.phases == std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0});
   CHECK(none.simulation->render.width == 480);
   const auto m = load_manifest(
       write_manifest("render", {{"render",
                                  {{"phases", {1.0, 0.5}},
                                   {"times", {2.5}},
                                   {"width", 64},
                                   {"camera", {{"elevation", -30}, {"lookat", {0, 0.1, 0}}}}}}})
           .string());
   const auto &r = m.simulation->render;
   CHECK(r.given);
   CHECK(r.phases == std::vector<double>{0.5, 1.0}); // sorted
   CHECK(r.times == std::vector<double>{2.5});
   CHECK(r.width == 64);
   CHECK(r.height == 360);
   CHECK(r.camera.elevation == -30.0);
   CHECK_FALSE(r.camera.azimuth);
   CHECK((*r.camera.lookat)[1] == 0.1);
   CHECK(r.camera.fovy == 45.0);
   CHECK(error_of("phase", {{"render", {{"phases", {0.5, 1.5}}}}}) ==
         "/simulation/render/phases: expected phases in [0, 1]");
   CHECK(error_of("render_twice", {{"render", {{"phases", {0.5, 0.5}}}}}) ==
         "/simulation/render/phases: a value listed twice");
   CHECK(error_of("width", {{"render", {{"width", 100.5}}}}) ==
         "/simulation/render/width: expected a whole number of pixels in [16, 4096]");
   CHECK(error_of("camera", {{"render", {{"camera", {{"azimut", 10}}}}}}) ==
         "/simulation/render/camera/azimut: unknown key 'azimut' (did you mean 'azimuth'?)");
   CHECK(error_of("elevation", {{"render", {{"camera", {{"elevation", 95}}}}}}) ==
         "/simulation/render/camera/elevation: expected degrees in [-90, 90]");
}

TEST_CASE("/simulation/robot/tools and the objects_in_region check: read, defaults, bad values") {
   const json brush = {{"name", "brush"},
                       {"frame", "b"},
                       {"shape", "box"},
                       {"size", {0.04, 0.06, 0.01}},
                       {"quaternion", {2, 0, 0, 0}}};
   json       other = box();
   other["name"] = "other";
   const json  region = {{"name", "in"},
                         {"type", "objects_in_region"},
                         {"bodies", {"box", "other"}},
                         {"lower", {0, 0, 0}},
                         {"upper", {1, 1, 1}}};
   const auto  m = load_manifest(write_manifest("tools", {{"robot", {{"tools", {brush}}}},
                                                          {"bodies", {box(), other}},
                                                          {"checks", {region}}})
                                     .string());
   const auto &s = *m.simulation;
   REQUIRE(s.robot.tools.size() == 1);
   const auto &t = s.robot.tools[0];
   CHECK(t.frame == "b");
   CHECK(t.mass == 0.1);
   CHECK(t.position == std::array<double, 3>{0, 0, 0});
   CHECK(t.quaternion == std::array<double, 4>{1, 0, 0, 0}); // normalised
   CHECK(t.pointer == "/simulation/robot/tools/0");
   REQUIRE(s.checks.size() == 1);
   CHECK(s.checks[0].bodies == std::vector<int>{0, 1});
   CHECK(s.checks[0].min_fraction == 0.8);
   CHECK(s.checks[0].upper == std::array<double, 3>{1, 1, 1});

   const auto with_tool = [&](const std::string &key, const json &value) {
      json b = brush;
      b[key] = value;
      return json{{"robot", {{"tools", {b}}}}};
   };
   CHECK(error_of("tool_size", with_tool("size", {0.1})) ==
         "/simulation/robot/tools/0/size: a box has 3 half sizes [m], got 1");
   CHECK(error_of("tool_key", with_tool("frme", "b")) ==
         "/simulation/robot/tools/0/frme: unknown key 'frme' (did you mean 'frame'?)");
   CHECK(error_of("tool_mass", with_tool("mass", 0)) ==
         "/simulation/robot/tools/0/mass: expected a positive number");
   CHECK(error_of("tool_twice", {{"robot", {{"tools", {brush, brush}}}}}) ==
         "/simulation/robot/tools/1/name: tool name used twice");
   const auto with_check = [&](const std::string &key, const json &value) {
      json c = region;
      if (value.is_null())
         c.erase(key);
      else
         c[key] = value;
      return json{{"bodies", {box(), other}}, {"checks", {c}}};
   };
   CHECK(error_of("region_body", with_check("bodies", {"box", "bx"})) ==
         "/simulation/checks/0/bodies/1: no body 'bx' in /simulation/bodies");
   CHECK(error_of("region_twice", with_check("bodies", {"box", "box"})) ==
         "/simulation/checks/0/bodies/1: body listed twice");
   CHECK(error_of("region_empty", with_check("bodies", json::array())) ==
         "/simulation/checks/0/bodies: expected at least one body");
   CHECK(error_of("region_corners", with_check("upper", {1, 0, 1})) ==
         "/simulation/checks/0/upper: expected each coordinate above /lower's (an x, y, z box)");
   CHECK(error_of("region_fraction", with_check("min_fraction", 1.2)) ==
         "/simulation/checks/0/min_fraction: expected a fraction in [0, 1]");
   CHECK(error_of("region_body_key", with_check("body", "box"))
             .starts_with("/simulation/checks/0/body: unknown key 'body'"));
   CHECK(error_of("region_no_lower", with_check("lower", nullptr))
             .starts_with("/simulation/checks/0"));
}
