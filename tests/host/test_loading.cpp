// Discovery, rejection reasons, the plain C plugin, minor-version compatibility, lifetimes.
#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

using segue::test::registry;
namespace host = segue::host;
namespace fs = std::filesystem;

namespace {

std::string rogue(const std::string &name) {
   return (fs::path(SEGUE_TEST_ROGUE_DIR) / ("libsegue_rogue_" + name + ".so")).string();
}

const host::Rejection *rejection_of(const host::PluginRegistry &r, const std::string &path) {
   for (const auto &rej : r.rejected())
      if (rej.library_path == path)
         return &rej;
   return nullptr;
}

} // namespace

TEST_CASE("the bundled plugins are discovered with their channels") {
   const auto &r = registry();
   const auto *gripper = r.find("segue.gripper");
   const auto *ds_mlp = r.find("segue.ds_mlp");
   const auto *linear = r.find("segue.ds_linear");
   REQUIRE(gripper != nullptr);
   REQUIRE(ds_mlp != nullptr);
   REQUIRE(linear != nullptr);
   REQUIRE(gripper->channels.size() == 1);
   CHECK(gripper->channels[0].name == "joints");
   CHECK(gripper->channels[0].geometry == SEGUE_GEOMETRY_EUCLIDEAN);
   CHECK(gripper->channels[0].dim == 0); // set by the config
   REQUIRE(ds_mlp->channels.size() == 2);
   CHECK(ds_mlp->channels[0].name == "position");
   CHECK(ds_mlp->channels[1].name == "orientation");
   CHECK(ds_mlp->channels[1].geometry == SEGUE_GEOMETRY_CONFIGURED);
   CHECK(fs::path(gripper->library_path).is_absolute());
   CHECK(fs::path(gripper->library_path).parent_path() == fs::path(SEGUE_BUILD_PLUGIN_DIR));
   CHECK(!gripper->config_schema.empty());
}

TEST_CASE("each rogue library is rejected with its reason, and the good ones still load") {
   const auto                                           &r = registry();
   const std::map<std::string, std::vector<std::string>> expected = {
       {"text", {"not a shared library", "no ELF header"}},
       {"no_entry", {"no entry symbol", "segue_entry"}},
       {"abi_major", {"ABI major mismatch", "ABI 2.0.0", "ABI 1.0.0"}},
       {"bad_descriptor", {"invalid descriptor", "dim 5", "unit_quaternion"}},
       {"dup_b", {"duplicate skill id 'org.segue.test.duplicate'", rogue("dup_a"), rogue("dup_b")}},
       {"undefined", {"load error", "undefined symbol", "segue_test_symbol_that_does_not_exist"}},
       {"gone_dependency",
        {"load error: libsegue_test_gone.so: cannot open shared object file: No such file or "
         "directory; hint: "}},
   };
   for (const auto &[name, fragments] : expected) {
      INFO("library " << rogue(name));
      const auto *rej = rejection_of(r, rogue(name));
      REQUIRE(rej != nullptr);
      for (const auto &f : fragments) {
         INFO("reason: " << rej->reason);
         CHECK(rej->reason.find(f) != std::string::npos);
      }
   }
   CHECK(r.rejected().size() == expected.size());
   // The first provider of a duplicated id wins.
   const auto *dup = r.find("org.segue.test.duplicate");
   REQUIRE(dup != nullptr);
   CHECK(dup->library_path == rogue("dup_a"));
   for (const char *id :
        {"segue.gripper", "segue.ds_mlp", "segue.ds_linear", "org.segue.test.c_spring",
         "org.segue.test.old_minor", "org.segue.test.new_minor"})
      CHECK(r.find(id) != nullptr);
}

