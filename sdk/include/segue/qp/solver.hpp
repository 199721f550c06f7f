// Dense, differentiable convex QP solver (dual active set, Goldfarb–Idnani family).
//
//    min_z  ½ zᵀQz + cᵀz   s.t.   A z = b,   G z ≤ h,   lb ≤ z ≤ ub
//
// Q must be symmetric positive definite (the blending case Q = W, c = −W ẑ is the one that
// matters). All memory is allocated in prepare(); solve() and backward() never allocate.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>

namespace segue::qp {

// Problem sizes, fixed at prepare().
struct Sizes {
   int  n = 0;          // variables
   int  n_eq = 0;       // equality rows A z = b
   int  n_ineq = 0;     // general inequality rows G z ≤ h
   bool bounds = false; // simple bounds lb ≤ z ≤ ub present (entries may be ±infinity)
};

enum class Status : std::int32_t {
   optimal = 0,
   infeasible,       // no z satisfies the constraints (detected by the dual method)
   iteration_limit,  // Options::max_iterations reached; result() holds the last iterate
   non_finite_input, // NaN or ±inf in Q, c, A, b, G, h (bounds may be ±inf, never NaN)
   not_convex,       // Q not (numerically) positive definite, e.g. a zero-weight skill
   dependent_rows,   // equality rows linearly dependent or inconsistent
   not_prepared,     // solve() before prepare(), sizes changed, or backward() without an optimum
};
const char *to_string(Status status) noexcept;

// The problem data, owned by the caller; resize() allocates it to the prepared sizes once, after
// which it is filled in place (no allocation) every step.
struct Problem {
   Eigen::MatrixXd Q; // n × n, symmetric positive definite (lower triangle factorized, all entries
                      // checked for finiteness and used in the objective)
   Eigen::VectorXd c; // n
   Eigen::MatrixXd A; // n_eq × n
   Eigen::VectorXd b; // n_eq
   Eigen::MatrixXd G; // n_ineq × n
   Eigen::VectorXd h; // n_ineq
   Eigen::VectorXd lb; // n when Sizes::bounds, else empty; -infinity = no lower bound
   Eigen::VectorXd ub; // n when Sizes::bounds, else empty; +infinity = no upper bound
   void            resize(const Sizes &sizes);
};

// Constraint numbering shared by the active set and the multipliers:
//   [0, n_eq)                        equality rows (always active)
//   [n_eq, n_eq + n_ineq)            inequality rows of G
//   [n_eq + n_ineq, + n)             lower bounds lb_i
//   [n_eq + n_ineq + n, + 2n)        upper bounds ub_i
struct ActiveSet {
   std::span<const int> indices; // view into solver-owned storage, valid until the next solve()
};

struct Options {
   int    max_iterations = 0; // 0: automatic, 3·(n + n_ineq + 2n) + 10
   double feasibility_tol = 1e-10; // row i is satisfied when (nᵢᵀz − bᵢ)/‖nᵢ‖ ≤ tol·max(1, ‖z‖∞)
   double active_tol = 1e-12; // multipliers with λᵢ‖nᵢ‖ ≤ active_tol·scale count as weakly active,
                              // scale = max(‖Qz*‖∞, ‖c‖∞) (see backward and docs/qp.md)
   double pivot_tol = 1e-12; // Q is not_convex when a Cholesky pivot L_ii² ≤ pivot_tol·Q_ii
   double dependency_tol = 1e-11; // a row is dependent on the working set when the part of L⁻¹nᵢ
                                  // outside its span is ≤ dependency_tol·‖L⁻¹nᵢ‖
};

struct Result {
   Status status = Status::not_prepared;
   int    iterations = 0; // active-set changes (adds + drops) in the last solve, not counting
                          // the equalities and the warm-start rows seeded before the GI loop
   int             warm_rows = 0; // warm-start rows seeded into the working set (before any drop)
   double          objective = 0.0;
   Eigen::VectorXd z;           // n, the solution
   Eigen::VectorXd lambda_eq;   // n_eq, multipliers of A z = b, any sign; stationarity reads
                                // Q z + c + Aᵀλ_eq + Gᵀλ_ineq − λ_lb + λ_ub = 0
   Eigen::VectorXd lambda_ineq; // n_ineq, ≥ 0, zero for inactive rows
   Eigen::VectorXd lambda_lb;   // n, ≥ 0 (multiplier of −z ≤ −lb)
   Eigen::VectorXd lambda_ub;   // n, ≥ 0 (multiplier of  z ≤ ub)
   ActiveSet       active;      // equalities first, then the active inequalities and bounds
};

// ∂ℓ/∂(data) for a scalar loss ℓ(z*), from the KKT system at the final (strongly) active set C:
// with [Q Cᵀ; C 0][v; w] = [∂ℓ/∂z*; 0]: dc = −v, dQ = −½(v z*ᵀ + z* vᵀ), db, dh, dub = w on active
// rows, dlb = −w (the row is −z ≤ −lb). See docs/qp.md.
struct Gradient {
   Eigen::MatrixXd dQ;  // n × n, symmetric
   Eigen::VectorXd dc;  // n
   Eigen::VectorXd db;  // n_eq
   Eigen::VectorXd dh;  // n_ineq (zero on inactive rows)
   Eigen::VectorXd dlb; // n (zero on inactive bounds)
   Eigen::VectorXd dub; // n
   void            resize(const Sizes &sizes);
};

// The blending form Q = W, c = −W ẑ: gradients with respect to W and ẑ.
struct BlendGradient {
   Eigen::MatrixXd dW;     // n × n, symmetric: ½(v eᵀ + e vᵀ), e = ẑ − z*
   Eigen::VectorXd dz_hat; // n: W v
   void            resize(int n);
};

class Solver {
 public:
   Solver() = default;

   // Allocates every buffer for these sizes. Not real-time.
   void         prepare(const Sizes &sizes, const Options &options = {});
   const Sizes &sizes() const noexcept { return sizes_; }

   // Cold solve. [realtime] after prepare(): no allocation.
   Status solve(const Problem &problem) noexcept;
   // Warm solve from a previous active set (e.g. the last control step's result().active.indices
   // copied by the caller). Equalities are always in the working set (never dropped); equality,
   // unknown, out-of-range, duplicate or infinite-bound indices are ignored; a wrong guess costs
   // time, not correctness: the result is the same optimum as a cold solve. [realtime]
   Status solve(const Problem &problem, std::span<const int> warm_active) noexcept;

   const Result &result() const noexcept { return result_; }

   // Backward pass at the last optimal solution, reusing the forward factorization: O(n²).
   // Weakly active constraints (multiplier ≤ active_tol·scale) are treated as inactive.
   // Returns not_prepared if the last solve was not optimal. [realtime]
   Status backward(const Eigen::Ref<const Eigen::VectorXd> &dl_dz, Gradient &out) noexcept;
   // Same for the blending form, given the W and ẑ the last problem was built from (Q = W, c =
   // −Wẑ).
   Status backward_blend(const Eigen::Ref<const Eigen::VectorXd> &dl_dz,
                         const Eigen::Ref<const Eigen::MatrixXd> &W,
                         const Eigen::Ref<const Eigen::VectorXd> &z_hat,
                         BlendGradient                           &out) noexcept;

 private:
   Sizes   sizes_;
   Options options_;
   Result  result_;
   // Implementation state (factorization, working set, scratch) lives below; see active_set.cpp.
   struct Workspace;
   struct WorkspaceDeleter {
      void operator()(Workspace *w) const noexcept;
   };
   std::unique_ptr<Workspace, WorkspaceDeleter> work_;
};

} // namespace segue::qp
