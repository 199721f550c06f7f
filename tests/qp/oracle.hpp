// Independent oracles for the QP tests: exhaustive active-set enumeration (small problems) and KKT
// residuals (any size). Neither shares code or factorizations with the solver.
#pragma once

#include <segue/qp/solver.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <optional>
#include <vector>

namespace segue::qp::testing {

// All rows as c_iᵀz ≤ d_i (equalities first, flagged), bounds expanded to ±e_i rows when finite.
struct DenseRows {
   Eigen::MatrixXd   C;
   Eigen::VectorXd   d;
   std::vector<bool> equality;
};

inline DenseRows dense_rows(const Problem &p) {
   const int        n = static_cast<int>(p.Q.rows());
   std::vector<int> lower, upper;
   for (int i = 0; i < p.lb.size(); ++i) {
      if (std::isfinite(p.lb[i])) {
         lower.push_back(i);
      }
      if (std::isfinite(p.ub[i])) {
         upper.push_back(i);
      }
   }
   const int m = static_cast<int>(p.A.rows() + p.G.rows() + lower.size() + upper.size());
   DenseRows r;
   r.C.setZero(m, n);
   r.d.setZero(m);
   int k = 0;
   for (int i = 0; i < p.A.rows(); ++i, ++k) {
      r.C.row(k) = p.A.row(i);
      r.d[k] = p.b[i];
      r.equality.push_back(true);
   }
   for (int i = 0; i < p.G.rows(); ++i, ++k) {
      r.C.row(k) = p.G.row(i);
      r.d[k] = p.h[i];
      r.equality.push_back(false);
   }
   for (const int i : lower) {
      r.C(k, i) = -1.0;
      r.d[k++] = -p.lb[i];
      r.equality.push_back(false);
   }
   for (const int i : upper) {
      r.C(k, i) = 1.0;
      r.d[k++] = p.ub[i];
      r.equality.push_back(false);
   }
   return r;
}

// Minimum over all subsets S of inequality rows of the equality-constrained minimum on E ∪ S that
// is feasible: the QP optimum (Q ≻ 0). std::nullopt: no feasible subset, i.e. infeasible.
inline std::optional<Eigen::VectorXd> enumerate_optimum(const Problem &p, double feas_tol = 1e-9) {
   const DenseRows  rows = dense_rows(p);
   const int        m = static_cast<int>(rows.C.rows());
   std::vector<int> eq, in;
   for (int i = 0; i < m; ++i) {
      (rows.equality[static_cast<std::size_t>(i)] ? eq : in).push_back(i);
   }
   const Eigen::LLT<Eigen::MatrixXd> llt(p.Q);
   const Eigen::VectorXd             z0 = -llt.solve(p.c);
   if (m == 0) {
      return z0;
   }
   const Eigen::MatrixXd          Y = llt.solve(rows.C.transpose()); // Q⁻¹Cᵀ
   const Eigen::MatrixXd          M = rows.C * Y;
   const Eigen::VectorXd          r0 = rows.C * z0 - rows.d;
   std::optional<Eigen::VectorXd> best;
   double                         best_obj = 0.0;
   const int                      n_in = static_cast<int>(in.size());
   for (long mask = 0; mask < (1L << n_in); ++mask) {
      std::vector<int> S = eq;
      for (int j = 0; j < n_in; ++j) {
         if ((mask >> j) & 1L) {
            S.push_back(in[static_cast<std::size_t>(j)]);
         }
      }
      const int       k = static_cast<int>(S.size());
      Eigen::VectorXd z = z0;
      if (k > 0) {
         Eigen::MatrixXd Ms(k, k);
         Eigen::VectorXd rs(k);
         for (int a = 0; a < k; ++a) {
            rs[a] = r0[S[static_cast<std::size_t>(a)]];
            for (int b = 0; b < k; ++b) {
               Ms(a, b) = M(S[static_cast<std::size_t>(a)], S[static_cast<std::size_t>(b)]);
            }
         }
         Eigen::FullPivLU<Eigen::MatrixXd> lu(Ms);
         lu.setThreshold(1e-11);
         if (lu.rank() < k) {
            continue; // dependent rows: the same face is reached by an independent subset
         }
         const Eigen::VectorXd mu = lu.solve(rs);
         for (int a = 0; a < k; ++a) {
            z -= mu[a] * Y.col(S[static_cast<std::size_t>(a)]);
         }
      }
      const Eigen::VectorXd res = rows.C * z - rows.d;
      bool                  feasible = true;
      for (int i = 0; i < m && feasible; ++i) {
         const double scale = rows.C.row(i).norm() * (1.0 + z.cwiseAbs().maxCoeff());
         feasible = rows.equality[static_cast<std::size_t>(i)]
                        ? std::abs(res[i]) <= feas_tol * scale
                        : res[i] <= feas_tol * scale;
      }
      if (!feasible) {
         continue;
      }
      const double obj = 0.5 * z.dot(p.Q * z) + p.c.dot(z);
      if (!best || obj < best_obj) {
         best = z;
         best_obj = obj;
      }
   }
   return best;
}

struct KktResiduals {
   double primal = 0.0;          // max row violation / (‖row‖·(1 + ‖z‖∞))
   double dual = 0.0;            // most negative inequality multiplier, relative to scale
   double complementarity = 0.0; // max |λᵢ·slackᵢ| relative to scale·(1 + ‖z‖∞)
   double stationarity = 0.0;    // ‖Qz + c + Σλn‖∞ / scale
};

inline KktResiduals kkt_residuals(const Problem &p, const Result &r) {
   const Eigen::VectorXd &z = r.z;
   const double           zs = 1.0 + z.cwiseAbs().maxCoeff();
   Eigen::VectorXd        grad = p.Q * z + p.c;
   const double           scale =
       1.0 + p.Q.cwiseAbs().rowwise().sum().maxCoeff() * zs + p.c.cwiseAbs().maxCoeff();
   KktResiduals k;
   grad += p.A.transpose() * r.lambda_eq + p.G.transpose() * r.lambda_ineq;
   for (int i = 0; i < p.A.rows(); ++i) {
      k.primal =
          std::max(k.primal, std::abs(p.A.row(i).dot(z) - p.b[i]) / (p.A.row(i).norm() * zs));
   }
   for (int i = 0; i < p.G.rows(); ++i) {
      const double s = p.G.row(i).dot(z) - p.h[i];
      k.primal = std::max(k.primal, s / (p.G.row(i).norm() * zs));
      k.dual = std::max(k.dual, -r.lambda_ineq[i] / scale);
      k.complementarity =
          std::max(k.complementarity, std::abs(r.lambda_ineq[i] * s) / (scale * zs));
   }
   for (int i = 0; i < p.lb.size(); ++i) {
      grad[i] += -r.lambda_lb[i] + r.lambda_ub[i];
      k.dual = std::max({k.dual, -r.lambda_lb[i] / scale, -r.lambda_ub[i] / scale});
      if (std::isfinite(p.lb[i])) {
         const double s = p.lb[i] - z[i];
         k.primal = std::max(k.primal, s / zs);
         k.complementarity =
             std::max(k.complementarity, std::abs(r.lambda_lb[i] * s) / (scale * zs));
      } else if (r.lambda_lb[i] != 0.0) {
         k.complementarity = 1.0;
      }
      if (std::isfinite(p.ub[i])) {
         const double s = z[i] - p.ub[i];
         k.primal = std::max(k.primal, s / zs);
         k.complementarity =
             std::max(k.complementarity, std::abs(r.lambda_ub[i] * s) / (scale * zs));
      } else if (r.lambda_ub[i] != 0.0) {
         k.complementarity = 1.0;
      }
   }
   k.stationarity = grad.cwiseAbs().maxCoeff() / scale;
   return k;
}

} // namespace segue::qp::testing