TEST_CASE("a skill plugin written in plain C loads and evaluates") {
   const auto &r = registry();
   auto        instance = r.create("org.segue.test.c_spring", "{}");
   REQUIRE(instance->info().output_size() == 3);
   CHECK(instance->info().channels[0].level == SEGUE_LEVEL_VELOCITY);
   const double state[3] = {0.0, 1.0, 5.0};
   double       out[3] = {};
   REQUIRE(instance->evaluate(state, 3, 0.5, 0.0, 0.01, out, 3) == SEGUE_OK);
   CHECK(out[0] == 2.0);
   CHECK(out[1] == 2.0);
   CHECK(out[2] == -4.0);
   auto stiff = r.create("org.segue.test.c_spring", R"({"stiffness": 3})");
   REQUIRE(stiff->evaluate(state, 3, 0.5, 0.0, 0.01, out, 3) == SEGUE_OK);
   CHECK(out[0] == 3.0);
   CHECK(stiff->reset() == SEGUE_OK);
   CHECK(stiff->extension("segue.nothing/1") == nullptr);
   CHECK_THROWS_AS(r.create("org.segue.test.c_spring", "[1, 2]"), host::ConfigError);
}

TEST_CASE("what a plugin writes after evaluate returned never reaches the host's buffer") {
   const auto  &r = registry();
   auto         instance = r.create("org.segue.test.late_writer", "{}");
   const double state[2] = {0.0, 0.0};
   double       out[2] = {};
   REQUIRE(instance->evaluate(state, 2, 0.5, 0.0, 0.01, out, 2) == SEGUE_OK);
   using Writer = void (*)();
   const auto *writer =
       static_cast<const Writer *>(instance->extension("org.segue.test.late_write/1"));
   REQUIRE(writer != nullptr);
   (*writer)(); // a plugin thread writing NaN into the last output buffer it was given
   CHECK(out[0] == 0.5);
   CHECK(out[1] == -0.5);
}

TEST_CASE("plugins built against an older or a newer minor version both load") {
   const auto &r = registry();
   const auto *old = r.find("org.segue.test.old_minor");
   const auto *neu = r.find("org.segue.test.new_minor");
   REQUIRE(old != nullptr);
   REQUIRE(neu != nullptr);
   // The old descriptor stops before the optional fields (which hold poison): defaults.
   CHECK(old->url.empty());
   CHECK(old->keywords.empty());
   // The newer one has fields this host does not know; the known ones are read as usual.
   CHECK(neu->url == "https://example.org/tiny");
   CHECK(neu->name == "Tiny (ABI 1.9)");
   for (const char *id : {"org.segue.test.old_minor", "org.segue.test.new_minor"}) {
      auto         instance = r.create(id, "{}");
      const double state[2] = {0.0, 0.0};
      double       out[2] = {};
      REQUIRE(instance->evaluate(state, 2, 0.0, 0.0, 0.01, out, 2) == SEGUE_OK);
      CHECK(out[0] == 0.5);
      CHECK(out[1] == -0.5);
   }
}

TEST_CASE("a library stays loaded while an instance from it lives") {
   std::unique_ptr<host::SkillInstance> instance;
   {
      auto r = host::PluginRegistry::discover(segue::test::isolated({SEGUE_TEST_PLUGIN_DIR}));
      instance = r.create("org.segue.test.c_spring", "{}");
   } // registry (and its references to the libraries) gone
   const double state[3] = {1.0, 2.0, 3.0};
   double       out[3] = {-1, -1, -1};
   REQUIRE(instance->evaluate(state, 3, 0.0, 0.0, 0.01, out, 3) == SEGUE_OK);
   CHECK(out[0] == 0.0);
   instance.reset(); // destroys the plugin instance, then unloads
}

