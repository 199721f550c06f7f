// segue::qp benchmarks on control-loop-like drifting sequences of blending QPs (Q = W, c = −Wẑ),
// bounds on every variable (2n one-sided box rows) and n/2 general inequality rows:
//    cold, warm (previous step's active set), backward (blend form) and the floor: one Cholesky
//    of W plus one Schur-complement factorization and solve of the final active set's KKT system.
// After the run a table of CPU times and warm/floor, cold/floor ratios (same run; medians with
// --benchmark_repetitions) is printed; see
// docs/performance.md for how to reproduce and read the numbers.
#include "../qp/random_qp.hpp"

#include <segue/qp/solver.hpp>

#include <Eigen/Cholesky>
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace segue::qp;

constexpr int sequence_length = 256;

struct Fixture {
   testing::DriftingSequence    seq;
   std::vector<Eigen::MatrixXd> C; // final active rows (dense), per step
   std::vector<Eigen::VectorXd> d;
   double                       mean_active = 0.0;
   double                       mean_cold_iterations = 0.0;
   double                       mean_warm_iterations = 0.0;
};

const Fixture &fixture(int n) {
   static std::map<int, Fixture> cache;
   auto                          it = cache.find(n);
   if (it != cache.end()) {
      return it->second;
   }
   Fixture         f;
   std::mt19937_64 rng(static_cast<unsigned>(1000 + n));
   f.seq = testing::drifting_sequence(rng, n, 0, n / 2, sequence_length);
   Solver s, w;
   s.prepare(f.seq.sizes);
   w.prepare(f.seq.sizes);
   std::vector<int> previous;
   for (const auto &p : f.seq.problems) {
      if (s.solve(p) != Status::optimal || w.solve(p, previous) != Status::optimal) {
         std::fprintf(stderr, "bench_qp: a benchmark problem is not optimal\n");
         std::abort();
      }
      previous.assign(w.result().active.indices.begin(), w.result().active.indices.end());
      const auto     &act = s.result().active.indices;
      const int       k = static_cast<int>(act.size());
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(k, n);
      Eigen::VectorXd d(k);
      for (int j = 0; j < k; ++j) {
         const int id = act[static_cast<std::size_t>(j)];
         if (id < n / 2) {
            C.row(j) = p.G.row(id);
            d[j] = p.h[id];
         } else if (id < n / 2 + n) {
            C(j, id - n / 2) = -1.0;
            d[j] = -p.lb[id - n / 2];
         } else {
            C(j, id - n / 2 - n) = 1.0;
            d[j] = p.ub[id - n / 2 - n];
         }
      }
      f.C.push_back(C);
      f.d.push_back(d);
      f.mean_active += k;
      f.mean_cold_iterations += s.result().iterations;
      f.mean_warm_iterations += w.result().iterations;
   }
   f.mean_active /= sequence_length;
   f.mean_cold_iterations /= sequence_length;
   f.mean_warm_iterations /= sequence_length;
   return cache.emplace(n, std::move(f)).first->second;
}

void counters(benchmark::State &state, const Fixture &f) {
   state.counters["active"] = f.mean_active;
   state.counters["cold_it"] = f.mean_cold_iterations;
   state.counters["warm_it"] = f.mean_warm_iterations;
}

void BM_qp_cold(benchmark::State &state) {
   const Fixture &f = fixture(static_cast<int>(state.range(0)));
   Solver         s;
   s.prepare(f.seq.sizes);
   std::size_t k = 0;
   for (auto _ : state) {
      benchmark::DoNotOptimize(s.solve(f.seq.problems[k]));
      k = (k + 1) % f.seq.problems.size();
   }
   counters(state, f);
}

void BM_qp_warm(benchmark::State &state) {
   const Fixture &f = fixture(static_cast<int>(state.range(0)));
   Solver         s;
   s.prepare(f.seq.sizes);
   std::vector<int> previous;
   previous.reserve(static_cast<std::size_t>(f.seq.sizes.n));
   std::size_t k = 0;
   for (auto _ : state) {
      benchmark::DoNotOptimize(s.solve(f.seq.problems[k], previous));
      previous.assign(s.result().active.indices.begin(), s.result().active.indices.end());
      // Wrapping around jumps back to step 0: the first step after it starts from a far set.
      k = (k + 1) % f.seq.problems.size();
   }
   counters(state, f);
}

