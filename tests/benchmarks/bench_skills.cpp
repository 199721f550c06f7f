// Time per evaluate() call of the learned skills on a 3-D position (through SkillInstance, so
// the host's size and finiteness checks are included).
#include "skill_metrics.hpp"

#include <benchmark/benchmark.h>

using namespace segue::skills_test;

namespace {
void evaluate_skill(benchmark::State &state, const char *id, const char *config) {
   const Fitted        f = fit_skill(id, config, make_family("helix", FamilyOptions{}));
   std::vector<double> x{0.1, 0.2, 0.3}, out(3);
   double              phase = 0.0;
   for (auto _ : state) {
      phase = phase >= 1.0 ? 0.0 : phase + 1e-3;
      benchmark::DoNotOptimize(f.skill->evaluate(x.data(), 3, phase, phase, 0.01, out.data(), 3));
      benchmark::ClobberMemory();
   }
}
} // namespace

BENCHMARK_CAPTURE(evaluate_skill, ds_lpv_3d, "segue.ds_lpv", R"({"dim": 3})");
BENCHMARK_CAPTURE(evaluate_skill, ds_lpv_3d_k10, "segue.ds_lpv", R"({"dim": 3, "components": 10})");
BENCHMARK_CAPTURE(evaluate_skill, vmp_3d, "segue.vmp", R"({"dim": 3})");
BENCHMARK_CAPTURE(
    evaluate_skill,
    vmp_3d_via,
    "segue.vmp",
    R"({"dim": 3, "via_points": [{"phase": 0.3, "point": [0.1, 0.2, 0.3]}, {"phase": 0.7, "point": [0.0, 0.1, 0.2]}]})");
