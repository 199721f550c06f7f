// `segue bench MANIFEST --model MODEL [--steps N] [--json]`: control-step time and allocations.
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/conformance/alloc_counter.hpp>
#include <segue/conformance/runner.hpp>
#include <segue/task/json_reader.hpp>
#include <segue/task/pipeline.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace segue::cli {
namespace {

// Set in the re-executed process, so that it runs the benchmark instead of re-executing again.
constexpr const char *preloaded_variable = "SEGUE_BENCH_ALLOC_COUNTER";

// The heap calls of the control step are counted by the conformance suite's LD_PRELOAD shim
// (libsegue_alloc_counter.so, next to segue-check-child): bench re-executes itself with the shim
// preloaded, so that no other command runs on a replaced malloc. Returns only if there is no shim
// (a sanitizer build, or SEGUE_ALLOC_COUNTER="") or the exec failed: bench then counts nothing.
void reexecute_with_counter(int argc, char **argv) {
   if (std::getenv(preloaded_variable) != nullptr)
      return;
   const std::string shim = conformance::find_alloc_counter(conformance::find_check_child());
   if (shim.empty())
      return;
   std::string preload = shim;
   if (const char *other = std::getenv("LD_PRELOAD"); other != nullptr && *other != '\0')
      preload += std::string(":") + other;
   ::setenv("LD_PRELOAD", preload.c_str(), 1);
   ::setenv(preloaded_variable, shim.c_str(), 1);
   // main() took --verbose out (and turned --allow-unsafe-plugins into the environment).
   std::string         segue = "segue";
   std::vector<char *> args{segue.data()};
   args.insert(args.end(), argv, argv + argc);
   std::string verbose_flag = "--verbose";
   if (verbose())
      args.push_back(verbose_flag.data());
   args.push_back(nullptr);
   restore_stdout_for_exec(); // the re-executed segue claims it again (process_guard.hpp)
   ::execv("/proc/self/exe", args.data());
   redirect_stdout();
   ::unsetenv("LD_PRELOAD"); // the exec failed: go on without the shim
   ::unsetenv(preloaded_variable);
}

// Heap calls so far while the counter is enabled; 0 without the shim.
unsigned long allocation_count(const conformance::AllocCounter *counter) {
   return counter != nullptr ? counter->allocations() : 0;
}

// Step times in bounded memory, whatever the number of steps: a histogram of log-spaced bins,
// `per_decade` of them per factor 10 from 1 ns to 1000 s (each bin 0.5 % wide), plus the exact
// largest time. A percentile is the geometric centre of its bin: within 0.25 % of the exact order
// statistic.
class StepHistogram {
 public:
   void add(double micros) {
      largest_ = std::max(largest_, micros);
      ++counts_[bin(micros)];
      ++count_;
   }
   // The time below which a fraction `f` of the steps lie (as the sorted vector's element
   // floor(f · count)).
   double percentile(double f) const {
      const std::uint64_t rank = std::min(count_ - 1, std::uint64_t(f * double(count_)));
      std::uint64_t       seen = 0;
      for (std::size_t b = 0; b < counts_.size(); ++b) {
         seen += counts_[b];
         if (seen > rank)
            return std::min(largest_, centre(b));
      }
      return largest_;
   }
   double largest() const { return largest_; }

 private:
   static constexpr double      per_decade = 460.0; // bins per factor 10: 10^(1/460) = 1.005
   static constexpr double      smallest = 1e-3;    // [µs]
   static constexpr std::size_t bins = 12 * 460;    // up to 10^9 µs
   static std::size_t           bin(double micros) {
                if (!(micros > smallest))
         return 0;
      const double b = std::log10(micros / smallest) * per_decade;
                return std::min(bins - 1, std::size_t(b));
   }
   static double centre(std::size_t b) {
      return smallest * std::pow(10.0, (double(b) + 0.5) / per_decade);
   }
   std::vector<std::uint64_t> counts_ = std::vector<std::uint64_t>(bins, 0);
   std::uint64_t              count_ = 0;
   double                     largest_ = 0.0;
};

// What the timed control steps measured.
struct StepTimes {
   StepHistogram micros; // per step
   std::uint64_t allocations = 0;
   int           faults = 0; // steps whose status was not ok
};

// Runs `steps` control steps (each one executor step and its integration) and times each, replaying
// the task from its start every execution.steps steps.
StepTimes time_control_steps(task::Task                      &task,
                             exec::Executor                  &executor,
                             int                              steps,
                             const conformance::AllocCounter *counter) {
   const auto     &m = task.manifest;
   const int       per_run = m.execution.steps;
   Eigen::VectorXd q =
       Eigen::Map<const Eigen::VectorXd>(m.execution.q0.data(), long(m.execution.q0.size()));
   const Eigen::VectorXd q0 = q;
   Eigen::VectorXd       qdot(q.size());
   StepTimes             times;
   for (int i = 0; i < steps; ++i) {
      const int t = i % per_run;
      if (t == 0) { // replay the task from the start, outside the timed region
         q = q0;
         executor.reset();
         for (auto &instance : task.skills)
            instance->reset();
      }
      const double        phase = double(t) / double(per_run - 1);
      const std::uint64_t before = allocation_count(counter);
      const auto          start = std::chrono::steady_clock::now();
      const auto          status = executor.step(q, phase, double(t) * m.execution.dt, qdot);
      q += m.execution.dt * qdot; // integration is part of the control step
      const auto end = std::chrono::steady_clock::now();
      times.allocations += allocation_count(counter) - before;
      if (!status.ok())
         ++times.faults;
      times.micros.add(std::chrono::duration<double, std::micro>(end - start).count());
   }
   return times;
}

} // namespace

int cmd_bench(int argc, char **argv) {
   const auto args = parse_task_arguments(
       argc, argv, {"--model", "--steps", "--json", "--plugin-path", "--variables"});
   if (!args)
      return 2;
   reexecute_with_counter(argc, argv);
   const conformance::AllocCounter *counter = conformance::alloc_counter();
   if (counter != nullptr)
      counter->enable(1);
   return guarded("bench", [&] {
      auto                   task = load_task(*args);
      const auto             model = task::load_model_file(args->model, task);
      auto                   execution = task::make_execution(task, *model);
      const auto            &m = task.manifest;
      const int              steps = args->steps > 0 ? args->steps : 20000;
      const auto             times = time_control_steps(task, *execution->executor, steps, counter);
      const std::uint64_t    allocations = times.allocations;
      const int              faults = times.faults;
      const auto             at = [&](double f) { return times.micros.percentile(f); };
      nlohmann::ordered_json j;
      j["steps"] = steps;
      j["step_us_median"] = at(0.5);
      j["step_us_p99"] = at(0.99);
      j["step_us_max"] = times.micros.largest();
      j["allocations_per_step"] = double(allocations) / double(steps);
      j["faulted_steps"] = faults;
      if (args->json) {
         fmt::print(output(), "{}\n", task::json_text(j));
      } else {
         fmt::print(
             output(),
             "{}: {} control steps (skills through the plugin ABI + W(s) + QP + integration)\n",
             m.name, steps);
         fmt::print(output(),
                    "  median {:.2f} us   p99 {:.2f} us   max {:.2f} us   allocations/step {:g}\n",
                    at(0.5), at(0.99), times.micros.largest(), double(allocations) / double(steps));
      }
      return faults ? 1 : 0;
   });
}

} // namespace segue::cli
