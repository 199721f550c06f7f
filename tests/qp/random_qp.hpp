// Random and slowly drifting QPs for the solver tests and benchmarks
// (tests/benchmarks/bench_qp.cpp).
#pragma once

#include <segue/qp/solver.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>

namespace segue::qp::testing {

struct RandomSpec {
   int    n = 4;
   int    n_eq = 0;
   int    n_ineq = 0;
   bool   bounds = false;
   double bound_fraction = 1.0; // share of variables with finite lower and upper bounds
   double cond = 10.0;          // condition number of Q
   bool   infeasible = false;
};

inline Eigen::MatrixXd random_spd(std::mt19937_64 &rng, int n, double cond) {
   std::normal_distribution<double> normal;
   Eigen::MatrixXd                  M(n, n);
   for (int i = 0; i < n * n; ++i) {
      M.data()[i] = normal(rng);
   }
   const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
   const Eigen::MatrixXd                       U = qr.householderQ();
   Eigen::VectorXd                             eig(n);
   for (int i = 0; i < n; ++i) {
      const double s = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
      eig[i] = std::pow(cond, -s);
   }
   Eigen::MatrixXd Q = U * eig.asDiagonal() * U.transpose();
   return 0.5 * (Q + Q.transpose());
}

// A problem whose feasible set contains z_feas (unless spec.infeasible) and whose unconstrained
// minimum lies well outside it, so that many rows become active.
inline Problem random_problem(std::mt19937_64 &rng, const RandomSpec &spec) {
   const Sizes sizes{spec.n, spec.n_eq, spec.n_ineq, spec.bounds};
   Problem     p;
   p.resize(sizes);
   std::normal_distribution<double>       normal;
   std::uniform_real_distribution<double> uniform(0.0, 1.0);
   const int                              n = spec.n;
   p.Q = random_spd(rng, n, spec.cond);
   Eigen::VectorXd z_feas(n), z_target(n);
   for (int i = 0; i < n; ++i) {
      z_feas[i] = normal(rng);
      z_target[i] = z_feas[i] + 2.0 * normal(rng);
   }
   for (int i = 0; i < spec.n_eq; ++i) {
      for (int j = 0; j < n; ++j) {
         p.A(i, j) = normal(rng);
      }
   }
   p.b = p.A * z_feas;
   for (int i = 0; i < spec.n_ineq; ++i) {
      for (int j = 0; j < n; ++j) {
         p.G(i, j) = normal(rng);
      }
      p.h[i] = p.G.row(i).dot(z_feas) + 0.5 * uniform(rng);
   }
   if (spec.bounds) {
      for (int i = 0; i < n; ++i) {
         if (uniform(rng) < spec.bound_fraction) {
            p.lb[i] = z_feas[i] - 0.1 - uniform(rng);
            p.ub[i] = z_feas[i] + 0.1 + uniform(rng);
         }
      }
   }
   if (spec.infeasible) {
      if (spec.n_ineq >= 2) {
         // g z ≤ g z_f and −g z ≤ −(g z_f + 1): contradictory.
         const int k = spec.n_ineq - 2;
         p.G.row(k + 1) = -p.G.row(k);
         p.h[k] = p.G.row(k).dot(z_feas);
         p.h[k + 1] = -p.h[k] - 1.0;
      } else if (spec.bounds && spec.n_eq >= 1) {
         // Σ z = b outside what the box allows.
         p.A.row(0).setOnes();
         p.lb = p.lb.cwiseMax((z_feas.array() - 1.0).matrix());
         p.ub = p.ub.cwiseMin((z_feas.array() + 1.0).matrix());
         p.b[0] = p.ub.sum() + 1.0;
      } else if (spec.bounds) {
         p.lb[0] = 1.0;
         p.ub[0] = 0.5;
      }
   }
   p.c = -p.Q * z_target;
   return p;
}

// A control-loop-like sequence: W(t) = W₀ + small symmetric drift, ẑ(t) drifting slowly, with
// bounds on every variable and general rows; problem k is the blending QP Q = W, c = −Wẑ.
struct DriftingSequence {
   Sizes                        sizes;
   std::vector<Problem>         problems;
   std::vector<Eigen::MatrixXd> W;
   std::vector<Eigen::VectorXd> z_hat;
};

inline DriftingSequence drifting_sequence(
    std::mt19937_64 &rng, int n, int n_eq, int n_ineq, int length, double drift = 0.01) {
   DriftingSequence seq;
   seq.sizes = Sizes{n, n_eq, n_ineq, true};
   std::normal_distribution<double> normal;
   Eigen::MatrixXd                  B(n, n), dB(n, n);
   for (int i = 0; i < n * n; ++i) {
      B.data()[i] = normal(rng) / std::sqrt(n);
      dB.data()[i] = normal(rng) / std::sqrt(n);
   }
   Eigen::VectorXd z0(n), dz(n), phase(n);
   for (int i = 0; i < n; ++i) {
      z0[i] = 1.5 * normal(rng);
      dz[i] = normal(rng);
      phase[i] = 6.28 * std::abs(normal(rng));
   }
   Problem base;
   base.resize(seq.sizes);
   for (int i = 0; i < n_eq; ++i) {
      for (int j = 0; j < n; ++j) {
         base.A(i, j) = normal(rng);
      }
   }
   base.b.setZero();
   for (int i = 0; i < n_ineq; ++i) {
      for (int j = 0; j < n; ++j) {
         base.G(i, j) = normal(rng);
      }
      base.h[i] = 0.5 + 0.5 * std::abs(normal(rng));
   }
   base.lb.setConstant(-1.0);
   base.ub.setConstant(1.0);
   for (int k = 0; k < length; ++k) {
      const double    t = drift * k;
      Eigen::MatrixXd Lw = B + std::sin(t) * 0.3 * dB;
      Eigen::MatrixXd W = Lw * Lw.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
      Eigen::VectorXd zh(n);
      for (int i = 0; i < n; ++i) {
         zh[i] = z0[i] + 0.5 * std::sin(t + phase[i]) * dz[i];
      }
      Problem p = base;
      p.Q = W;
      p.c = -W * zh;
      seq.problems.push_back(p);
      seq.W.push_back(W);
      seq.z_hat.push_back(zh);
   }
   return seq;
}

} // namespace segue::qp::testing
