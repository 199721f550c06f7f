// segue.dmp's forcing-term fit (lwr.hpp).
#include "dmp/lwr.hpp"

#include <cmath>

namespace segue::dmp {

std::vector<double> default_centers(std::size_t K, double alpha_x) {
   std::vector<double> centers;
   for (std::size_t k = 0; k < K; ++k)
      centers.push_back(std::exp(-alpha_x * double(k) / double(K - 1)));
   return centers;
}

std::vector<double> default_widths(const std::vector<double> &centers) {
   std::vector<double> widths;
   for (std::size_t k = 0; k + 1 < centers.size(); ++k)
      widths.push_back(1.0 / ((centers[k + 1] - centers[k]) * (centers[k + 1] - centers[k])));
   widths.push_back(widths.back());
   return widths;
}

void basis(double                     x,
           const std::vector<double> &centers,
           const std::vector<double> &widths,
           std::span<double>          psi) noexcept {
   for (std::size_t k = 0; k < centers.size(); ++k) {
      const double d = x - centers[k];
      psi[k] = std::exp(-widths[k] * d * d);
   }
}

Lwr::Lwr(std::size_t dofs, std::size_t kernels)
    : K_(kernels), num_(dofs * kernels, 0.0), den_(dofs * kernels, 0.0), psi_sum_(kernels, 0.0) {}

void Lwr::add_basis(std::span<const double> psi) noexcept {
   for (std::size_t k = 0; k < K_; ++k)
      psi_sum_[k] += psi[k];
}

void Lwr::add(std::size_t dof, std::span<const double> psi, double s, double f) noexcept {
   for (std::size_t k = 0; k < K_; ++k) {
      num_[dof * K_ + k] += psi[k] * s * f;
      den_[dof * K_ + k] += psi[k] * s * s;
   }
}

std::vector<double> Lwr::weights(std::size_t dof, double ridge) const {
   std::vector<double> w(K_);
   for (std::size_t k = 0; k < K_; ++k)
      w[k] = num_[dof * K_ + k] / (den_[dof * K_ + k] + ridge * psi_sum_[k]);
   return w;
}

} // namespace segue::dmp
