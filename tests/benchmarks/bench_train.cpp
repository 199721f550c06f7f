// Training and evaluation cost of the weight models on a pick-and-place-shaped layout (n_z = 18,
// 4 skills, 2 groups) with 399 synthetic samples, the reference's schedule (batches of 100).
#include "fixtures.hpp"

#include "segue/train/trainer.hpp"
#include "segue/weights/weights.hpp"

#include <benchmark/benchmark.h>

#include <chrono>

using namespace segue;
using namespace segue::weights;

namespace {

const BlendLayout &layout() {
   static const BlendLayout l = learn_test::pickplace_layout();
   return l;
}

const std::vector<train::Sample> &samples(int N) {
   static const auto s399 = learn_test::synthetic_samples(layout(), 399, 1);
   static const auto s100 = learn_test::synthetic_samples(layout(), 100, 2);
   return N == 399 ? s399 : s100;
}

DiagonalWeights trained_diagonal() {
   DiagonalWeights     model(layout(), {}, 1);
   train::TrainOptions options;
   options.epochs = 200;
   segue::train::train(model, layout(), samples(399), options);
   return model;
}

// One Adam step on a batch of 100 = one epoch over 100 samples; 200 of them per iteration so the
// one-off set-up (workspace, data precomputation) is amortised. Reported: time per step.
void train_steps(benchmark::State &state,
                 WeightModel      &model,
                 train::Loss       loss,
                 train::SolverPath path) {
   train::TrainOptions options;
   options.epochs = 200;
   options.loss = loss;
   options.solver = path;
   for (auto _ : state) {
      auto m = model.clone();
      benchmark::DoNotOptimize(segue::train::train(*m, layout(), samples(100), options));
   }
   // Seconds per step (kIsRate | kInvert on the step count).
   state.counters["s_per_step"] =
       benchmark::Counter(double(state.iterations() * options.epochs),
                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_TrainStepDiagonal(benchmark::State &state) {
   DiagonalWeights model(layout(), {}, 1);
   train_steps(state, model, train::Loss::paper, train::SolverPath::closed_form);
}
BENCHMARK(BM_TrainStepDiagonal)->Unit(benchmark::kMillisecond);

void BM_TrainStepDiagonalReferenceLoss(benchmark::State &state) {
   DiagonalWeights model(layout(), {}, 1);
   train_steps(state, model, train::Loss::reference, train::SolverPath::closed_form);
}
BENCHMARK(BM_TrainStepDiagonalReferenceLoss)->Unit(benchmark::kMillisecond);

void BM_TrainStepDiagonalQp(benchmark::State &state) {
   DiagonalWeights model(layout(), {}, 1);
   train_steps(state, model, train::Loss::paper, train::SolverPath::qp);
}
BENCHMARK(BM_TrainStepDiagonalQp)->Unit(benchmark::kMillisecond);

void BM_TrainStepFull(benchmark::State &state) {
   FullWeights model(trained_diagonal(), {}, 2);
   train_steps(state, model, train::Loss::paper, train::SolverPath::closed_form);
}
BENCHMARK(BM_TrainStepFull)->Unit(benchmark::kMillisecond);

void BM_TrainStepFullReferenceLossQp(benchmark::State &state) {
   FullWeights model(trained_diagonal(), {}, 2);
   train_steps(state, model, train::Loss::reference, train::SolverPath::qp);
}
BENCHMARK(BM_TrainStepFullReferenceLossQp)->Unit(benchmark::kMillisecond);

// The reference schedule: 2000 epochs × 4 batches of 100 over 399 samples, measured once.
void BM_Train2000EpochsDiagonal(benchmark::State &state) {
   for (auto _ : state) {
      DiagonalWeights     model(layout(), {}, 1);
      train::TrainOptions options;
      benchmark::DoNotOptimize(segue::train::train(model, layout(), samples(399), options));
   }
}
BENCHMARK(BM_Train2000EpochsDiagonal)->Iterations(1)->Unit(benchmark::kSecond);

void BM_Train2000EpochsDiagonalThenFull(benchmark::State &state) {
   for (auto _ : state) {
      DiagonalWeights     model(layout(), {}, 1);
      train::TrainOptions options;
      segue::train::train(model, layout(), samples(399), options);
      FullWeights full(model, {}, 2);
      benchmark::DoNotOptimize(segue::train::train(full, layout(), samples(399), options));
   }
}
BENCHMARK(BM_Train2000EpochsDiagonalThenFull)->Iterations(1)->Unit(benchmark::kSecond);

// One full-W step (paper loss, closed form) on the pouring sample's shape, n_z = 34, batch 256 as
// samples/pouring trains it; range(0): 0 = every skill pair coupled, 1 = coupling within groups.
// Random samples: the cost does not depend on the data.
void BM_TrainStepFullPouring(benchmark::State &state) {
   static const BlendLayout   pouring = learn_test::pouring_layout();
   std::vector<train::Sample> data(1024);
   Random                     random(5);
   for (int t = 0; t < int(data.size()); ++t) {
      data[t].phase = t / 1023.0;
      data[t].z_hat = Eigen::VectorXd::NullaryExpr(pouring.n_z, [&] { return random.normal(); });
      data[t].z_tilde = data[t].z_hat + 0.1 * Eigen::VectorXd::NullaryExpr(
                                                  pouring.n_z, [&] { return random.normal(); });
   }
   FullOptions full_options;
   full_options.coupling = state.range(0) == 1 ? Coupling::groups : Coupling::all;
   const FullWeights   model(DiagonalWeights(pouring, {}, 1), full_options, 2);
   train::TrainOptions options;
   options.epochs = 10;
   options.batch_size = 256;
   for (auto _ : state) {
      auto m = model.clone();
      benchmark::DoNotOptimize(segue::train::train(*m, pouring, data, options));
   }
   state.counters["s_per_step"] =
       benchmark::Counter(double(state.iterations() * options.epochs * 4),
                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrainStepFullPouring)
    ->ArgName("groups")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The executor's per-step cost: W(s) for one phase.
void BM_EvaluateDiagonal(benchmark::State &state) {
   DiagonalWeights model(layout(), {}, 1);
   auto            ws = model.make_workspace();
   Eigen::MatrixXd W(18, 18);
   double          s = 0.0;
   for (auto _ : state) {
      model.evaluate(s, W, *ws);
      benchmark::DoNotOptimize(W.data());
      s = s < 1.0 ? s + 1e-3 : 0.0;
   }
}
BENCHMARK(BM_EvaluateDiagonal);

void BM_EvaluateFull(benchmark::State &state) {
   FullWeights     model(DiagonalWeights(layout(), {}, 1), {}, 2);
   auto            ws = model.make_workspace();
   Eigen::MatrixXd W(18, 18);
   double          s = 0.0;
   for (auto _ : state) {
      model.evaluate(s, W, *ws);
      benchmark::DoNotOptimize(W.data());
      s = s < 1.0 ? s + 1e-3 : 0.0;
   }
}
BENCHMARK(BM_EvaluateFull);

} // namespace

BENCHMARK_MAIN();