TEST_CASE("search order: explicit paths, SEGUE_PLUGIN_PATH, install dir, build tree") {
   ::setenv("SEGUE_PLUGIN_PATH", "/nonexistent/a:" SEGUE_TEST_PLUGIN_DIR "::/nonexistent/b", 1);
   host::DiscoverOptions options;
   options.paths = {"/explicit"};
   const auto path = host::PluginRegistry::search_path(options);
   REQUIRE(path.size() == 6);
   CHECK(path[0] == "/explicit");
   CHECK(path[1] == "/nonexistent/a");
   CHECK(path[2] == SEGUE_TEST_PLUGIN_DIR);
   CHECK(path[3] == "/nonexistent/b");
   CHECK(path[4] == SEGUE_INSTALL_PLUGIN_DIR);
   CHECK(path[5] == SEGUE_BUILD_PLUGIN_DIR);

   // The environment is searched; missing directories there are skipped silently, a missing
   // explicit path is reported.
   options.use_install_dir = false;
   const auto r = host::PluginRegistry::discover(options);
   CHECK(r.find("org.segue.test.c_spring") != nullptr);
   CHECK(r.find("segue.gripper") != nullptr);
   REQUIRE(r.rejected().size() == 1);
   CHECK(r.rejected()[0].library_path == "/explicit");
   CHECK(r.rejected()[0].reason == "no such file or directory");
   ::unsetenv("SEGUE_PLUGIN_PATH");
}

TEST_CASE("the same file reached twice is loaded once") {
   const std::string lib = std::string(SEGUE_TEST_PLUGIN_DIR) + "/libsegue_test_c_spring.so";
   const auto        r = host::PluginRegistry::discover(segue::test::isolated(
              {lib, SEGUE_TEST_PLUGIN_DIR, std::string(SEGUE_TEST_PLUGIN_DIR) + "/."}));
   CHECK(r.rejected().empty());
   CHECK(r.find("org.segue.test.c_spring") != nullptr);
}

TEST_CASE("an unknown skill id fails with a suggestion") {
   try {
      (void)registry().create("segue.gripepr", "{}");
      FAIL("no exception");
   } catch (const host::SkillNotFoundError &e) {
      CHECK(std::string(e.what()).find("did you mean 'segue.gripper'") != std::string::npos);
   }
}

TEST_CASE("evaluate checks its arguments and reports through last_error") {
   auto instance =
       registry().create("segue.gripper", R"({"targets": {"close": [1, 2]}, "target": "close"})");
   double state[2] = {0.0, 0.0};
   double out[2] = {};
   CHECK(instance->evaluate(state, 3, 0.0, 0.0, 0.01, out, 2) == SEGUE_ERR_INVALID_ARGUMENT);
   CHECK(std::string(instance->last_error()).find("expected 2") != std::string::npos);
   CHECK(instance->evaluate(state, 2, 1.5, 0.0, 0.01, out, 2) == SEGUE_ERR_INVALID_ARGUMENT);
   CHECK(std::string(instance->last_error()).find("phase") != std::string::npos);
   state[1] = std::nan("");
   CHECK(instance->evaluate(state, 2, 0.5, 0.0, 0.01, out, 2) == SEGUE_ERR_INVALID_ARGUMENT);
   CHECK(std::string(instance->last_error()).find("not finite") != std::string::npos);
   state[1] = 0.0;
   CHECK(instance->evaluate(state, 2, 0.5, 0.0, 0.01, out, 2) == SEGUE_OK);
}

