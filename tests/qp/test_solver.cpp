// segue::qp::Solver against independent oracles: enumeration, KKT residuals, finite differences.
#include "oracle.hpp"
#include "random_qp.hpp"

#include <segue/qp/solver.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace segue::qp;
using namespace segue::qp::testing;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Sizes sizes_of(const RandomSpec &s) {
   return Sizes{s.n, s.n_eq, s.n_ineq, s.bounds};
}

int finite_bound_rows(const Problem &p) {
   int k = 0;
   for (int i = 0; i < p.lb.size(); ++i) {
      k += std::isfinite(p.lb[i]) ? 1 : 0;
      k += std::isfinite(p.ub[i]) ? 1 : 0;
   }
   return k;
}

RandomSpec random_spec(std::mt19937_64 &rng, int n_min, int n_max, int max_rows) {
   std::uniform_int_distribution<int>     n_dist(n_min, n_max);
   std::uniform_real_distribution<double> uniform(0.0, 1.0);
   RandomSpec                             s;
   s.n = n_dist(rng);
   s.n_eq =
       uniform(rng) < 0.5 ? std::uniform_int_distribution<int>(0, std::min(3, s.n - 1))(rng) : 0;
   s.bounds = uniform(rng) < 0.6;
   const int bound_rows = s.bounds ? std::min(2 * s.n, max_rows / 2) : 0;
   s.bound_fraction = s.bounds ? std::min(1.0, bound_rows / (2.0 * s.n)) : 0.0;
   s.n_ineq = std::uniform_int_distribution<int>(0, std::max(0, max_rows - bound_rows))(rng);
   s.cond = uniform(rng) < 0.3 ? std::pow(10.0, 3.0 + 3.0 * uniform(rng)) : 10.0;
   s.infeasible = uniform(rng) < 0.15;
   return s;
}

double max_abs_diff(const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
   return (a - b).cwiseAbs().maxCoeff();
}

} // namespace

TEST_CASE("statuses are explicit", "[qp]") {
   Solver      s;
   Problem     p;
   const Sizes sizes{3, 1, 1, true};
   p.resize(sizes);
   CHECK(s.solve(p) == Status::not_prepared);
   s.prepare(sizes);
   p.Q.setIdentity();
   p.c << 1, 2, 3;
   p.A << 1, 1, 1;
   p.b << 1;
   p.G << 1, 0, 0;
   p.h << 0.5;
   CHECK(s.solve(p) == Status::optimal);

   Problem bad = p;
   bad.c[1] = std::numeric_limits<double>::quiet_NaN();
   CHECK(s.solve(bad) == Status::non_finite_input);
   bad = p;
   bad.G(0, 2) = inf;
   CHECK(s.solve(bad) == Status::non_finite_input);
   bad = p;
   bad.lb[0] = std::numeric_limits<double>::quiet_NaN();
   CHECK(s.solve(bad) == Status::non_finite_input);
   Gradient g;
   g.resize(sizes);
   CHECK(s.backward(Eigen::VectorXd::Ones(3), g) == Status::not_prepared);

   // A zero-weight skill: Q semidefinite.
   bad = p;
   bad.Q(2, 2) = 0.0;
   CHECK(s.solve(bad) == Status::not_convex);
   bad.Q.setOnes(); // rank one
   CHECK(s.solve(bad) == Status::not_convex);
   bad.Q = -Eigen::MatrixXd::Identity(3, 3);
   CHECK(s.solve(bad) == Status::not_convex);

   // Equalities: duplicate row.
   Solver      s2;
   const Sizes sizes2{3, 2, 0, false};
   s2.prepare(sizes2);
   Problem p2;
   p2.resize(sizes2);
   p2.Q.setIdentity();
   p2.A << 1, 2, 3, 2, 4, 6;
   p2.b << 1, 3;
   CHECK(s2.solve(p2) == Status::dependent_rows);

   // Box with lb > ub and contradictory rows.
   bad = p;
   bad.lb[1] = 2.0;
   bad.ub[1] = 1.0;
   CHECK(s.solve(bad) == Status::infeasible);
   bad = p;
   bad.lb.setConstant(1.0); // sum z = 1 with z ≥ 1
   CHECK(s.solve(bad) == Status::infeasible);
   CHECK(std::string(to_string(Status::not_convex)).find("positive definite") != std::string::npos);

   // Wrong problem sizes.
   Problem wrong;
   wrong.resize(Sizes{4, 1, 1, true});
   CHECK(s.solve(wrong) == Status::not_prepared);

   // Iteration limit.
   std::mt19937_64 rng(1);
   RandomSpec      spec;
   spec.n = 10;
   spec.n_ineq = 10;
   spec.bounds = true;
   const Problem big = random_problem(rng, spec);
   Options       o;
   Solver        s3;
   s3.prepare(sizes_of(spec), o);
   REQUIRE(s3.solve(big) == Status::optimal);
   REQUIRE(s3.result().iterations > 2);
   o.max_iterations = 2;
   s3.prepare(sizes_of(spec), o);
   CHECK(s3.solve(big) == Status::iteration_limit);
   CHECK(s3.result().z.allFinite());
}

