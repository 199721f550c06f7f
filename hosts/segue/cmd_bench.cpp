// `segue bench MANIFEST --model MODEL [--steps N] [--json]`: control-step time and allocations.
#include "allocation_counter.hpp"
#include "commands.hpp"
#include "task_cli.hpp"

#include <segue/task/pipeline.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>

namespace segue::cli {

int cmd_bench(int argc, char **argv) {
   const auto args = parse_task_arguments(
       argc, argv, {"--model", "--steps", "--json", "--plugin-path", "--variables"});
   if (!args)
      return 2;
   return guarded("bench", [&] {
      auto        task = load_task(*args);
      const auto  model = task::load_model_file(args->model, task);
      auto        execution = task::make_execution(task, *model);
      auto       &executor = *execution->executor;
      const auto &m = task.manifest;
      const int   steps = args->steps > 0 ? args->steps : 20000;
      const int   per_run = m.execution.steps;

      Eigen::VectorXd q =
          Eigen::Map<const Eigen::VectorXd>(m.execution.q0.data(), long(m.execution.q0.size()));
      const Eigen::VectorXd q0 = q;
      Eigen::VectorXd       qdot(q.size());
      std::vector<double>   micros(static_cast<std::size_t>(steps));
      std::uint64_t         allocations = 0;
      int                   faults = 0;
      for (int i = 0; i < steps; ++i) {
         const int t = i % per_run;
         if (t == 0) { // replay the task from the start, outside the timed region
            q = q0;
            executor.reset();
            for (auto &instance : task.skills)
               instance->reset();
         }
         const double        phase = double(t) / double(per_run - 1);
         const std::uint64_t before = allocation_count();
         const auto          start = std::chrono::steady_clock::now();
         const auto          status = executor.step(q, phase, double(t) * m.execution.dt, qdot);
         q += m.execution.dt * qdot; // integration is part of the control step
         const auto end = std::chrono::steady_clock::now();
         allocations += allocation_count() - before;
         if (!status.ok())
            ++faults;
         micros[std::size_t(i)] = std::chrono::duration<double, std::micro>(end - start).count();
      }
      std::vector<double> sorted = micros;
      std::sort(sorted.begin(), sorted.end());
      const auto at = [&](double f) {
         return sorted[std::min(sorted.size() - 1, std::size_t(f * double(sorted.size())))];
      };
      nlohmann::ordered_json j;
      j["steps"] = steps;
      j["step_us_median"] = at(0.5);
      j["step_us_p99"] = at(0.99);
      j["step_us_max"] = sorted.back();
      j["allocations_per_step"] = double(allocations) / double(steps);
      j["faulted_steps"] = faults;
      if (args->json) {
         fmt::print("{}\n", j.dump());
      } else {
         fmt::print(
             "{}: {} control steps (skills through the plugin ABI + W(s) + QP + integration)\n",
             m.name, steps);
         fmt::print("  median {:.2f} us   p99 {:.2f} us   max {:.2f} us   allocations/step {:g}\n",
                    at(0.5), at(0.99), sorted.back(), double(allocations) / double(steps));
      }
      return faults ? 1 : 0;
   });
}

} // namespace segue::cli