TEST_CASE("descriptor checks name the problem") {
   segue_channel_t        channel{sizeof(segue_channel_t), "x", SEGUE_GEOMETRY_EUCLIDEAN, 2,
                           SEGUE_LEVEL_TARGET};
   const segue_channel_t *channels[] = {&channel};
   segue_descriptor_t     d{sizeof(segue_descriptor_t),
                        "org.example.ok",
                        "Ok",
                        "1.2.3",
                        "",
                        "",
                        "",
                        1,
                        channels,
                        nullptr,
                        nullptr};
   CHECK(host::check_descriptor(&d, true).empty());
   auto problem = [&](auto mutate) {
      segue_descriptor_t     copy = d;
      segue_channel_t        ch = channel;
      const segue_channel_t *ptrs[] = {&ch};
      copy.channels = ptrs;
      mutate(copy, ch);
      return host::check_descriptor(&copy, true);
   };
   CHECK(problem([](auto &c, auto &) { c.id = "NotReverseDns"; }).find("reverse-DNS") !=
         std::string::npos);
   CHECK(problem([](auto &c, auto &) { c.version = "1.2"; }).find("MAJOR.MINOR.PATCH") !=
         std::string::npos);
   CHECK(problem([](auto &c, auto &) { c.struct_size = 8; }).find("struct_size") !=
         std::string::npos);
   CHECK(problem([](auto &c, auto &) { c.config_schema_json = "{"; }).find("not valid JSON") !=
         std::string::npos);
   CHECK(problem([](auto &c, auto &) { c.channel_count = 0; }).find("no channels") !=
         std::string::npos);
   CHECK(problem([](auto &, auto &ch) { ch.level = 7; }).find("unknown level") !=
         std::string::npos);
   CHECK(problem([](auto &, auto &ch) {
            ch.geometry = SEGUE_GEOMETRY_UNIT_VECTOR;
            ch.dim = 4;
         }).find("dim 4 is invalid") != std::string::npos);
   CHECK(problem([](auto &, auto &ch) { ch.dim = 0; }).find("no concrete") != std::string::npos);
}

// The rules where loading and `segue check-plugin` used to disagree (one validator now).
TEST_CASE("descriptor rules: a schema is an object, versions are semver, dims at most 4096") {
   segue_channel_t        channel{sizeof(segue_channel_t), "x", SEGUE_GEOMETRY_EUCLIDEAN, 2,
                           SEGUE_LEVEL_TARGET};
   const segue_channel_t *channels[] = {&channel};
   segue_descriptor_t     d{sizeof(segue_descriptor_t),
                        "org.example.ok",
                        "Ok",
                        "1.2.3",
                        "",
                        "",
                        "",
                        1,
                        channels,
                        nullptr,
                        nullptr};
   auto                   problems = [&](auto mutate) {
      segue_descriptor_t     copy = d;
      segue_channel_t        ch = channel;
      const segue_channel_t *ptrs[] = {&ch};
      copy.channels = ptrs;
      mutate(copy, ch);
      return host::descriptor_problems(&copy, false);
   };
   auto version_ok = [&](const char *v) {
      return problems([&](auto &c, auto &) { c.version = v; }).empty();
   };
   for (const char *v : {"0.0.0", "1.2.3", "10.20.30", "1.0.0-rc.1", "1.0.0-alpha-1.0",
                         "1.0.0+build.007", "1.0.0-0.3.7+20130313144700"})
      CHECK(version_ok(v));
   for (const char *v : {"01.0.0", "1.02.0", "1.0.00", "1.0", "1.0.0.0", "v1.0.0", "1.0.0-",
                         "1.0.0+", "1.0.0-01", "1.0.0-rc..1", "1.0.0 "})
      CHECK_FALSE(version_ok(v));
   const auto leading_zero = problems([](auto &c, auto &) { c.version = "01.0.0"; });
   REQUIRE(leading_zero.size() == 1);
   CHECK_THAT(leading_zero[0], Catch::Contains("'01.0.0' is not MAJOR.MINOR.PATCH"));

   CHECK(problems([](auto &c, auto &) { c.config_schema_json = "{}"; }).empty());
   for (const char *schema : {"true", "false", "[]", "3"}) {
      const auto p = problems([&](auto &c, auto &) { c.config_schema_json = schema; });
      REQUIRE(p.size() == 1);
      CHECK_THAT(p[0], Catch::Contains("is not a JSON Schema (object)"));
   }
   CHECK(problems([](auto &c, auto &) { c.config_schema_json = R"({"examples": [1]})"; }).size() ==
         1);

   CHECK(problems([](auto &, auto &ch) { ch.dim = 4096; }).empty());
   const auto big = problems([](auto &, auto &ch) { ch.dim = 4097; });
   REQUIRE(big.size() == 1);
   CHECK_THAT(big[0], Catch::Contains("dim 4097 is implausible"));
   CHECK_THAT(host::check_descriptor(&d, false), Catch::Equals(""));

   // Every problem, in field order; loading reports the first, named by the id.
   const auto many = problems([](auto &c, auto &ch) {
      c.name = "";
      c.version = "1.0";
      ch.level = 9;
   });
   REQUIRE(many.size() == 3);
   CHECK(many[0] == "name is empty");
   CHECK_THAT(many[1], Catch::StartsWith("version '1.0'"));
   CHECK(many[2] == "channel 'x' has unknown level 9");
   segue_descriptor_t nameless = d;
   nameless.name = "";
   CHECK(host::check_descriptor(&nameless, false) == "'org.example.ok': name is empty");
   // A string of the plugin's is escaped in messages (they end up in JSON reports).
   segue_descriptor_t bad_id = d;
   bad_id.id = "org.\xff";
   CHECK_THAT(host::check_descriptor(&bad_id, false), Catch::StartsWith("id 'org.\\xff' is not"));
}