TEST_CASE("small random problems match exhaustive enumeration", "[qp]") {
   std::mt19937_64 rng(1234);
   int             solved = 0, infeasible = 0, active_total = 0;
   for (int trial = 0; trial < 2500; ++trial) {
      const RandomSpec spec = random_spec(rng, 2, trial < 2000 ? 12 : 60, 10);
      const Problem    p = random_problem(rng, spec);
      if (p.G.rows() + finite_bound_rows(p) > 10) {
         continue;
      }
      Solver s;
      s.prepare(sizes_of(spec));
      const Status st = s.solve(p);
      const auto   oracle = enumerate_optimum(p);
      INFO("trial " << trial << " n " << spec.n << " eq " << spec.n_eq << " ineq " << spec.n_ineq
                    << " cond " << spec.cond << " status " << to_string(st));
      if (!oracle) {
         CHECK(st == Status::infeasible);
         ++infeasible;
         continue;
      }
      REQUIRE(st == Status::optimal);
      const double scale = 1.0 + oracle->cwiseAbs().maxCoeff();
      CHECK(max_abs_diff(s.result().z, *oracle) <= 1e-8 * scale);
      const KktResiduals k = kkt_residuals(p, s.result());
      CHECK(k.primal <= 1e-9);
      CHECK(k.dual <= 1e-12);
      CHECK(k.complementarity <= 1e-9);
      CHECK(k.stationarity <= 1e-9);
      active_total += static_cast<int>(s.result().active.indices.size());
      ++solved;
   }
   CHECK(solved > 1500);
   CHECK(infeasible > 200);
   CHECK(active_total > 2 * solved); // the problems are not trivially unconstrained
}

TEST_CASE("larger random problems satisfy the KKT conditions", "[qp]") {
   std::mt19937_64 rng(99);
   int             infeasible = 0, solved = 0;
   for (int trial = 0; trial < 800; ++trial) {
      RandomSpec spec = random_spec(rng, 10, 60, 200);
      spec.bound_fraction = 1.0;
      const Problem p = random_problem(rng, spec);
      Solver        s;
      s.prepare(sizes_of(spec));
      const Status st = s.solve(p);
      INFO("trial " << trial << " n " << spec.n << " eq " << spec.n_eq << " ineq " << spec.n_ineq
                    << " cond " << spec.cond << " status " << to_string(st));
      if (spec.infeasible && (spec.n_ineq >= 2 || spec.bounds)) {
         CHECK(st == Status::infeasible);
         ++infeasible;
         continue;
      }
      REQUIRE(st == Status::optimal);
      const KktResiduals k = kkt_residuals(p, s.result());
      CHECK(k.primal <= 1e-9);
      CHECK(k.dual <= 1e-12);
      CHECK(k.complementarity <= 1e-9);
      CHECK(k.stationarity <= 1e-9);
      ++solved;
   }
   CHECK(solved > 500);
   CHECK(infeasible > 50);
}

