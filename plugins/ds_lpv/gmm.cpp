// segue.ds_lpv's Gaussian mixture (gmm.hpp).
#include "ds_lpv/gmm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace segue::ds_lpv {

double covariance_floor(const Matrix &X) {
   const Eigen::Index N = X.rows(), d = X.cols();
   const Vector       mu = X.colwise().mean();
   const double       scale = (X.rowwise() - mu.transpose()).squaredNorm() / double(N * d);
   return 1e-4 * scale + 1e-12;
}

Matrix initial_responsibilities(const Matrix &X, std::size_t K, unsigned seed) {
   const Eigen::Index  N = X.rows(), d = X.cols();
   std::mt19937        rng(seed);
   std::vector<Vector> centres{X.row(std::uniform_int_distribution<Eigen::Index>(0, N - 1)(rng))};
   while (centres.size() < K) {
      std::vector<double> dist(N);
      for (Eigen::Index n = 0; n < N; ++n) {
         double best = std::numeric_limits<double>::infinity();
         for (const auto &c : centres)
            best = std::min(best, (X.row(n).transpose() - c).squaredNorm());
         dist[std::size_t(n)] = best;
      }
      std::discrete_distribution<Eigen::Index> pick(dist.begin(), dist.end());
      centres.push_back(X.row(pick(rng)).transpose());
   }
   std::vector<Eigen::Index> label(N, 0);
   for (int it = 0; it < 10; ++it) {
      for (Eigen::Index n = 0; n < N; ++n) {
         double best = std::numeric_limits<double>::infinity();
         for (std::size_t k = 0; k < K; ++k) {
            const double dd = (X.row(n).transpose() - centres[k]).squaredNorm();
            if (dd < best) {
               best = dd;
               label[std::size_t(n)] = Eigen::Index(k);
            }
         }
      }
      for (std::size_t k = 0; k < K; ++k) {
         Vector s = Vector::Zero(d);
         int    count = 0;
         for (Eigen::Index n = 0; n < N; ++n)
            if (label[std::size_t(n)] == Eigen::Index(k)) {
               s += X.row(n).transpose();
               ++count;
            }
         if (count > 0)
            centres[k] = s / count;
      }
   }
   Matrix H = Matrix::Zero(N, Eigen::Index(K));
   for (Eigen::Index n = 0; n < N; ++n)
      H(n, label[std::size_t(n)]) = 1.0;
   return H;
}

Gmm maximization(const Matrix &X, const Matrix &H, double floor) {
   const Eigen::Index N = X.rows(), d = X.cols();
   Gmm                g;
   for (Eigen::Index k = 0; k < H.cols(); ++k) {
      const double w = H.col(k).sum() + 1e-10;
      Vector       m = (X.transpose() * H.col(k)) / w;
      Matrix       S = Matrix::Identity(d, d) * floor;
      for (Eigen::Index n = 0; n < N; ++n) {
         const Vector e = X.row(n).transpose() - m;
         S += H(n, k) * e * e.transpose() / w;
      }
      g.priors.push_back(std::max(w / double(N), 1e-6));
      g.means.push_back(m);
      g.covariances.push_back(S);
   }
   return g;
}

Matrix posteriors(const Gmm &g, const Matrix &X) {
   const std::size_t   K = g.priors.size();
   Matrix              H(X.rows(), Eigen::Index(K));
   std::vector<Matrix> inverse(K);
   std::vector<double> log_norm(K);
   for (std::size_t k = 0; k < K; ++k) {
      Eigen::LLT<Matrix> llt(g.covariances[k]);
      inverse[k] = llt.solve(Matrix::Identity(X.cols(), X.cols()));
      const Matrix L = llt.matrixL();
      log_norm[k] = std::log(g.priors[k]) - L.diagonal().array().log().sum();
   }
   for (Eigen::Index n = 0; n < X.rows(); ++n) {
      double top = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < K; ++k) {
         const Vector e = X.row(n).transpose() - g.means[k];
         H(n, Eigen::Index(k)) = log_norm[k] - 0.5 * e.dot(inverse[k] * e);
         top = std::max(top, H(n, Eigen::Index(k)));
      }
      double sum = 0.0;
      for (std::size_t k = 0; k < K; ++k)
         sum += (H(n, Eigen::Index(k)) = std::exp(H(n, Eigen::Index(k)) - top));
      H.row(n) /= sum;
   }
   return H;
}

double log_likelihood(const Gmm &g, const Matrix &X) {
   const double half_log_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
   double       total = 0.0;
   for (Eigen::Index n = 0; n < X.rows(); ++n) {
      double              top = -std::numeric_limits<double>::infinity();
      std::vector<double> terms;
      for (std::size_t k = 0; k < g.priors.size(); ++k) {
         Eigen::LLT<Matrix> llt(g.covariances[k]);
         const Matrix       L = llt.matrixL();
         const Vector       e = X.row(n).transpose() - g.means[k];
         terms.push_back(std::log(g.priors[k]) - L.diagonal().array().log().sum() -
                         0.5 * e.dot(llt.solve(e)) - double(X.cols()) * half_log_2pi);
         top = std::max(top, terms.back());
      }
      double sum = 0.0;
      for (const double t : terms)
         sum += std::exp(t - top);
      total += top + std::log(sum);
   }
   return total;
}

Gmm fit_gmm(const Matrix &X, std::size_t K, unsigned seed) {
   const double floor = covariance_floor(X);
   Matrix       H = initial_responsibilities(X, K, seed);
   Gmm          g;
   for (int it = 0; it < 60; ++it) {
      g = maximization(X, H, floor);
      H = posteriors(g, X);
   }
   return g;
}

} // namespace segue::ds_lpv
