// Prints the skill library's quality tables (docs/skills.md) on the generated families.
// usage: skills_report [--seed N] [--only ds_lpv|vmp|dmp|time|lyapunov|shapes] [--shape S]
//                      [--ds-config JSON] [--dmp-config JSON] [--diffeo-config JSON]
//                      [--demos N] [--samples N] [--skills ds_linear,ds_lpv,ds_diffeo,vmp,dmp]
//                      [--dev-seeds A B]
// The tests use seed 1; the report defaults to seed 1001, a family none of the skills was tuned
// on. --dev-seeds prints, per ds_lpv shape, the worst reproduction over seeds A..B (the
// development seeds used to choose the fit's defaults; never include 1001).
#include "counting_allocator.hpp"
#include "skill_metrics.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace segue::skills_test;

int main(int argc, char **argv) {
   FamilyOptions  o;
   std::string    only;
   nlohmann::json ds_config = nlohmann::json::object(), dmp_config = nlohmann::json::object(),
                  diffeo_config = nlohmann::json::object();
   std::string skills = "ds_linear,ds_lpv,ds_diffeo,vmp,dmp";
   unsigned    dev_first = 0, dev_last = 0;
   std::string shape;
   o.seed = 1001;
   for (int i = 1; i + 1 < argc; ++i) {
      if (std::strcmp(argv[i], "--seed") == 0)
         o.seed = unsigned(std::atoi(argv[++i]));
      else if (std::strcmp(argv[i], "--only") == 0)
         only = argv[++i];
      else if (std::strcmp(argv[i], "--ds-config") == 0)
         ds_config = nlohmann::json::parse(argv[++i]);
      else if (std::strcmp(argv[i], "--dmp-config") == 0)
         dmp_config = nlohmann::json::parse(argv[++i]);
      else if (std::strcmp(argv[i], "--shape") == 0)
         shape = argv[++i];
      else if (std::strcmp(argv[i], "--diffeo-config") == 0)
         diffeo_config = nlohmann::json::parse(argv[++i]);
      else if (std::strcmp(argv[i], "--demos") == 0)
         o.demos = std::size_t(std::atoi(argv[++i]));
      else if (std::strcmp(argv[i], "--samples") == 0)
         o.samples = std::size_t(std::atoi(argv[++i]));
      else if (std::strcmp(argv[i], "--skills") == 0)
         skills = argv[++i];
      else if (std::strcmp(argv[i], "--dev-seeds") == 0 && i + 2 < argc) {
         dev_first = unsigned(std::atoi(argv[++i]));
         dev_last = unsigned(std::atoi(argv[++i]));
      }
   }
   const auto               wanted = [&](const char *part) { return only.empty() || only == part; };
   std::vector<std::string> all = shapes_2d();
   all.insert(all.end(), shapes_3d().begin(), shapes_3d().end());
   if (!shape.empty())
      all = {shape};
   if (dev_last > 0) {
      std::printf("| ds_lpv shape | mean reproduction | worst | worst seed | worst final dist. "
                  "|\n|---|---|---|---|---|\n");
      for (const auto &s : all) {
         double   mean = 0.0, worst = 0.0, final = 0.0;
         unsigned worst_seed = 0;
         for (unsigned seed = dev_first; seed <= dev_last; ++seed) {
            FamilyOptions d = o;
            d.seed = seed;
            const auto r = measure_ds(s, d, 7, ds_config);
            mean += r.reproduction / double(dev_last - dev_first + 1);
            if (r.reproduction > worst) {
               worst = r.reproduction;
               worst_seed = seed;
            }
            final = std::max({final, r.final_demo_starts, r.final_random_starts});
         }
         std::printf("| %s | %.4f | %.4f | %u | %.2e |\n", s.c_str(), mean, worst, worst_seed,
                     final);
         std::fflush(stdout);
      }
      return 0;
   }
   std::printf("seed %u, %zu demos x %zu samples, noise %.3g, nominal duration %.2f s\n\n", o.seed,
               o.demos, o.samples, o.noise, o.duration);
   if (only == "shapes") { // issue 19: every skill on every shape (old and non-monotone)
      std::vector<std::string> every = all;
      if (shape.empty())
         every.insert(every.end(), shapes_nonmonotone().begin(), shapes_nonmonotone().end());
      const auto has = [&](const char *name) { return skills.find(name) != std::string::npos; };
      std::printf("| shape | V-increasing velocities | skill | spatial %% | timed %% | timed, own "
                  "duration %% | worst demo spatial %% | random starts converged | worst final / "
                  "size | fit s |\n|---|---|---|---|---|---|---|---|---|---|\n");
      for (const auto &s : every) {
         const auto demos = make_family(s, o);
         const auto share = quadratic_lyapunov_increase(demos).share;
         const auto row = [&](const char *skill, const DsRow &r) {
            const std::string own =
                r.timed_own < 0.0 ? "" : std::to_string(100.0 * r.timed_own).substr(0, 5);
            std::printf("| %s | %.0f %% | %s | %.2f | %.2f | %s | %.2f | %d/%d | %.1e | %.2f |\n",
                        s.c_str(), 100.0 * share, skill, 100.0 * r.spatial, 100.0 * r.timed,
                        own.c_str(), 100.0 * r.worst_spatial, r.converged, r.starts, r.worst_final,
                        r.fit_seconds);
            std::fflush(stdout);
         };
         if (has("ds_linear"))
            row("ds_linear", measure_linear(demos));
         if (has("ds_lpv"))
            row("ds_lpv", measure_velocity_ds("segue.ds_lpv", demos, ds_config));
         if (has("ds_diffeo"))
            row("ds_diffeo", measure_velocity_ds("segue.ds_diffeo", demos, diffeo_config));
         FamilyOptions fo = o;
         if (has("vmp")) {
            const auto v = measure_vmp(s, fo);
            std::printf("| %s | %.0f %% | vmp | %.2f | | %.2f | | n/a (trajectory) | | |\n",
                        s.c_str(), 100.0 * share, 100.0 * v.reproduction,
                        100.0 * v.reproduction_timed);
         }
         if (has("dmp")) {
            const auto v = measure_dmp(s, fo, dmp_config);
            std::printf("| %s | %.0f %% | dmp | %.2f | | %.2f | | new goal %.1e | | |\n", s.c_str(),
                        100.0 * share, 100.0 * v.reproduction, 100.0 * v.reproduction_timed,
                        v.goal_convergence);
         }
         std::fflush(stdout);
      }
      return 0;
   }
   if (wanted("lyapunov")) { // the generator's check: non-monotone shapes need >= 30 %
      std::printf("| shape | dim | velocities increasing the best-fit quadratic V | with P = I | "
                  "samples |\n|---|---|---|---|---|\n");
      std::vector<std::string> every = all;
      if (shape.empty())
         every.insert(every.end(), shapes_nonmonotone().begin(), shapes_nonmonotone().end());
      for (const auto &s : every) {
         const auto r = quadratic_lyapunov_increase(make_family(s, o));
         std::printf("| %s | %zu | %.1f %% | %.1f %% | %zu |\n", s.c_str(), shape_dim(s),
                     100.0 * r.share, 100.0 * r.share_identity, r.samples);
      }
   }
   if (wanted("ds_lpv")) {
      std::printf("| ds_lpv shape | dim | reproduction / size | final dist. demo starts | final "
                  "dist. 20 random starts | Vdot<0 on grid | max Vdot/V [1/s] "
                  "|\n|---|---|---|---|---|---|---|\n");
      for (const auto &s : all) {
         const auto r = measure_ds(s, o, 7, ds_config);
         std::printf("| %s | %zu | %.4f | %.2e | %.2e | %d/%d | %.3g |\n", s.c_str(), shape_dim(s),
                     r.reproduction, r.final_demo_starts, r.final_random_starts,
                     r.grid_points - r.lyapunov_violations, r.grid_points, r.lyapunov_max_rate);
      }
   }
   if (wanted("vmp")) {
      std::printf("\n| vmp shape | dim | reproduction / range (spatial) | (timed) | adaptation "
                  "error (start, goal, via) |\n|---|---|---|---|---|\n");
      for (const auto &s : all) {
         const auto r = measure_vmp(s, o);
         std::printf("| %s | %zu | %.4f | %.4f | %.2e |\n", s.c_str(), shape_dim(s), r.reproduction,
                     r.reproduction_timed, r.adaptation);
      }
   }
   if (wanted("dmp")) {
      std::printf("\n| dmp shape | dim | reproduction / size (spatial) | (timed) | new goal: final "
                  "dist. / range at 3 tau | new start error | duration adaptation error "
                  "|\n|---|---|---|---|---|---|---|\n");
      for (const auto &s : all) {
         const auto r = measure_dmp(s, o, dmp_config);
         std::printf("| %s | %zu | %.4f | %.4f | %.2e | %.1e | %.1e |\n", s.c_str(), shape_dim(s),
                     r.reproduction, r.reproduction_timed, r.goal_convergence, r.start_error,
                     r.duration_error);
      }
   }
   if (wanted("dmp")) {
      std::printf("\n| dmp quaternion family | reproduction / angle range (timed) | new start and "
                  "goal: final angle / angle at 3 tau |\n|---|---|---|\n");
      for (const auto &s : shapes_3d()) {
         const auto r = measure_dmp_quaternion(s, o);
         std::printf("| %s | %.4f | %.2e |\n", s.c_str(), r.reproduction_timed, r.goal_convergence);
      }
   }
   if (wanted("time")) {
      // Median of 20001 calls (phase sweeping 0 -> 1 and back), heap allocations counted
      // during those calls (tests/support/counting_allocator).
      std::printf("\n| skill (3-D position) | median evaluate [us] | allocations in 20001 calls "
                  "|\n|---|---|---|\n");
      const auto demos = make_family("helix", o);
      const auto row = [](const char *name, segue::host::SkillInstance &s) {
         std::vector<double> x{0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0};
         x.resize(std::size_t(s.info().state_size()));
         segue::test::allocations = 0;
         const double us =
             median_evaluate_us(s, x, 20001, [](bool on) { segue::test::counting = on; });
         std::printf("| %s | %.3f | %ld |\n", name, us, segue::test::allocations.load());
      };
      for (const char *id : {"segue.ds_lpv", "segue.ds_diffeo", "segue.vmp", "segue.dmp"}) {
         const Fitted f = fit_skill(id, "{\"dim\": 3}", demos);
         row(id, *f.skill);
      }
      auto linear = registry().create(
          "segue.ds_linear", R"({"attractor": [0.5, 0.2, 0.1], "orientation": [1, 0, 0, 0]})");
      row("segue.ds_linear (3-D position + quaternion)", *linear);
      auto gripper = registry().create("segue.gripper", R"({"targets": {"close": [0.4, 0.5, 0.6]},
                                                            "max_velocity": 1.5})");
      row("segue.gripper (3 joints)", *gripper);
   }
   return 0;
}