TEST_CASE("warm start reaches the cold-start optimum from any active set", "[qp][warm]") {
   std::mt19937_64 rng(7);
   for (int trial = 0; trial < 400; ++trial) {
      RandomSpec spec = random_spec(rng, 2, 40, 80);
      spec.infeasible = false;
      const Problem p = random_problem(rng, spec);
      Solver        cold, warm;
      cold.prepare(sizes_of(spec));
      warm.prepare(sizes_of(spec));
      REQUIRE(cold.solve(p) == Status::optimal);
      const std::vector<int> exact(cold.result().active.indices.begin(),
                                   cold.result().active.indices.end());
      INFO("trial " << trial << " n " << spec.n);
      REQUIRE(warm.solve(p, exact) == Status::optimal);
      CHECK(max_abs_diff(warm.result().z, cold.result().z) <= 1e-9 * (1 + cold.result().z.norm()));
      CHECK(warm.result().iterations == 0);

      // A corrupted set: half the exact rows, random other rows, garbage and duplicates.
      const int        m_total = spec.n_eq + spec.n_ineq + 2 * spec.n;
      std::vector<int> noisy;
      for (std::size_t i = 0; i < exact.size(); i += 2) {
         noisy.push_back(exact[i]);
      }
      std::uniform_int_distribution<int> any(-3, m_total + 3);
      for (int i = 0; i < spec.n / 2 + 1; ++i) {
         noisy.push_back(any(rng));
      }
      noisy.push_back(noisy.front());
      REQUIRE(warm.solve(p, noisy) == Status::optimal);
      CHECK(max_abs_diff(warm.result().z, cold.result().z) <= 1e-9 * (1 + cold.result().z.norm()));
      const KktResiduals k = kkt_residuals(p, warm.result());
      CHECK(k.primal <= 1e-9);
      CHECK(k.stationarity <= 1e-9);
   }
}

TEST_CASE("warm start on slowly drifting sequences takes at most 2 iterations on average",
          "[qp][warm]") {
   std::mt19937_64 rng(42);
   for (const int n : {10, 20, 40}) {
      const auto seq = drifting_sequence(rng, n, n / 4, n / 2, 200);
      Solver     cold, warm;
      cold.prepare(seq.sizes);
      warm.prepare(seq.sizes);
      std::vector<int> previous;
      long             warm_iterations = 0, cold_iterations = 0, active = 0;
      for (const auto &p : seq.problems) {
         REQUIRE(cold.solve(p) == Status::optimal);
         REQUIRE(warm.solve(p, previous) == Status::optimal);
         CHECK(max_abs_diff(warm.result().z, cold.result().z) <=
               1e-9 * (1 + cold.result().z.norm()));
         warm_iterations += warm.result().iterations;
         cold_iterations += cold.result().iterations;
         active += static_cast<long>(cold.result().active.indices.size());
         previous.assign(warm.result().active.indices.begin(), warm.result().active.indices.end());
      }
      const double steps = static_cast<double>(seq.problems.size());
      INFO("n " << n << " warm " << warm_iterations / steps << " cold " << cold_iterations / steps
                << " active " << active / steps);
      CHECK(warm_iterations / steps <= 2.0);
      CHECK(cold_iterations / steps >
            3.0); // so that a silent cold start would fail the check above
   }
}

namespace {

// Central differences of ℓ(z*(data)) = wᵀz* for one scalar entry reached through `entry`.
template <class Entry>
double central_difference(Solver &s, Problem p, const Eigen::VectorXd &wl, Entry entry, double h) {
   const double x = entry(p);
   entry(p) = x + h;
   REQUIRE(s.solve(p) == Status::optimal);
   const double up = wl.dot(s.result().z);
   entry(p) = x - h;
   REQUIRE(s.solve(p) == Status::optimal);
   const double down = wl.dot(s.result().z);
   return (up - down) / (2 * h);
}

// True when the active set is stable under perturbations of size ~1e-6 (strict complementarity
// with margin): no weakly active or nearly active rows.
bool nondegenerate(const Problem &p, const Result &r, double margin) {
   for (int i = 0; i < p.G.rows(); ++i) {
      const double slack = p.h[i] - p.G.row(i).dot(r.z);
      if (r.lambda_ineq[i] < margin && slack < margin) {
         return false;
      }
   }
   for (int i = 0; i < p.lb.size(); ++i) {
      if (r.lambda_lb[i] < margin && r.z[i] - p.lb[i] < margin) {
         return false;
      }
      if (r.lambda_ub[i] < margin && p.ub[i] - r.z[i] < margin) {
         return false;
      }
   }
   return true;
}

double rel_err(const Eigen::VectorXd &fd, const Eigen::VectorXd &an) {
   return (fd - an).cwiseAbs().maxCoeff() / std::max(1.0, an.cwiseAbs().maxCoeff());
}

} // namespace

