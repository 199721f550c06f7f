// Physics in the loop (hosts/segue-sim): a whole pick-and-place run in MuJoCo (400 control steps of
// 10 ms, 5 physics steps each) with the known-answer skills and a model trained in the set-up
// (samples/pick_and_place/generated_diagonal.json, seed 0). Counters: the real-time factor
// (simulated seconds per wall second, control + physics), and the medians over the run of the
// control step (Controller::step) and of the physics per control step (5 × mj_step).
#include "simulator.hpp"

#include <segue/task/dataset.hpp>
#include <segue/task/training.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

using namespace segue;

namespace {

void pick_and_place_in_mujoco(benchmark::State &state) {
   const std::string dir = SEGUE_SAMPLES_DIR "/pick_and_place";
   auto              train = task::load_task(dir + "/generated_diagonal.json");
   const auto        data = task::build_dataset(train);
   std::shared_ptr<const weights::WeightModel> model =
       task::train_task(train, data, std::uint64_t(0)).model;
   auto   task = std::make_shared<task::Task>(task::load_task(dir + "/sim_generated.json"));
   double rtf = 0, control = 0, physics = 0, runs = 0;
   bool   success = true;
   for (auto _ : state) {
      const auto out = sim::simulate(task, model);
      rtf += out.measures["real_time_factor"].get<double>();
      control += out.measures["control_step_us_median"].get<double>();
      physics += out.measures["physics_per_control_step_us_median"].get<double>();
      runs += 1;
      for (const auto &c : out.checks)
         success = success && c.pass;
   }
   state.counters["real_time_factor"] = rtf / runs;
   state.counters["control_step_us_median"] = control / runs;
   state.counters["physics_per_step_us_median"] = physics / runs;
   state.counters["success"] = success ? 1 : 0;
}
BENCHMARK(pick_and_place_in_mujoco)->Unit(benchmark::kMillisecond)->Iterations(20);

} // namespace