TEST_CASE("an instance descriptor must match its factory's where the factory is concrete") {
   host::SkillInfo factory;
   factory.id = "org.example.ok";
   factory.name = "Ok";
   factory.version = "1.0.0";
   factory.channels = {{"x", SEGUE_GEOMETRY_CONFIGURED, 0, SEGUE_LEVEL_TARGET},
                       {"q", SEGUE_GEOMETRY_UNIT_QUATERNION, 4, SEGUE_LEVEL_VELOCITY}};
   host::SkillInfo instance = factory;
   instance.channels[0] = {"x", SEGUE_GEOMETRY_EUCLIDEAN, 3, SEGUE_LEVEL_TARGET}; // resolved
   CHECK(host::instance_problems(instance, factory).empty());
   auto first = [&](auto mutate) {
      host::SkillInfo copy = instance;
      mutate(copy);
      const auto p = host::instance_problems(copy, factory);
      return p.empty() ? std::string() : p.front();
   };
   CHECK(first([](auto &i) { i.id = "org.example.other"; }) ==
         "instance descriptor id is 'org.example.other'");
   CHECK(first([](auto &i) { i.version = "1.0.1"; }) ==
         "instance name/version differ from the factory descriptor");
   CHECK(first([](auto &i) { i.channels.pop_back(); }) ==
         "instance descriptor has a different number of channels");
   CHECK(first([](auto &i) { i.channels[1].level = SEGUE_LEVEL_TARGET; }) ==
         "instance channel 1 ('q') contradicts the factory descriptor: level target, the factory "
         "declared velocity");
   CHECK(first([](auto &i) { i.channels[1].geometry = SEGUE_GEOMETRY_UNIT_VECTOR; }) ==
         "instance channel 1 ('q') contradicts the factory descriptor: geometry unit_vector, the "
         "factory declared unit_quaternion");
}

TEST_CASE("channel output sizes follow the level and geometry rules") {
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_EUCLIDEAN, 7, SEGUE_LEVEL_TARGET) == 7);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_EUCLIDEAN, 7, SEGUE_LEVEL_VELOCITY) == 7);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_UNIT_QUATERNION, 4, SEGUE_LEVEL_TARGET) == 4);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_UNIT_QUATERNION, 4, SEGUE_LEVEL_VELOCITY) == 3);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_UNIT_VECTOR, 2, SEGUE_LEVEL_VELOCITY) == 1);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_UNIT_VECTOR, 3, SEGUE_LEVEL_VELOCITY) == 3);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_UNIT_VECTOR, 3, SEGUE_LEVEL_TARGET) == 3);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_UNIT_QUATERNION, 3, SEGUE_LEVEL_TARGET) == 0);
   CHECK(segue_channel_output_size(SEGUE_GEOMETRY_CONFIGURED, 3, SEGUE_LEVEL_TARGET) == 0);
}
