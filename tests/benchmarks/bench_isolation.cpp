// What process isolation costs per control step (docs/performance.md, "Isolated skills"): the
// sample's ds_mlp skills (the pick-and-place teacher's pick and place networks) evaluated in the
// host's process and in a process of their own (segue/host/isolation.hpp), one call per step, with
// the per-call time of every call kept. Rounds alternate the cases so that the machine's load
// drifts equally over them; the report gives medians and p99 over all calls, and the overhead as
// the difference of medians within this one run.
//
// usage: bench_isolation [CALLS_PER_ROUND [ROUNDS [PERIOD_US]]]   (default 2000 × 10, 0)
// PERIOD_US > 0 paces the steps as a control loop does (one step every PERIOD_US, sleeping in
// between): the processes' CPUs may then go idle between calls, as they do at 100 Hz or 1 kHz.
#include <segue/host/plugin_registry.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

using namespace segue;

namespace {

std::string config(const char *network, double gx, double gy, double ox, double oy) {
   char text[512];
   std::snprintf(text, sizeof text,
                 R"({"network_file": "%s/samples/pick_and_place/skills/%s", "goal": [%g, %g], )"
                 R"("orientation": [%g, %g]})",
                 SEGUE_SOURCE_DIR, network, gx, gy, ox, oy);
   return text;
}

struct Case {
   const char                                       *name;
   std::vector<std::unique_ptr<host::SkillInstance>> skills;
   std::vector<double>                               ns; // per step: all of the case's skills
};

double percentile(std::vector<double> v, double p) {
   std::sort(v.begin(), v.end());
   return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size())))];
}

} // namespace

int main(int argc, char **argv) {
   const int             calls = argc > 1 ? std::atoi(argv[1]) : 2000;
   const int             rounds = argc > 2 ? std::atoi(argv[2]) : 10;
   const auto            period = std::chrono::microseconds(argc > 3 ? std::atoi(argv[3]) : 0);
   host::DiscoverOptions o;
   o.paths = {SEGUE_BUILD_PLUGIN_DIR};
   o.use_env = o.use_install_dir = o.use_build_dir = false;
   const auto        registry = host::PluginRegistry::discover(o);
   const std::string pick = config("pick_ds_mlp.json", -8.5, 2.5, -1, 0);
   const std::string place = config("place_ds_mlp.json", 0.0, -9.5, 0, -1);

   host::IsolationOptions sleeping; // no watching: the host sleeps at once
   sleeping.spin_seconds = 0.0;
   const host::IsolationOptions watching; // the default

   std::vector<Case> cases(6);
   cases[0].name = "in process, 1 skill";
   cases[0].skills.push_back(registry.create("segue.ds_mlp", pick));
   cases[1].name = "isolated, 1 skill, spin_seconds 0";
   cases[1].skills.push_back(registry.create_isolated("segue.ds_mlp", pick, sleeping));
   cases[2].name = "isolated, 1 skill, default spin_seconds";
   cases[2].skills.push_back(registry.create_isolated("segue.ds_mlp", pick, watching));
   cases[3].name = "in process, 2 skills";
   cases[3].skills.push_back(registry.create("segue.ds_mlp", pick));
   cases[3].skills.push_back(registry.create("segue.ds_mlp", place));
   cases[4].name = "isolated, 2 skills, spin_seconds 0";
   cases[4].skills.push_back(registry.create_isolated("segue.ds_mlp", pick, sleeping));
   cases[4].skills.push_back(registry.create_isolated("segue.ds_mlp", place, sleeping));
   cases[5].name = "isolated, 2 skills, default spin_seconds";
   cases[5].skills.push_back(registry.create_isolated("segue.ds_mlp", pick, watching));
   cases[5].skills.push_back(registry.create_isolated("segue.ds_mlp", place, watching));

   double state[4] = {-3.0, 6.0, 0.0, 1.0}, out[4];
   int    failures = 0;
   for (int round = 0; round < rounds; ++round)
      for (auto &c : cases)
         for (int i = 0; i < calls; ++i) {
            const double s = double(i) / calls;
            state[0] = -3.0 - 5.0 * s; // the wrist moves along, so the network sees new inputs
            const auto t0 = std::chrono::steady_clock::now();
            for (auto &skill : c.skills)
               failures += skill->evaluate(state, 4, s, s * 4.0, 0.01, out, 4) != SEGUE_OK;
            c.ns.push_back(
                std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0)
                    .count());
            if (period.count() > 0)
               std::this_thread::sleep_until(t0 + period);
         }
   if (failures != 0) {
      std::fprintf(stderr, "bench_isolation: %d calls failed\n", failures);
      return 1;
   }
   std::printf("| case | median [µs] | p99 [µs] | calls |\n|---|---|---|---|\n");
   for (const auto &c : cases)
      std::printf("| %s | %.2f | %.2f | %zu |\n", c.name, percentile(c.ns, 0.5) * 1e-3,
                  percentile(c.ns, 0.99) * 1e-3, c.ns.size());
   const auto overhead = [&](int isolated, int in_process, int skills) {
      return (percentile(cases[isolated].ns, 0.5) - percentile(cases[in_process].ns, 0.5)) * 1e-3 /
             skills;
   };
   std::printf("\noverhead of isolation per skill (difference of medians): one skill %.2f µs "
               "(spin_seconds 0: %.2f µs); two skills %.2f µs (spin_seconds 0: %.2f µs)\n",
               overhead(2, 0, 1), overhead(1, 0, 1), overhead(5, 3, 2), overhead(4, 3, 2));
   return 0;
}