// Backward (blend form) at 16 different solved steps, cycling; each call is independent.
void BM_qp_backward(benchmark::State &state) {
   const Fixture      &f = fixture(static_cast<int>(state.range(0)));
   const int           n = f.seq.sizes.n;
   std::vector<Solver> solvers(16);
   for (std::size_t i = 0; i < solvers.size(); ++i) {
      solvers[i].prepare(f.seq.sizes);
      solvers[i].solve(f.seq.problems[i * 7]);
   }
   BlendGradient g;
   g.resize(n);
   const Eigen::VectorXd dl = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
   std::size_t           k = 0;
   for (auto _ : state) {
      benchmark::DoNotOptimize(
          solvers[k].backward_blend(dl, f.seq.W[k * 7], f.seq.z_hat[k * 7], g));
      benchmark::ClobberMemory();
      k = (k + 1) % solvers.size();
   }
   counters(state, f);
}

// The floor: the final active set is known. W = LLᵀ, Y = L⁻¹Cᵀ, M = YᵀY = C W⁻¹Cᵀ = L_M L_Mᵀ,
// μ = M⁻¹(Yᵀt − d) with t = −L⁻¹c, z = L⁻ᵀ(t − Yμ). Preallocated, dynamic-size Eigen.
void BM_qp_floor(benchmark::State &state) {
   const Fixture  &f = fixture(static_cast<int>(state.range(0)));
   const int       n = f.seq.sizes.n;
   Eigen::MatrixXd L(n, n), Y(n, n), M(n, n);
   Eigen::VectorXd t(n), mu(n), z(n);
   std::size_t     k = 0;
   for (auto _ : state) {
      const auto &p = f.seq.problems[k];
      const auto &C = f.C[k];
      const int   m = static_cast<int>(C.rows());
      L = p.Q;
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L);
      t = -p.c;
      L.triangularView<Eigen::Lower>().solveInPlace(t);
      auto Ym = Y.leftCols(m);
      Ym = C.transpose();
      L.triangularView<Eigen::Lower>().solveInPlace(Ym);
      auto Mm = M.topLeftCorner(m, m);
      Mm.setZero();
      Mm.selfadjointView<Eigen::Lower>().rankUpdate(Ym.transpose());
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> lltm(Mm);
      auto                                    mum = mu.head(m);
      mum.noalias() = Ym.transpose() * t;
      mum -= f.d[k];
      lltm.solveInPlace(mum);
      z = t;
      z.noalias() -= Ym * mum;
      L.triangularView<Eigen::Lower>().transpose().solveInPlace(z);
      benchmark::DoNotOptimize(z.data());
      benchmark::ClobberMemory();
      k = (k + 1) % f.seq.problems.size();
   }
   counters(state, f);
}

BENCHMARK(BM_qp_floor)->Arg(10)->Arg(20)->Arg(40)->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_qp_cold)->Arg(10)->Arg(20)->Arg(40)->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_qp_warm)->Arg(10)->Arg(20)->Arg(40)->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_qp_backward)->Arg(10)->Arg(20)->Arg(40)->Arg(60)->Unit(benchmark::kMicrosecond);

// Console output plus a ratio table computed from this run's own numbers.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
   void ReportRuns(const std::vector<Run> &runs) override {
      ConsoleReporter::ReportRuns(runs);
      // Plain runs, or the median when --benchmark_repetitions is used.
      for (const auto &run : runs) {
         if (run.error_occurred) {
            continue;
         }
         if (run.run_type == Run::RT_Iteration && run.repetitions <= 1) {
            times_[run.run_name.str()] = run.GetAdjustedCPUTime();
         } else if (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median") {
            times_[run.run_name.str()] = run.GetAdjustedCPUTime();
         }
      }
   }
   void Finalize() override {
      ConsoleReporter::Finalize();
      std::printf("\n%-4s %10s %10s %10s %10s %11s %11s\n", "n", "floor_cpu", "cold_cpu",
                  "warm_cpu", "bwd_cpu", "cold/floor", "warm/floor");
      for (const int n : {10, 20, 40, 60}) {
         const double fl = get("BM_qp_floor", n), co = get("BM_qp_cold", n),
                      wa = get("BM_qp_warm", n), bw = get("BM_qp_backward", n);
         if (fl > 0.0) {
            std::printf("%-4d %10.2f %10.2f %10.2f %10.3f %11.2f %11.2f\n", n, fl, co, wa, bw,
                        co / fl, wa / fl);
         }
      }
   }

 private:
   double get(const char *base, int n) const {
      char name[64];
      std::snprintf(name, sizeof name, "%s/%d", base, n);
      const auto it = times_.find(name);
      return it == times_.end() ? 0.0 : it->second;
   }
   std::map<std::string, double> times_;
};

} // namespace

int main(int argc, char **argv) {
   benchmark::Initialize(&argc, argv);
   if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
      return 1;
   }
   RatioReporter reporter;
   benchmark::RunSpecifiedBenchmarks(&reporter);
   benchmark::Shutdown();
   return 0;
}
