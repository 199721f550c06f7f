// segue.ds_lpv's Gaussian mixture on positions: EM from a seeded k-means++ start, with a
// covariance floor. A unit of its own so that tests/skills can check it directly.
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <vector>

namespace segue::ds_lpv {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

struct Gmm {
   std::vector<double> priors;
   std::vector<Vector> means;
   std::vector<Matrix> covariances;
};

// The covariance floor of the data X (rows = samples): 1e-4 of its mean variance per coordinate.
double covariance_floor(const Matrix &X);

// The hard assignments EM starts from (rows = samples, one 1 per row): k-means++ centres drawn
// with `seed`, then 10 Lloyd iterations.
Matrix initial_responsibilities(const Matrix &X, std::size_t K, unsigned seed);

// M-step: the mixture of the responsibilities H (N x K), covariances floored by floor * I.
Gmm maximization(const Matrix &X, const Matrix &H, double floor);

// E-step: posteriors h_k(x_n) by log-sum-exp; rows = samples.
Matrix posteriors(const Gmm &g, const Matrix &X);

// sum_n log p(x_n) of the mixture (the quantity EM increases).
double log_likelihood(const Gmm &g, const Matrix &X);

// EM on positions: 60 iterations from initial_responsibilities().
Gmm fit_gmm(const Matrix &X, std::size_t K, unsigned seed);

} // namespace segue::ds_lpv