TEST_CASE("gradients match central finite differences", "[qp][backward]") {
   std::mt19937_64 rng(2024);
   int             tested = 0, with_active = 0;
   for (int trial = 0; trial < 80 && tested < 40; ++trial) {
      RandomSpec spec;
      spec.n = std::array<int, 4>{3, 6, 12, 20}[static_cast<std::size_t>(trial % 4)];
      spec.n_eq = trial % 3 == 0 ? 0 : std::min(2, spec.n - 1);
      spec.n_ineq = spec.n / 2 + 1;
      spec.bounds = trial % 2 == 0;
      spec.cond = 30.0;
      const Problem p = random_problem(rng, spec);
      Solver        s;
      s.prepare(sizes_of(spec));
      REQUIRE(s.solve(p) == Status::optimal);
      if (!nondegenerate(p, s.result(), 1e-4)) {
         continue;
      }
      ++tested;
      with_active += s.result().active.indices.size() > static_cast<std::size_t>(spec.n_eq) ? 1 : 0;
      Eigen::VectorXd wl = Eigen::VectorXd::Random(spec.n);
      Gradient        g;
      g.resize(sizes_of(spec));
      REQUIRE(s.backward(wl, g) == Status::optimal);
      const Eigen::MatrixXd dQ = g.dQ;
      const Eigen::VectorXd dc = g.dc, db = g.db, dh = g.dh, dlb = g.dlb, dub = g.dub;
      CHECK((dQ - dQ.transpose()).cwiseAbs().maxCoeff() <= 1e-14 * (1 + dQ.cwiseAbs().maxCoeff()));

      const double h = 1e-6;
      Solver       fd;
      fd.prepare(sizes_of(spec));
      Eigen::VectorXd num(spec.n);
      for (int i = 0; i < spec.n; ++i) {
         num[i] = central_difference(
             fd, p, wl, [i](Problem &q) -> double & { return q.c[i]; }, h);
      }
      CHECK(rel_err(num, dc) <= 1e-6);
      num.resize(spec.n_eq);
      for (int i = 0; i < spec.n_eq; ++i) {
         num[i] = central_difference(
             fd, p, wl, [i](Problem &q) -> double & { return q.b[i]; }, h);
      }
      if (spec.n_eq > 0) {
         CHECK(rel_err(num, db) <= 1e-6);
      }
      num.resize(spec.n_ineq);
      for (int i = 0; i < spec.n_ineq; ++i) {
         num[i] = central_difference(
             fd, p, wl, [i](Problem &q) -> double & { return q.h[i]; }, h);
      }
      CHECK(rel_err(num, dh) <= 1e-6);
      if (spec.bounds) {
         num.resize(spec.n);
         for (int i = 0; i < spec.n; ++i) {
            num[i] = central_difference(
                fd, p, wl, [i](Problem &q) -> double & { return q.lb[i]; }, h);
         }
         CHECK(rel_err(num, dlb) <= 1e-6);
         for (int i = 0; i < spec.n; ++i) {
            num[i] = central_difference(
                fd, p, wl, [i](Problem &q) -> double & { return q.ub[i]; }, h);
         }
         CHECK(rel_err(num, dub) <= 1e-6);
      }
      // Symmetric perturbation Q_ij = Q_ji += h changes ℓ by (dQ_ij + dQ_ji)·h.
      Eigen::VectorXd num_q(spec.n * (spec.n + 1) / 2), an_q(num_q.size());
      int             k = 0;
      for (int i = 0; i < spec.n; ++i) {
         for (int j = 0; j <= i; ++j, ++k) {
            Problem up = p, down = p;
            up.Q(i, j) += h;
            down.Q(i, j) -= h;
            if (i != j) {
               up.Q(j, i) += h;
               down.Q(j, i) -= h;
            }
            REQUIRE(fd.solve(up) == Status::optimal);
            const double lu = wl.dot(fd.result().z);
            REQUIRE(fd.solve(down) == Status::optimal);
            const double ld = wl.dot(fd.result().z);
            num_q[k] = (lu - ld) / (2 * h);
            an_q[k] = i == j ? dQ(i, i) : dQ(i, j) + dQ(j, i);
         }
      }
      CHECK(rel_err(num_q, an_q) <= 1e-6);
   }
   CHECK(tested >= 20);
   CHECK(with_active >= tested / 2);
}

