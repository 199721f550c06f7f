// The many-skills task (docs/robustness.md "Many skills"): tests/catalogue/files/base.json with its
// gripper skill `open` replaced by N copies (tools/many_skills.py), N = 250, 500, 1000, 2000.
//
// BM_compose/N:  segue::compose() of that task's structure (3 quantities, 2 + N + 1 skills).
// BM_validate/N: the real `segue validate MANIFEST --quiet` in a child process (manifest, plugins,
//                skills, layout, the training samples), wall time; counter peak_MB = the child's
//                peak resident set (wait4's ru_maxrss). SEGUE=PATH measures another binary (e.g.
//                an older build: the "before" column of the docs).
// After the run a table of the medians (or plain runs) and of time(N)/time(N/2): a linear path has
// ratios near 2 (issue 15's target: validate of 1000 skills ≤ 5 s, time(2000)/time(1000) ≤ 2.5).
#include <segue/compose/blend_layout.hpp>

#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {

using segue::ChannelSpec;
using segue::Geometry;
using segue::Level;

void BM_compose(benchmark::State &state) {
   const int                              n = int(state.range(0));
   const std::vector<segue::QuantitySpec> quantities{
       {"wrist.position", Geometry::euclidean, 2},
       {"wrist.orientation", Geometry::unit_vector, 2},
       {"gripper.joints", Geometry::euclidean, 6}};
   const ChannelSpec position{"position", Geometry::euclidean, 2, Level::target, "wrist.position"};
   const ChannelSpec orientation{"orientation", Geometry::unit_vector, 2, Level::target,
                                 "wrist.orientation"};
   const ChannelSpec joints{"joints", Geometry::euclidean, 6, Level::target, "gripper.joints"};
   std::vector<segue::SkillSpec> skills{{"pick", {position, orientation}, -1},
                                        {"place", {position, orientation}, -1},
                                        {"close", {joints}, -1}};
   for (int k = 0; k < n; ++k)
      skills.push_back({"open" + std::to_string(k), {joints}, -1});
   for (auto _ : state) {
      segue::BlendLayout layout = segue::compose(quantities, skills);
      benchmark::DoNotOptimize(layout.n_z);
   }
   state.counters["n_z"] = double(segue::compose(quantities, skills).n_z);
}

// The manifest of N skills, written once per N by tools/many_skills.py.
std::string manifest(int n) {
   static std::map<int, std::string> written;
   auto                              it = written.find(n);
   if (it != written.end())
      return it->second;
   const std::string path =
       std::string(SEGUE_BENCH_WORK) + "/many_skills_" + std::to_string(n) + ".json";
   const std::string command = std::string("/usr/bin/python3 ") + SEGUE_SOURCE_DIR +
                               "/tools/many_skills.py " + std::to_string(n) + " " + path;
   if (std::system(command.c_str()) != 0)
      return {};
   return written[n] = path;
}

void BM_validate(benchmark::State &state) {
   const std::string file = manifest(int(state.range(0)));
   if (file.empty()) {
      state.SkipWithError("tools/many_skills.py failed");
      return;
   }
   const char *segue = std::getenv("SEGUE") ? std::getenv("SEGUE") : SEGUE_BINARY;
   double      peak_kb = 0.0;
   for (auto _ : state) {
      const auto  start = std::chrono::steady_clock::now();
      const pid_t child = fork();
      if (child == 0) {
         execl(segue, segue, "validate", file.c_str(), "--quiet", (char *)nullptr);
         _exit(127);
      }
      int           status = 0;
      struct rusage usage {};
      wait4(child, &status, 0, &usage);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
         state.SkipWithError("segue validate failed");
         return;
      }
      state.SetIterationTime(seconds);
      peak_kb = std::max(peak_kb, double(usage.ru_maxrss));
   }
   state.counters["peak_MB"] = peak_kb / 1024.0;
}

BENCHMARK(BM_compose)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_validate)
    ->Arg(250)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Console output plus the scaling table computed from this run's own numbers.
class ScalingReporter : public benchmark::ConsoleReporter {
 public:
   void ReportRuns(const std::vector<Run> &runs) override {
      ConsoleReporter::ReportRuns(runs);
      for (const auto &run : runs) {
         if (run.error_occurred)
            continue;
         const bool plain = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
         const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
         if (!plain && !median)
            continue;
         // compose: CPU time; validate: the child's wall time (manual time), both in ms
         const std::string name = run.run_name.str();
         times_[name] = name.rfind("BM_validate", 0) == 0 ? run.GetAdjustedRealTime()
                                                          : run.GetAdjustedCPUTime();
         const auto peak = run.counters.find("peak_MB");
         if (peak != run.counters.end())
            peak_[name] = peak->second;
      }
   }
   void Finalize() override {
      ConsoleReporter::Finalize();
      std::printf("\n%-5s %12s %9s %12s %9s %9s\n", "N", "compose_ms", "ratio", "validate_s",
                  "ratio", "peak_MB");
      for (const int n : {250, 500, 1000, 2000}) {
         const double c = get("BM_compose", n), v = get("BM_validate", n);
         const double c2 = get("BM_compose", n / 2), v2 = get("BM_validate", n / 2);
         std::printf("%-5d %12.3f %9s %12.3f %9s %9.0f\n", n, c, ratio(c, c2).c_str(), v / 1e3,
                     ratio(v, v2).c_str(), peak("BM_validate", n));
      }
   }

 private:
   static std::string ratio(double a, double b) {
      if (!(a > 0.0 && b > 0.0))
         return "-";
      char text[32];
      std::snprintf(text, sizeof text, "%.2f", a / b);
      return text;
   }
   static std::string key(const char *base, int n) {
      return std::string(base) + "/" + std::to_string(n) +
             (std::string(base) == "BM_validate" ? "/iterations:1/manual_time" : "");
   }
   double get(const char *base, int n) const {
      const auto it = times_.find(key(base, n));
      return it == times_.end() ? 0.0 : it->second;
   }
   double peak(const char *base, int n) const {
      const auto it = peak_.find(key(base, n));
      return it == peak_.end() ? 0.0 : it->second;
   }
   std::map<std::string, double> times_, peak_;
};

} // namespace

int main(int argc, char **argv) {
   benchmark::Initialize(&argc, argv);
   if (benchmark::ReportUnrecognizedArguments(argc, argv))
      return 1;
   ScalingReporter reporter;
   benchmark::RunSpecifiedBenchmarks(&reporter);
   benchmark::Shutdown();
   return 0;
}
