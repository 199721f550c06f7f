// segue.vmp's shape fit (rbf.hpp).
#include "vmp/rbf.hpp"

#include <algorithm>
#include <cmath>

namespace segue::vmp {

std::vector<double> default_centers(std::size_t K) {
   std::vector<double> centers(K);
   for (std::size_t k = 0; k < K; ++k)
      centers[k] = 1.2 - 1.4 * double(k) / double(K - 1);
   return centers;
}

Eigen::VectorXd canonical_grid(std::size_t n) {
   Eigen::VectorXd xs(n);
   for (std::size_t j = 0; j < n; ++j)
      xs[Eigen::Index(j)] = 1.0 - double(j) / double(n - 1);
   return xs;
}

Eigen::MatrixXd design_matrix(const Eigen::VectorXd     &xs,
                              const std::vector<double> &centers,
                              double                     inv_two_sigma2) {
   Eigen::MatrixXd Psi(xs.size(), Eigen::Index(centers.size()));
   for (Eigen::Index j = 0; j < xs.size(); ++j)
      for (std::size_t k = 0; k < centers.size(); ++k) {
         const double d = xs[j] - centers[k];
         Psi(j, Eigen::Index(k)) = std::exp(-d * d * inv_two_sigma2);
      }
   return Psi;
}

RidgeFit::RidgeFit(const Eigen::MatrixXd &Psi, double ridge)
    : Psi_(Psi),
      solver_(Eigen::MatrixXd(Psi.transpose() * Psi +
                              ridge * Eigen::MatrixXd::Identity(Psi.cols(), Psi.cols()))) {}

Eigen::MatrixXd RidgeFit::solve(const Eigen::MatrixXd &F) const {
   return solver_.solve(Psi_.transpose() * F);
}

WeightDistribution weight_distribution(const std::vector<Eigen::MatrixXd> &weights) {
   const double       n = double(weights.size());
   const Eigen::Index K = weights.front().rows(), D = weights.front().cols();
   WeightDistribution out;
   out.mean = Eigen::MatrixXd::Zero(K, D);
   for (const auto &w : weights)
      out.mean += w / n;
   for (Eigen::Index d = 0; d < D; ++d) {
      Eigen::MatrixXd cov = 1e-10 * Eigen::MatrixXd::Identity(K, K);
      for (const auto &w : weights) {
         const Eigen::VectorXd e = w.col(d) - out.mean.col(d);
         cov += e * e.transpose() / std::max(1.0, n - 1.0);
      }
      out.covariances.push_back(cov);
   }
   return out;
}

} // namespace segue::vmp