TEST_CASE("blend gradients match central finite differences", "[qp][backward]") {
   std::mt19937_64 rng(5);
   int             tested = 0;
   for (int trial = 0; trial < 40 && tested < 12; ++trial) {
      const int   n = std::array<int, 3>{4, 10, 20}[static_cast<std::size_t>(trial % 3)];
      const auto  seq = drifting_sequence(rng, n, n / 4, n / 2, 1);
      const auto &W = seq.W[0];
      const auto &zh = seq.z_hat[0];
      Solver      s;
      s.prepare(seq.sizes);
      REQUIRE(s.solve(seq.problems[0]) == Status::optimal);
      if (!nondegenerate(seq.problems[0], s.result(), 1e-4)) {
         continue;
      }
      ++tested;
      const Eigen::VectorXd wl = Eigen::VectorXd::Random(n);
      BlendGradient         g;
      g.resize(n);
      REQUIRE(s.backward_blend(wl, W, zh, g) == Status::optimal);
      const BlendGradient an = g;

      auto loss = [&](const Eigen::MatrixXd &Wp, const Eigen::VectorXd &zp) {
         Problem p = seq.problems[0];
         p.Q = Wp;
         p.c = -Wp * zp;
         Solver f;
         f.prepare(seq.sizes);
         REQUIRE(f.solve(p) == Status::optimal);
         return wl.dot(f.result().z);
      };
      const double    h = 1e-6;
      Eigen::VectorXd num(n);
      for (int i = 0; i < n; ++i) {
         Eigen::VectorXd up = zh, down = zh;
         up[i] += h;
         down[i] -= h;
         num[i] = (loss(W, up) - loss(W, down)) / (2 * h);
      }
      CHECK(rel_err(num, an.dz_hat) <= 1e-6);
      Eigen::VectorXd num_w(n * (n + 1) / 2), an_w(num_w.size());
      int             k = 0;
      for (int i = 0; i < n; ++i) {
         for (int j = 0; j <= i; ++j, ++k) {
            Eigen::MatrixXd up = W, down = W;
            up(i, j) += h;
            down(i, j) -= h;
            if (i != j) {
               up(j, i) += h;
               down(j, i) -= h;
            }
            num_w[k] = (loss(up, zh) - loss(down, zh)) / (2 * h);
            an_w[k] = i == j ? an.dW(i, i) : an.dW(i, j) + an.dW(j, i);
         }
      }
      CHECK(rel_err(num_w, an_w) <= 1e-6);

      // Consistency with the general form: dW = dQ + chain through c = −Wẑ.
      Gradient gg;
      gg.resize(seq.sizes);
      REQUIRE(s.backward(wl, gg) == Status::optimal);
      const Eigen::MatrixXd dW = gg.dQ - 0.5 * (gg.dc * zh.transpose() + zh * gg.dc.transpose());
      CHECK((dW - an.dW).cwiseAbs().maxCoeff() <= 1e-12 * (1 + an.dW.cwiseAbs().maxCoeff()));
      CHECK((-W * gg.dc - an.dz_hat).cwiseAbs().maxCoeff() <= 1e-12 * (1 + an.dz_hat.norm()));
   }
   CHECK(tested >= 6);
}

