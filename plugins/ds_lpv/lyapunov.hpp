// segue.ds_lpv's stable fit (docs/skills.md): the quadratic Lyapunov function V = x^T P x by
// Nelder-Mead, and the A_k by projected gradient onto {A : A + A^T <= -2 eps I} in the whitened
// metric. A unit of its own so that tests/skills can check it directly.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace segue::ds_lpv {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// P = 0.9 LL^T / tr(LL^T) + (0.1 / d) I (trace 1, eigenvalue floor 0.1 / d), L by Nelder-Mead on
// variant 0: the CLF-DM cost (violations of grad V . xdot < 0 squared, alignment mildly
// rewarded); variant 1: violations of the margin the fit needs, z^T zdot <= -eps |z|^2 in the
// whitened z = P^1/2 x, squared (normalised by |z| (|zdot| + eps |z|)).
Matrix fit_lyapunov(const Matrix &X, const Matrix &Xdot, double eps, int variant);

// Frobenius projection onto {A : A + A^T <= -2 eps I}: clip the symmetric part's eigenvalues.
Matrix project_stable(const Matrix &A, double eps);

// Whitened projected gradient (FISTA) on sum_n |P^-1/2 (sum_k h_kn A~_k z_n - zdot_n)|^2, i.e. the
// velocity error in the original (Euclidean) metric: without the P^-1 weight, an anisotropic P
// would let the fit neglect the directions P weighs little. The constraint set is unchanged.
std::vector<Matrix> fit_dynamics(const Matrix &Z,
                                 const Matrix &Zdot,
                                 const Matrix &H,
                                 const Matrix &P_inv,
                                 double        eps,
                                 int           iterations);

} // namespace segue::ds_lpv
