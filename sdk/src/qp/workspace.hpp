// Private state of segue::qp::Solver: the Goldfarb–Idnani factors and every scratch buffer, sized
// once in prepare(). Shared by the forward pass (active_set.cpp) and the backward pass
// (backward.cpp).
#pragma once

#include <segue/qp/solver.hpp>

#include <Eigen/Core>

#include <vector>

namespace segue::qp {

// Kinds of constraint, decoded from the global numbering documented in solver.hpp.
enum class RowKind : int { equality, general, lower, upper };

namespace detail {

struct WorkspaceData {
   // Factors. With N the normals of the q working-set rows (each row written nᵢᵀz ≤ bᵢ, equalities
   // nᵢᵀz = bᵢ): Q = L Lᵀ, J = L⁻ᵀ·Qr with Qr orthogonal and Jᵀ N = [R; 0], R upper triangular q ×
   // q. Then J₂ J₂ᵀ (J₂ = last n − q columns) is the reduced inverse Hessian and R⁻¹J₁ᵀ the
   // multiplier map.
   Eigen::MatrixXd L; // n × n, lower triangle = Cholesky factor of Q
   Eigen::MatrixXd J; // n × n
   Eigen::MatrixXd R; // n × n, top-left q × q upper triangle used
   int             q = 0;

   // Working set, in the order rows were added (equalities first, never dropped).
   std::vector<int>  active; // n entries of capacity; first q used: global constraint indices
   Eigen::VectorXd   u;      // n + 1: multipliers of the working set (slot q = the row being added)
   std::vector<char> in_active; // per global constraint index: 1 if in the working set

   // Copies of the problem rows as contiguous columns (normals), made once per solve.
   Eigen::MatrixXd At;         // n × n_eq
   Eigen::MatrixXd Gt;         // n × n_ineq
   Eigen::VectorXd g_inv_norm; // n_ineq: 1/‖Gᵢ‖ (1 for a zero row)
   Eigen::VectorXd Gz;         // n_ineq

   // Warm-start bounds factorized directly (free variables first, fixed ones last).
   std::vector<int>  order;     // n: permuted variable order
   std::vector<int>  bound_ids; // n: the warm bound rows, in fixed-variable order
   std::vector<char> var_fixed; // n
   Eigen::MatrixXd   Jp;        // n × n: L⁻ᵀ in permuted coordinates

   // Scratch vectors.
   Eigen::VectorXd z;    // current primal iterate
   Eigen::VectorXd d;    // Jᵀ n_p
   Eigen::VectorXd step; // J₂ d₂ (primal direction)
   Eigen::VectorXd r;    // R⁻¹ d₁ (dual direction)
   Eigen::VectorXd hv;   // Householder vector
   Eigen::VectorXd tmp;  // n

   // Backward-pass copies used only when weakly active rows must be removed from the factors.
   Eigen::MatrixXd  Jb, Rb;
   std::vector<int> active_b;
   Eigen::VectorXd  u_b;
   Eigen::VectorXd  bd, bv, bw; // Jᵀg, v = J₂J₂ᵀg, w = R⁻¹J₁ᵀg

   // Weakly active rows of the last optimum (multiplier ≤ active_tol·scale), decided in the forward
   // pass; backward() removes them from a copy of the factors (once per solve, cached).
   std::vector<char> weak; // per working-set position
   int               n_weak = 0;
   bool              reduced_valid = false;
   int               q_b = 0;

   std::vector<int> active_out; // result().active storage
   bool             factors_valid = false;
};

// Removes working-set position k from (J, R) with Givens rotations (R stays upper triangular),
// shifting ids[k+1..q) and u[k+1..q) down by one; q decreases by one. O(n·(q − k)).
void drop_from_factors(
    Eigen::MatrixXd &J, Eigen::MatrixXd &R, int &q, int *ids, double *u, int k) noexcept;

} // namespace detail

struct Solver::Workspace : detail::WorkspaceData {};

} // namespace segue::qp
