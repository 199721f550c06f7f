// segue.dmp's forcing-term fit: Gaussian kernels on the canonical phase and locally weighted
// regression (Ijspeert et al. 2013, ridge-regularised), one weight per kernel and dof, pooled over
// every sample of every demonstration. A unit of its own so that tests/skills can check it
// directly.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace segue::dmp {

// c_i = exp(-alpha_x (i - 1) / (K - 1)), the phase x at equal steps of time.
std::vector<double> default_centers(std::size_t K, double alpha_x);

// h_i = 1 / (c_{i+1} - c_i)^2, the last one repeated.
std::vector<double> default_widths(const std::vector<double> &centers);

// psi_i(x) = exp(-h_i (x - c_i)^2) into `psi` (K values).
void basis(double                     x,
           const std::vector<double> &centers,
           const std::vector<double> &widths,
           std::span<double>          psi) noexcept;

// The forcing term's model: f(x) = (sum_i psi_i w_i / sum_i psi_i) s, where s is the sample's
// scaling (x, or x times the amplitude). LWR minimises, per kernel i and dof d,
// sum_j psi_i(x_j) (f_dj - w_di s_dj)^2 + ridge w_di^2 sum_j psi_i(x_j).
class Lwr {
 public:
   Lwr(std::size_t dofs, std::size_t kernels);

   // One sample: its basis psi (K values), then per dof its scaling s and target f.
   void add_basis(std::span<const double> psi) noexcept;
   void add(std::size_t dof, std::span<const double> psi, double s, double f) noexcept;

   // w_d = s^T Psi f / (s^T Psi s + ridge sum psi), K values.
   std::vector<double> weights(std::size_t dof, double ridge) const;

 private:
   std::size_t         K_;
   std::vector<double> num_, den_, psi_sum_; // dof-major, K per dof
};

} // namespace segue::dmp
