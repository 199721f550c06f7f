// Prints the skill library's quality tables (docs/skills.md) on the generated families.
// usage: skills_report [--seed N]   (the tests use seed 1; the report defaults to seed 1001,
// a family none of the skills was tuned on)
#include "skill_metrics.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace segue::skills_test;

int main(int argc, char **argv) {
   FamilyOptions o;
   o.seed = 1001;
   for (int i = 1; i + 1 < argc; ++i)
      if (std::strcmp(argv[i], "--seed") == 0)
         o.seed = unsigned(std::atoi(argv[i + 1]));
   std::printf("seed %u, %zu demos x %zu samples, noise %.3g, nominal duration %.2f s\n\n", o.seed,
               o.demos, o.samples, o.noise, o.duration);
   std::printf("| ds_lpv shape | dim | reproduction / size | final dist. demo starts | final "
               "dist. 20 random starts | Vdot<0 on grid | max Vdot/V [1/s] "
               "|\n|---|---|---|---|---|---|---|\n");
   std::vector<std::string> all = shapes_2d();
   all.insert(all.end(), shapes_3d().begin(), shapes_3d().end());
   for (const auto &s : all) {
      const auto r = measure_ds(s, o);
      std::printf("| %s | %zu | %.4f | %.2e | %.2e | %d/%d | %.3g |\n", s.c_str(), shape_dim(s),
                  r.reproduction, r.final_demo_starts, r.final_random_starts,
                  r.grid_points - r.lyapunov_violations, r.grid_points, r.lyapunov_max_rate);
   }
   std::printf("\n| vmp shape | dim | reproduction / range (spatial) | (timed) | adaptation error "
               "(start, goal, via) |\n|---|---|---|---|---|\n");
   for (const auto &s : all) {
      const auto r = measure_vmp(s, o);
      std::printf("| %s | %zu | %.4f | %.4f | %.2e |\n", s.c_str(), shape_dim(s), r.reproduction,
                  r.reproduction_timed, r.adaptation);
   }
   std::printf("\n| skill (3-D position) | median evaluate [us] |\n|---|---|\n");
   const auto demos = make_family("helix", o);
   for (const char *id : {"segue.ds_lpv", "segue.vmp"}) {
      const Fitted f = fit_skill(id, "{\"dim\": 3}", demos);
      std::printf("| %s | %.3f |\n", id, median_evaluate_us(*f.skill, {0.1, 0.2, 0.3}));
   }
   return 0;
}
