// In-process skill instances (host::SkillInstance::adopt: the Python package's skills) and the code
// location of an embedding library (host::set_code_location).
#include <catch2/catch.hpp>

#include <segue/host/errors.hpp>
#include <segue/host/plugin_registry.hpp>
#include <segue/host/skill_instance.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace host = segue::host;
namespace fs = std::filesystem;

namespace {

// A skill table made in the test: out = state + phase; counts its destroy() calls and whether its
// owner was still alive then.
struct Made {
   segue_skill_t          table{};
   segue_descriptor_t     descriptor{};
   segue_channel_t        channel{};
   const segue_channel_t *channels[1] = {&channel};
   int                   *destroyed = nullptr;
   bool                  *owner_alive_at_destroy = nullptr;
   std::weak_ptr<int>     owner;
};

segue_status_t SEGUE_ABI made_reset(const segue_skill_t *, segue_error_t *) {
   return SEGUE_OK;
}
segue_status_t SEGUE_ABI made_evaluate(const segue_skill_t *,
                                       const segue_state_t *state,
                                       double               phase,
                                       double              *out,
                                       uint32_t             out_size,
                                       segue_error_t *) {
   for (uint32_t i = 0; i < out_size; ++i)
      out[i] = state->values[i] + phase;
   return SEGUE_OK;
}
const void *SEGUE_ABI made_extension(const segue_skill_t *, const char *) {
   return nullptr;
}
void SEGUE_ABI made_destroy(const segue_skill_t *self) {
   auto *m = static_cast<Made *>(self->plugin_data);
   ++*m->destroyed;
   *m->owner_alive_at_destroy = !m->owner.expired();
   delete m;
}

const segue_skill_t *
make(const char *id, int &destroyed, bool &alive, const std::shared_ptr<int> &owner) {
   auto *m = new Made;
   m->channel = {sizeof(segue_channel_t), "position", SEGUE_GEOMETRY_EUCLIDEAN, 2,
                 SEGUE_LEVEL_TARGET};
   m->descriptor.struct_size = sizeof(segue_descriptor_t);
   m->descriptor.id = id;
   m->descriptor.name = "Made";
   m->descriptor.version = "1.2.3";
   m->descriptor.channel_count = 1;
   m->descriptor.channels = m->channels;
   m->destroyed = &destroyed;
   m->owner_alive_at_destroy = &alive;
   m->owner = owner;
   m->table = {&m->descriptor, m, &made_reset, &made_evaluate, &made_extension, &made_destroy};
   return &m->table;
}

} // namespace

TEST_CASE("an in-process instance is adopted, evaluated and destroyed once, its owner after it") {
   int  destroyed = 0;
   bool alive = false;
   {
      auto owner = std::make_shared<int>(7);
      auto skill = host::SkillInstance::adopt(make("test.made", destroyed, alive, owner), owner);
      owner.reset(); // the instance keeps it
      CHECK(skill->info().id == "test.made");
      CHECK(skill->info().version == "1.2.3");
      CHECK(skill->info().library_path.empty());
      CHECK(skill->info().state_size() == 2);
      const double state[2] = {1.0, 2.0};
      double       out[2] = {};
      REQUIRE(skill->evaluate(state, 2, 0.5, 0.0, 0.01, out, 2) == SEGUE_OK);
      CHECK(out[0] == 1.5);
      CHECK(out[1] == 2.5);
      CHECK(skill->evaluate(state, 1, 0.5, 0.0, 0.01, out, 2) == SEGUE_ERR_INVALID_ARGUMENT);
      CHECK(skill->reset() == SEGUE_OK);
   }
   CHECK(destroyed == 1);
   CHECK(alive);
}

TEST_CASE("an in-process instance that breaks the ABI is refused and destroyed") {
   int  destroyed = 0;
   bool alive = false;
   auto owner = std::make_shared<int>(1);
   REQUIRE_THROWS_AS(
       host::SkillInstance::adopt(make("Not A Reverse DNS id", destroyed, alive, owner), owner),
       host::PluginError);
   CHECK(destroyed == 1);
   auto *raw = const_cast<segue_skill_t *>(make("test.made", destroyed, alive, owner));
   raw->evaluate = nullptr;
   REQUIRE_THROWS_WITH(host::SkillInstance::adopt(raw, owner),
                       Catch::Contains("NULL function pointer"));
   CHECK(destroyed == 2);
   REQUIRE_THROWS_AS(host::SkillInstance::adopt(nullptr, owner), host::PluginError);
}

TEST_CASE("an embedding library's code location gives its prefix's plugin folder") {
   const fs::path prefix = fs::temp_directory_path() / "segue_test_code_location";
   const fs::path module = prefix / "lib/python3.11/site-packages/segue/_segue.so";
   fs::create_directories(module.parent_path());
   std::ofstream(module.string()) << "";
   const std::string     plugins = (fs::canonical(prefix) / "lib/segue/plugins").string();
   host::DiscoverOptions options;
   options.use_env = false;
   options.use_build_dir = false;
   host::set_code_location({module.string(), "../../../segue/plugins"});
   const auto located = host::PluginRegistry::search_path(options);
   host::set_code_location({});
   const auto program = host::PluginRegistry::search_path(options);
   fs::remove_all(prefix);
   CHECK(std::find(located.begin(), located.end(), plugins) != located.end());
   CHECK(std::find(program.begin(), program.end(), plugins) == program.end());
}
