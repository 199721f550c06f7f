// segue.ds_lpv's stable fit (lyapunov.hpp).
#include "ds_lpv/lyapunov.hpp"

#include <algorithm>
#include <cmath>

namespace segue::ds_lpv {

// P = 0.9 LL^T / tr(LL^T) + (0.1 / d) I (trace 1, eigenvalue floor 0.1 / d), L by Nelder-Mead on
// variant 0: the CLF-DM cost (violations of grad V . xdot < 0 squared, alignment mildly
// rewarded); variant 1: violations of the margin the fit needs, z^T zdot <= -eps |z|^2 in the
// whitened z = P^1/2 x, squared (normalised by |z| (|zdot| + eps |z|)).
Matrix fit_lyapunov(const Matrix &X, const Matrix &Xdot, double eps, int variant) {
   const Eigen::Index d = X.cols();
   const auto         to_P = [d](const Vector &theta) {
      Matrix       L = Matrix::Zero(d, d);
      Eigen::Index i = 0;
      for (Eigen::Index r = 0; r < d; ++r)
         for (Eigen::Index c = 0; c <= r; ++c)
            L(r, c) = theta[i++];
      const Matrix LLt = L * L.transpose();
      const double tr = std::max(LLt.trace(), 1e-12);
      return Matrix(0.9 * LLt / tr + (0.1 / double(d)) * Matrix::Identity(d, d));
   };
   const auto cost = [&](const Vector &theta) {
      const Matrix P = to_P(theta);
      double       J = 0.0;
      for (Eigen::Index n = 0; n < X.rows(); ++n) {
         if (variant == 0) {
            const Vector grad = 2.0 * P * X.row(n).transpose();
            const double c = grad.dot(Xdot.row(n)) / (grad.norm() * Xdot.row(n).norm() + 1e-9);
            J += c > 0.0 ? c * c : -0.01 * c * c;
         } else {
            // Margin violation in the whitened metric: z^T zdot + eps |z|^2 > 0.
            const Vector x = X.row(n).transpose(), v = Xdot.row(n).transpose();
            const double zz = x.dot(P * x), zv = x.dot(P * v), vv = v.dot(P * v);
            const double nz = std::sqrt(zz), nv = std::sqrt(vv);
            const double c = (zv + eps * zz) / (nz * (nv + eps * nz) + 1e-12);
            J += c > 0.0 ? c * c : 0.0;
         }
      }
      return J;
   };
   const Eigen::Index  m = d * (d + 1) / 2;
   std::vector<Vector> simplex;
   Vector              start = Vector::Zero(m);
   for (Eigen::Index r = 0, i = 0; r < d; ++r)
      for (Eigen::Index c = 0; c <= r; ++c, ++i)
         start[i] = r == c ? 1.0 : 0.0;
   simplex.push_back(start);
   for (Eigen::Index i = 0; i < m; ++i) {
      Vector v = start;
      v[i] += 0.5;
      simplex.push_back(v);
   }
   std::vector<double> f;
   for (const auto &v : simplex)
      f.push_back(cost(v));
   for (int it = 0; it < 600; ++it) {
      std::vector<std::size_t> order(simplex.size());
      for (std::size_t i = 0; i < order.size(); ++i)
         order[i] = i;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) { return f[a] < f[b]; });
      std::vector<Vector> s2;
      std::vector<double> f2;
      for (auto i : order) {
         s2.push_back(simplex[i]);
         f2.push_back(f[i]);
      }
      simplex = s2;
      f = f2;
      Vector centroid = Vector::Zero(m);
      for (std::size_t i = 0; i + 1 < simplex.size(); ++i)
         centroid += simplex[i] / double(simplex.size() - 1);
      const Vector reflected = centroid + (centroid - simplex.back());
      const double fr = cost(reflected);
      if (fr < f.front()) {
         const Vector expanded = centroid + 2.0 * (centroid - simplex.back());
         const double fe = cost(expanded);
         simplex.back() = fe < fr ? expanded : reflected;
         f.back() = std::min(fe, fr);
      } else if (fr < f[f.size() - 2]) {
         simplex.back() = reflected;
         f.back() = fr;
      } else {
         const Vector contracted = centroid + 0.5 * (simplex.back() - centroid);
         const double fc = cost(contracted);
         if (fc < f.back()) {
            simplex.back() = contracted;
            f.back() = fc;
         } else {
            for (std::size_t i = 1; i < simplex.size(); ++i) {
               simplex[i] = simplex[0] + 0.5 * (simplex[i] - simplex[0]);
               f[i] = cost(simplex[i]);
            }
         }
      }
   }
   const auto best = std::min_element(f.begin(), f.end()) - f.begin();
   return to_P(simplex[std::size_t(best)]);
}

// Frobenius projection onto {A : A + A^T <= -2 eps I}: clip the symmetric part's eigenvalues.
Matrix project_stable(const Matrix &A, double eps) {
   const Matrix                          S = 0.5 * (A + A.transpose());
   const Matrix                          W = 0.5 * (A - A.transpose());
   Eigen::SelfAdjointEigenSolver<Matrix> es(S);
   const Vector                          lambda = es.eigenvalues().cwiseMin(-eps);
   return es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose() + W;
}

// Whitened projected gradient (FISTA) on sum_n |P^-1/2 (sum_k h_kn A~_k z_n - zdot_n)|^2, i.e. the
// velocity error in the original (Euclidean) metric: without the P^-1 weight, an anisotropic P
// would let the fit neglect the directions P weighs little. The constraint set is unchanged.
std::vector<Matrix> fit_dynamics(const Matrix &Z,
                                 const Matrix &Zdot,
                                 const Matrix &H,
                                 const Matrix &P_inv,
                                 double        eps,
                                 int           iterations) {
   const Eigen::Index N = Z.rows(), d = Z.cols(), K = H.cols();
   Matrix             Phi(N, K * d);
   for (Eigen::Index k = 0; k < K; ++k)
      Phi.middleCols(k * d, d) = Z.array().colwise() * H.col(k).array();
   // Theta (K d x d): A_k^T stacked, so that Phi * Theta = predicted zdot (rows).
   const Matrix PtP = Phi.transpose() * Phi, PtY = Phi.transpose() * Zdot;
   const double L = 2.0 * Eigen::SelfAdjointEigenSolver<Matrix>(PtP).eigenvalues().maxCoeff() *
                        Eigen::SelfAdjointEigenSolver<Matrix>(P_inv).eigenvalues().maxCoeff() +
                    1e-12;
   Matrix Theta(K * d, d), Y, previous;
   for (Eigen::Index k = 0; k < K; ++k)
      Theta.middleRows(k * d, d) = -eps * Matrix::Identity(d, d);
   Y = Theta;
   double t = 1.0;
   for (int it = 0; it < iterations; ++it) {
      previous = Theta;
      const Matrix G = 2.0 * (PtP * Y - PtY) * P_inv;
      Theta = Y - G / L;
      for (Eigen::Index k = 0; k < K; ++k)
         Theta.middleRows(k * d, d) =
             project_stable(Matrix(Theta.middleRows(k * d, d).transpose()), eps).transpose();
      const double t_next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
      Y = Theta + ((t - 1.0) / t_next) * (Theta - previous);
      t = t_next;
   }
   std::vector<Matrix> A;
   for (Eigen::Index k = 0; k < K; ++k)
      A.push_back(Theta.middleRows(k * d, d).transpose());
   return A;
}

} // namespace segue::ds_lpv