TEST_CASE("weakly active rows are treated as inactive by backward", "[qp][backward]") {
   std::mt19937_64 rng(11);
   int             weak_seen = 0;
   // Round-off multipliers of a tight λ = 0 row reach ~1e-11 when the working set is nearly
   // dependent; 1e-9 (not the default 1e-12) classifies all of them as weak.
   Options options;
   options.active_tol = 1e-9;
   for (int trial = 0; trial < 200; ++trial) {
      RandomSpec spec;
      spec.n = 8 + trial % 10;
      spec.n_eq = 1;
      spec.n_ineq = spec.n;
      spec.bounds = true;
      Problem p = random_problem(rng, spec);
      Solver  cold;
      cold.prepare(sizes_of(spec), options);
      REQUIRE(cold.solve(p) == Status::optimal);
      // Make an inactive general row tight at z*: z* stays optimal, the row has λ = 0.
      int row = -1;
      for (int i = 0; i < spec.n_ineq; ++i) {
         if (cold.result().lambda_ineq[i] == 0.0) {
            row = i;
            break;
         }
      }
      // With a vertex solution the extra tight row breaks LICQ instead of being weakly active.
      if (row < 0 || static_cast<int>(cold.result().active.indices.size()) >= spec.n) {
         continue;
      }
      p.h[row] = p.G.row(row).dot(cold.result().z);
      REQUIRE(cold.solve(p) == Status::optimal);
      std::vector<int> seed(cold.result().active.indices.begin(),
                            cold.result().active.indices.end());
      seed.insert(seed.begin() + spec.n_eq, spec.n_eq + row);
      Solver warm;
      warm.prepare(sizes_of(spec), options);
      REQUIRE(warm.solve(p, seed) == Status::optimal);
      const auto &act = warm.result().active.indices;
      if (std::find(act.begin(), act.end(), spec.n_eq + row) == act.end() ||
          std::find(cold.result().active.indices.begin(), cold.result().active.indices.end(),
                    spec.n_eq + row) != cold.result().active.indices.end()) {
         continue;
      }
      ++weak_seen;
      const Eigen::VectorXd wl = Eigen::VectorXd::Random(spec.n);
      Gradient              gc, gw;
      gc.resize(sizes_of(spec));
      gw.resize(sizes_of(spec));
      REQUIRE(cold.backward(wl, gc) == Status::optimal);
      REQUIRE(warm.backward(wl, gw) == Status::optimal);
      INFO("lambda " << warm.result().lambda_ineq[row] << " active " << act.size() << " cold "
                     << cold.result().active.indices.size());
      CHECK(gw.dh[row] == 0.0);
      CHECK(rel_err(gw.dc, gc.dc) <= 1e-10);
      CHECK(rel_err(gw.dh, gc.dh) <= 1e-10);
      CHECK(rel_err(gw.dlb, gc.dlb) <= 1e-10);
      CHECK(rel_err(gw.dub, gc.dub) <= 1e-10);
      CHECK(rel_err(gw.db, gc.db) <= 1e-10);
   }
   CHECK(weak_seen >= 10);
}

TEST_CASE("warm start edge cases", "[qp][warm]") {
   // An equality that depends on a warm bound (z0 = 0.5 and z0 ≤ 0.5): the solver must fall back to
   // factorizing without the seeded bounds instead of reporting dependent rows.
   const Sizes sizes{3, 1, 0, true};
   Problem     p;
   p.resize(sizes);
   p.Q.setIdentity();
   p.c << -2, -2, -2;
   p.A << 1, 0, 0;
   p.b << 0.5;
   p.lb.setConstant(-1);
   p.ub.setConstant(0.5);
   Solver cold, warm;
   cold.prepare(sizes);
   warm.prepare(sizes);
   REQUIRE(cold.solve(p) == Status::optimal);
   const int        ub0 = 1 + 0 + 3 + 0;                    // n_eq + n_ineq + n + variable 0
   std::vector<int> seed{ub0, 1 + 3 + 1, 1 + 3 + 2, 1 + 1}; // ub0, ub1, ub2 and lb1
   REQUIRE(warm.solve(p, seed) == Status::optimal);
   CHECK(max_abs_diff(warm.result().z, cold.result().z) <= 1e-12);
   CHECK(max_abs_diff(warm.result().z, Eigen::Vector3d(0.5, 0.5, 0.5)) <= 1e-12);
   CHECK(warm.result().lambda_eq[0] == Approx(1.5));

   // lb = ub (a fixed variable) and every index given twice, plus both bounds of one variable.
   p.lb[2] = 0.25;
   p.ub[2] = 0.25;
   REQUIRE(cold.solve(p) == Status::optimal);
   seed = {1 + 2, 1 + 3 + 2, 1 + 3 + 2, 1 + 2, 0, 0, -1, 99};
   REQUIRE(warm.solve(p, seed) == Status::optimal);
   CHECK(max_abs_diff(warm.result().z, cold.result().z) <= 1e-12);
   CHECK(warm.result().z[2] == Approx(0.25));

   // Warm start after a change of status: a previous infeasible problem's (empty) set.
   Problem bad = p;
   bad.lb[1] = 2.0;
   CHECK(warm.solve(bad, seed) == Status::infeasible);
   REQUIRE(warm.solve(p, warm.result().active.indices) == Status::optimal);
   CHECK(max_abs_diff(warm.result().z, cold.result().z) <= 1e-12);
}
