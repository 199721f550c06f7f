// segue.vmp's shape fit: Gaussian radial basis functions on the canonical phase and the ridge
// regression of a residual on them. A unit of its own so that tests/skills can check it directly.
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <vector>

namespace segue::vmp {

// K centres spread 20 % past both ends of the phase interval [0, 1], descending.
std::vector<double> default_centers(std::size_t K);

// n canonical phases x_j = 1 - j / (n - 1) (descending from 1 to 0), n >= 2.
Eigen::VectorXd canonical_grid(std::size_t n);

// Psi (n x K): psi_k(x_j) = exp(-(x_j - c_k)^2 / (2 sigma^2)), given 1 / (2 sigma^2).
Eigen::MatrixXd
design_matrix(const Eigen::VectorXd &xs, const std::vector<double> &centers, double inv_two_sigma2);

// Ridge regression on a fixed design: W = (Psi^T Psi + ridge I)^-1 Psi^T F, factorised once for
// every right-hand side F (n x D; W is K x D).
class RidgeFit {
 public:
   RidgeFit(const Eigen::MatrixXd &Psi, double ridge);
   Eigen::MatrixXd solve(const Eigen::MatrixXd &F) const;

 private:
   Eigen::MatrixXd              Psi_;
   Eigen::LDLT<Eigen::MatrixXd> solver_;
};

// The Gaussian over the weights across demonstrations (one K x D weight matrix each): the mean,
// and per component d the covariance of column d (unbiased, plus 1e-10 I so it stays SPD).
struct WeightDistribution {
   Eigen::MatrixXd              mean;        // K x D
   std::vector<Eigen::MatrixXd> covariances; // D of K x K
};
WeightDistribution weight_distribution(const std::vector<Eigen::MatrixXd> &weights);

} // namespace segue::vmp
