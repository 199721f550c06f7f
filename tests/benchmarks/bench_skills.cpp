// Time per evaluate() call of the skills on a 3-D position (through SkillInstance, so the host's
// size and finiteness checks are included). The learned skills are fitted on the generated helix
// family (seed 1); the phase sweeps 0 -> 1 in steps of 1e-3 and jumps back to 0 (the DMP's
// backward jump is in every sweep, and `dmp_3d_random` jumps at every call).
#include "skill_metrics.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace segue::skills_test;

namespace {
// `x`: the state (3-D position first; ds_linear also takes and outputs an orientation).
void run(benchmark::State &state, segue::host::SkillInstance &skill, bool random_phase) {
   std::vector<double> x{0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0};
   x.resize(std::size_t(skill.info().state_size()));
   std::vector<double> out(std::size_t(skill.info().output_size()));
   const int           n = int(x.size()), m = int(out.size());
   std::mt19937        rng(1);
   std::vector<double> phases(4096);
   for (auto &p : phases)
      p = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
   if (skill.evaluate(x.data(), n, 0.0, 0.0, 0.01, out.data(), m) != SEGUE_OK) {
      state.SkipWithError("evaluate failed");
      return;
   }
   double      phase = 0.0;
   std::size_t i = 0;
   for (auto _ : state) {
      phase = random_phase ? phases[i++ & 4095] : (phase >= 1.0 ? 0.0 : phase + 1e-3);
      benchmark::DoNotOptimize(skill.evaluate(x.data(), n, phase, phase, 0.01, out.data(), m));
      benchmark::ClobberMemory();
   }
}

void evaluate_skill(benchmark::State &state, const char *id, const char *config) {
   const Fitted f = fit_skill(id, config, make_family("helix", FamilyOptions{}));
   run(state, *f.skill, false);
}

void evaluate_random_phase(benchmark::State &state, const char *id, const char *config) {
   const Fitted f = fit_skill(id, config, make_family("helix", FamilyOptions{}));
   run(state, *f.skill, true);
}

// Skills configured by hand (nothing to fit). ds_linear: 3-D position + quaternion channels.
void evaluate_configured(benchmark::State &state, const char *id, const char *config) {
   auto skill = registry().create(id, config);
   run(state, *skill, false);
}
} // namespace

BENCHMARK_CAPTURE(evaluate_skill, ds_lpv_3d, "segue.ds_lpv", R"({"dim": 3})");
BENCHMARK_CAPTURE(evaluate_skill, ds_lpv_3d_k10, "segue.ds_lpv", R"({"dim": 3, "components": 10})");
BENCHMARK_CAPTURE(evaluate_skill, ds_diffeo_3d, "segue.ds_diffeo", R"({"dim": 3})");
BENCHMARK_CAPTURE(evaluate_skill,
                  ds_diffeo_3d_1000,
                  "segue.ds_diffeo",
                  R"({"dim": 3, "bumps": 1000})");
BENCHMARK_CAPTURE(evaluate_skill, vmp_3d, "segue.vmp", R"({"dim": 3})");
BENCHMARK_CAPTURE(
    evaluate_skill,
    vmp_3d_via,
    "segue.vmp",
    R"({"dim": 3, "via_points": [{"phase": 0.3, "point": [0.1, 0.2, 0.3]}, {"phase": 0.7, "point": [0.0, 0.1, 0.2]}]})");
BENCHMARK_CAPTURE(evaluate_skill, dmp_3d, "segue.dmp", R"({"dim": 3})");
BENCHMARK_CAPTURE(evaluate_skill, dmp_3d_horizon3, "segue.dmp", R"({"dim": 3, "horizon": 3})");
BENCHMARK_CAPTURE(evaluate_random_phase, dmp_3d_random, "segue.dmp", R"({"dim": 3})");
BENCHMARK_CAPTURE(evaluate_configured,
                  ds_linear_3d,
                  "segue.ds_linear",
                  R"({"attractor": [0.5, 0.2, 0.1], "gain": 0.5, "orientation": [1, 0, 0, 0]})");
BENCHMARK_CAPTURE(evaluate_configured,
                  gripper_3,
                  "segue.gripper",
                  R"({"targets": {"close": [0.4, 0.5, 0.6]}, "max_velocity": 1.5})");
