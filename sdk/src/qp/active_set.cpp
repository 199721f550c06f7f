// Forward pass: Goldfarb–Idnani dual active-set method (Goldfarb & Idnani, Math. Prog. 27, 1983) on
// the factors J = L⁻ᵀQr, R of workspace.hpp. Every row is written nᵢᵀz ≤ bᵢ (equalities nᵢᵀz = bᵢ,
// lower bounds −eᵢᵀz ≤ −lbᵢ), so all inequality multipliers are ≥ 0 and stationarity reads
// Qz + c + Σ uᵢnᵢ = 0. See docs/qp.md for the algorithm and its justification.
#include "workspace.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Jacobi>

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue::qp {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

bool all_finite(const Eigen::MatrixXd &m) noexcept {
   const double *p = m.data();
   return Eigen::Map<const Eigen::ArrayXd>(p, m.size()).isFinite().all();
}

bool all_finite(const Eigen::VectorXd &v) noexcept {
   return v.array().isFinite().all();
}

bool any_nan(const Eigen::VectorXd &v) noexcept {
   for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (std::isnan(v[i])) {
         return true;
      }
   }
   return false;
}

} // namespace

const char *to_string(Status status) noexcept {
   switch (status) {
   case Status::optimal:
      return "optimal";
   case Status::infeasible:
      return "infeasible: no point satisfies the constraints";
   case Status::iteration_limit:
      return "iteration limit reached: raise Options::max_iterations or check the scaling of the "
             "data";
   case Status::non_finite_input:
      return "non-finite input: NaN or infinity in Q, c, A, b, G or h (or NaN in lb/ub)";
   case Status::not_convex:
      return "not convex: Q is not numerically positive definite (a zero weight?)";
   case Status::dependent_rows:
      return "dependent rows: the equality rows are linearly dependent or inconsistent";
   case Status::not_prepared:
      return "not prepared: call prepare() with the problem's sizes (and solve to optimality "
             "before "
             "backward())";
   }
   return "unknown status";
}

void Problem::resize(const Sizes &sizes) {
   Q.setZero(sizes.n, sizes.n);
   c.setZero(sizes.n);
   A.setZero(sizes.n_eq, sizes.n);
   b.setZero(sizes.n_eq);
   G.setZero(sizes.n_ineq, sizes.n);
   h.setZero(sizes.n_ineq);
   if (sizes.bounds) {
      lb.setConstant(sizes.n, -infinity);
      ub.setConstant(sizes.n, infinity);
   } else {
      lb.resize(0);
      ub.resize(0);
   }
}

void Gradient::resize(const Sizes &sizes) {
   dQ.setZero(sizes.n, sizes.n);
   dc.setZero(sizes.n);
   db.setZero(sizes.n_eq);
   dh.setZero(sizes.n_ineq);
   dlb.setZero(sizes.n);
   dub.setZero(sizes.n);
}

void BlendGradient::resize(int n) {
   dW.setZero(n, n);
   dz_hat.setZero(n);
}

void Solver::WorkspaceDeleter::operator()(Workspace *w) const noexcept {
   delete w;
}

void Solver::prepare(const Sizes &sizes, const Options &options) {
   sizes_ = sizes;
   options_ = options;
   const int n = std::max(sizes.n, 0);
   const int m_total = sizes.n_eq + sizes.n_ineq + 2 * n;
   if (options_.max_iterations <= 0) {
      options_.max_iterations = 3 * (n + sizes.n_ineq + 2 * n) + 10;
   }
   work_.reset(new Workspace);
   Workspace &w = *work_;
   w.L.setZero(n, n);
   w.J.setZero(n, n);
   w.R.setZero(n, n);
   w.q = 0;
   w.active.assign(static_cast<std::size_t>(n), -1);
   w.u.setZero(n + 1);
   w.in_active.assign(static_cast<std::size_t>(m_total), 0);
   w.At.setZero(n, sizes.n_eq);
   w.Gt.setZero(n, sizes.n_ineq);
   w.g_inv_norm.setZero(sizes.n_ineq);
   w.Gz.setZero(sizes.n_ineq);
   w.z.setZero(n);
   w.d.setZero(n);
   w.step.setZero(n);
   w.r.setZero(n + 1);
   w.hv.setZero(n);
   w.tmp.setZero(n);
   w.order.assign(static_cast<std::size_t>(n), 0);
   w.bound_ids.assign(static_cast<std::size_t>(n), 0);
   w.var_fixed.assign(static_cast<std::size_t>(n), 0);
   w.Jp.setZero(n, n);
   w.Jb.setZero(n, n);
   w.Rb.setZero(n, n);
   w.active_b.assign(static_cast<std::size_t>(n), -1);
   w.u_b.setZero(n + 1);
   w.bd.setZero(n);
   w.bv.setZero(n);
   w.bw.setZero(n + 1);
   w.active_out.assign(static_cast<std::size_t>(n), -1);
   w.weak.assign(static_cast<std::size_t>(n), 0);
   w.n_weak = 0;
   w.reduced_valid = false;
   w.q_b = 0;
   w.factors_valid = false;

   result_ = Result{};
   result_.z.setZero(n);
   result_.lambda_eq.setZero(sizes.n_eq);
   result_.lambda_ineq.setZero(sizes.n_ineq);
   result_.lambda_lb.setZero(n);
   result_.lambda_ub.setZero(n);
   result_.active.indices = std::span<const int>(w.active_out.data(), 0);
}

namespace {

// The solve itself, on a prepared workspace. Kept out of the class so the header stays lean.
class ActiveSetSolve {
 public:
   ActiveSetSolve(detail::WorkspaceData &w,
                  const Sizes           &s,
                  const Options         &o,
                  const Problem         &p) noexcept
       : w_(w), s_(s), o_(o), p_(p), n_(s.n), lb_base_(s.n_eq + s.n_ineq),
         ub_base_(lb_base_ + s.n) {}

   Status run(std::span<const int> warm, Result &result) noexcept;

 private:
   RowKind kind(int id) const noexcept {
      if (id < s_.n_eq) {
         return RowKind::equality;
      }
      if (id < lb_base_) {
         return RowKind::general;
      }
      return id < ub_base_ ? RowKind::lower : RowKind::upper;
   }

   // d = Jᵀ nᵢ; a bound's normal is ±eⱼ, so its product is a row of J (O(n) instead of O(n²)).
   void compute_d(int id) noexcept {
      switch (kind(id)) {
      case RowKind::equality:
         w_.d.noalias() = w_.J.transpose() * w_.At.col(id);
         break;
      case RowKind::general:
         w_.d.noalias() = w_.J.transpose() * w_.Gt.col(id - s_.n_eq);
         break;
      case RowKind::lower:
         w_.d = -w_.J.row(id - lb_base_).transpose();
         break;
      case RowKind::upper:
         w_.d = w_.J.row(id - ub_base_).transpose();
         break;
      }
   }

   // nᵢᵀz − bᵢ (positive = violated).
   double violation(int id) const noexcept {
      switch (kind(id)) {
      case RowKind::equality:
         return w_.At.col(id).dot(w_.z) - p_.b[id];
      case RowKind::general:
         return w_.Gt.col(id - s_.n_eq).dot(w_.z) - p_.h[id - s_.n_eq];
      case RowKind::lower:
         return p_.lb[id - lb_base_] - w_.z[id - lb_base_];
      case RowKind::upper:
         return w_.z[id - ub_base_] - p_.ub[id - ub_base_];
      }
      return 0.0;
   }

   // step = J₂d₂ and (if need_r) r = R⁻¹d₁ for the current d. Returns ‖d₂‖², or 0 when nᵢ is
   // (numerically) in the span of the working set.
   double directions(bool need_r = true) noexcept {
      const int q = w_.q;
      const int m = n_ - q;
      double    d2 = m > 0 ? w_.d.tail(m).squaredNorm() : 0.0;
      if (d2 <= o_.dependency_tol * o_.dependency_tol * w_.d.squaredNorm()) {
         d2 = 0.0;
      } else {
         w_.step.noalias() = w_.J.rightCols(m) * w_.d.tail(m);
      }
      if (q > 0 && need_r) {
         w_.r.head(q) = w_.d.head(q);
         w_.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(w_.r.head(q));
      }
      return d2;
   }

   // Multipliers of the equality-constrained minimum on the working set, from stationarity:
   // Jᵀ(Qz + c) + [R; 0]u = 0 ⇒ u = −R⁻¹J₁ᵀ(Qz + c). One O(n²) pass after the seeding adds,
   // which therefore skip their per-add multiplier updates.
   void recompute_multipliers() noexcept {
      const int q = w_.q;
      if (q == 0) {
         return;
      }
      w_.tmp.noalias() = p_.Q * w_.z;
      w_.tmp += p_.c;
      w_.r.head(q).noalias() = w_.J.leftCols(q).transpose() * w_.tmp;
      w_.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(w_.r.head(q));
      w_.u.head(q) = -w_.r.head(q);
   }

   // Appends row id to the factors with one Householder reflection of the trailing n − q columns
   // of J: uses the current d and step = J₂d₂ (so J₂v costs O(n), the update is one rank-1
   // product).
   void add_to_factors(int id, double multiplier) noexcept {
      const int    q = w_.q;
      const int    m = n_ - q;
      const double x0 = w_.d[q];
      const double norm = std::sqrt(w_.d.tail(m).squaredNorm());
      const double alpha = x0 > 0.0 ? -norm : norm;
      if (m > 1) {
         auto v = w_.hv.head(m);
         v = w_.d.tail(m);
         v[0] -= alpha;
         const double beta = 1.0 / (norm * norm - alpha * x0);
         // J₂v = J₂d₂ − α J₂e₁
         w_.tmp = w_.step - alpha * w_.J.col(q);
         w_.tmp *= beta;
         w_.J.rightCols(m).noalias() -= w_.tmp * v.transpose();
      } else {
         // One column left: the reflection is a sign flip.
         w_.J.col(q) = -w_.J.col(q);
      }
      w_.R.col(q).head(q) = w_.d.head(q);
      w_.R(q, q) = alpha;
      w_.active[static_cast<std::size_t>(q)] = id;
      w_.u[q] = multiplier;
      w_.in_active[static_cast<std::size_t>(id)] = 1;
      w_.q = q + 1;
   }

   Status factorize(std::span<const int> warm) noexcept;
   Status add_equalities() noexcept;
   void   seed_warm(std::span<const int> warm, Result &result) noexcept;
   bool   drop_negative(int &iterations) noexcept;
   int    most_violated() noexcept;
   void   finish(Result &result) noexcept;

   detail::WorkspaceData &w_;
   const Sizes           &s_;
   const Options         &o_;
   const Problem         &p_;
   const int              n_;
   const int              lb_base_;
   const int              ub_base_;
};

} // namespace

void detail::drop_from_factors(
    Eigen::MatrixXd &J, Eigen::MatrixXd &R, int &q, int *ids, double *u, int k) noexcept {
   for (int j = k; j < q - 1; ++j) {
      R.col(j).head(j + 2) = R.col(j + 1).head(j + 2);
      ids[j] = ids[j + 1];
      u[j] = u[j + 1];
   }
   for (int j = k; j < q - 1; ++j) {
      Eigen::JacobiRotation<double> rot;
      rot.makeGivens(R(j, j), R(j + 1, j), &R(j, j));
      R(j + 1, j) = 0.0;
      if (j + 1 < q - 1) {
         R.block(j, j + 1, 2, q - 2 - j).applyOnTheLeft(0, 1, rot.adjoint());
      }
      J.applyOnTheRight(j, j + 1, rot);
   }
   --q;
}

namespace {

// Q = L Lᵀ with the warm start's bounds already in the working set: the variables they fix (B) are
// ordered last, so with Lp the Cholesky factor of the permuted Q and Jp = Lp⁻ᵀ (upper triangular),
// Lp⁻¹ e_b spans exactly the last |B| coordinates. J = Jp with its B columns first (reversed, which
// makes R = Jᵀ N_B upper triangular) and its free columns after; z is the minimum with z_B fixed.
// With no warm bounds this is the plain cold start J = L⁻ᵀ, z = −Q⁻¹c. A failed or tiny pivot
// means Q is (numerically) only semidefinite.
Status ActiveSetSolve::factorize(std::span<const int> warm) noexcept {
   w_.q = 0;
   std::fill(w_.in_active.begin(), w_.in_active.end(), char{0});
   int nb = 0;
   if (s_.bounds) {
      std::fill(w_.var_fixed.begin(), w_.var_fixed.end(), char{0});
      for (const int id : warm) {
         if (id < lb_base_ || id >= ub_base_ + n_) {
            continue;
         }
         const bool   lower = id < ub_base_;
         const int    var = lower ? id - lb_base_ : id - ub_base_;
         const double value = lower ? p_.lb[var] : p_.ub[var];
         if (!std::isfinite(value) || w_.var_fixed[static_cast<std::size_t>(var)] != 0) {
            continue;
         }
         w_.var_fixed[static_cast<std::size_t>(var)] = 1;
         w_.bound_ids[static_cast<std::size_t>(nb++)] = id;
      }
   }
   const int nf = n_ - nb;
   auto      bound_var = [&](int id) { return id < ub_base_ ? id - lb_base_ : id - ub_base_; };
   if (nb > 0) {
      int f = 0;
      for (int i = 0; i < n_; ++i) {
         if (w_.var_fixed[static_cast<std::size_t>(i)] == 0) {
            w_.order[static_cast<std::size_t>(f++)] = i;
         }
      }
      for (int b = 0; b < nb; ++b) {
         w_.order[static_cast<std::size_t>(nf + b)] =
             bound_var(w_.bound_ids[static_cast<std::size_t>(b)]);
      }
      for (int j = 0; j < n_; ++j) {
         const auto oj = w_.order[static_cast<std::size_t>(j)];
         for (int i = j; i < n_; ++i) {
            w_.L(i, j) = p_.Q(w_.order[static_cast<std::size_t>(i)], oj);
         }
      }
   } else {
      for (int i = 0; i < n_; ++i) {
         w_.order[static_cast<std::size_t>(i)] = i;
      }
      w_.L = p_.Q;
   }
   {
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(w_.L);
      if (llt.info() != Eigen::Success) {
         return Status::not_convex;
      }
   }
   for (int i = 0; i < n_; ++i) {
      const double pivot = w_.L(i, i);
      const auto   oi = w_.order[static_cast<std::size_t>(i)];
      if (!(pivot * pivot > o_.pivot_tol * p_.Q(oi, oi))) {
         return Status::not_convex;
      }
   }
   // Jp = Lp⁻ᵀ (upper triangular) from Lpᵀ Jp = I by a right-looking sweep: after column k is
   // final, every later column j gets Jp(0:k, j) −= Lp(j, k)·Jp(0:k, k). Contiguous axpys, one
   // sweep instead of n triangular solves. Written straight into J when nothing is permuted.
   Eigen::MatrixXd &Jp = nb > 0 ? w_.Jp : w_.J;
   Jp.setZero();
   Jp.diagonal().setOnes();
   for (int k = 0; k < n_; ++k) {
      auto col_k = Jp.col(k).head(k + 1);
      col_k /= w_.L(k, k);
      const int rest = n_ - k - 1;
      if (rest > 0) {
         Jp.block(0, k + 1, k + 1, rest).noalias() -= col_k * w_.L.col(k).tail(rest).transpose();
      }
   }
   // z: z_B fixed at the bounds, z_F = −Q_FF⁻¹(c_F + Q_FB z_B), in permuted coordinates.
   for (int f = 0; f < nf; ++f) {
      w_.tmp[f] = -p_.c[w_.order[static_cast<std::size_t>(f)]];
   }
   for (int b = 0; b < nb; ++b) {
      const int    id = w_.bound_ids[static_cast<std::size_t>(b)];
      const int    var = bound_var(id);
      const double value = id < ub_base_ ? p_.lb[var] : p_.ub[var];
      w_.z[var] = value;
      for (int f = 0; f < nf; ++f) {
         w_.tmp[f] -= p_.Q(w_.order[static_cast<std::size_t>(f)], var) * value;
      }
   }
   if (nf > 0) {
      const auto Lf = w_.L.topLeftCorner(nf, nf);
      Lf.triangularView<Eigen::Lower>().solveInPlace(w_.tmp.head(nf));
      Lf.transpose().triangularView<Eigen::Upper>().solveInPlace(w_.tmp.head(nf));
   }
   if (nb == 0) {
      w_.z = w_.tmp;
      return Status::optimal;
   }
   for (int f = 0; f < nf; ++f) {
      w_.z[w_.order[static_cast<std::size_t>(f)]] = w_.tmp[f];
   }
   // J: row order[i] of J is row i of Jp; column c < nb is Jp column n−1−c, column nb+f is column
   // f.
   w_.J.setZero();
   for (int c = 0; c < n_; ++c) {
      const int jc = c < nb ? n_ - 1 - c : c - nb;
      for (int i = 0; i <= jc; ++i) {
         w_.J(w_.order[static_cast<std::size_t>(i)], c) = Jp(i, jc);
      }
   }
   // R = Jᵀ N_B and the bound multipliers from stationarity (Qz + c)_b ∓ u_b = 0.
   for (int pos = 0; pos < nb; ++pos) {
      const int    id = w_.bound_ids[static_cast<std::size_t>(nb - 1 - pos)];
      const int    var = bound_var(id);
      const double sign = id < ub_base_ ? -1.0 : 1.0;
      w_.R.col(pos).head(pos + 1) = sign * w_.J.row(var).head(pos + 1).transpose();
      const double grad = p_.Q.col(var).dot(w_.z) + p_.c[var];
      w_.active[static_cast<std::size_t>(pos)] = id;
      w_.u[pos] = -sign * grad;
      w_.in_active[static_cast<std::size_t>(id)] = 1;
   }
   w_.q = nb;
   return Status::optimal;
}

Status ActiveSetSolve::add_equalities() noexcept {
   for (int i = 0; i < s_.n_eq; ++i) {
      compute_d(i);
      const double d2 = directions(false);
      if (d2 == 0.0) {
         return Status::dependent_rows;
      }
      // A full step of either sign: only warm-start bounds can be in the working set yet, and
      // drop_negative() repairs any multiplier this makes negative.
      const double t = violation(i) / d2;
      w_.z.noalias() -= t * w_.step;
      add_to_factors(i, t); // multipliers: recompute_multipliers()
   }
   return Status::optimal;
}

// Warm start (docs/qp.md): every valid row of the previous active set is added as if it were an
// equality (full step onto its plane, multipliers of either sign); drop_negative() then restores
// λ ≥ 0, which makes (z, working set) an S-pair from which GI resumes.
void ActiveSetSolve::seed_warm(std::span<const int> warm, Result &result) noexcept {
   const int m_total = ub_base_ + n_;
   for (const int id : warm) {
      if (id < s_.n_eq || id >= m_total || w_.in_active[static_cast<std::size_t>(id)] != 0 ||
          w_.q >= n_) {
         continue;
      }
      const RowKind k = kind(id);
      if (k != RowKind::general && !s_.bounds) {
         continue;
      }
      if ((k == RowKind::lower && !std::isfinite(p_.lb[id - lb_base_])) ||
          (k == RowKind::upper && !std::isfinite(p_.ub[id - ub_base_]))) {
         continue;
      }
      compute_d(id);
      const double d2 = directions(false);
      if (d2 == 0.0) {
         continue;
      }
      const double t = violation(id) / d2;
      w_.z.noalias() -= t * w_.step;
      add_to_factors(id, t); // multipliers: recompute_multipliers()
   }
   // Including the bounds seeded by factorize().
   result.warm_rows = 0;
   for (int j = 0; j < w_.q; ++j) {
      result.warm_rows += w_.active[static_cast<std::size_t>(j)] >= s_.n_eq ? 1 : 0;
   }
}

// Drops the most negative inequality multiplier until all are ≥ 0, re-solving the equality-
// constrained problem on the smaller working set after each drop: z += u_j J₂d₂, u += u_j R⁻¹d₁
// with d = Jᵀn_j taken after the drop. Returns false if the iteration limit was hit.
bool ActiveSetSolve::drop_negative(int &iterations) noexcept {
   for (;;) {
      int    worst = -1;
      double worst_u = 0.0;
      for (int j = 0; j < w_.q; ++j) {
         if (w_.u[j] < worst_u && w_.active[static_cast<std::size_t>(j)] >= s_.n_eq) {
            worst_u = w_.u[j];
            worst = j;
         }
      }
      if (worst < 0) {
         return true;
      }
      if (iterations >= o_.max_iterations) {
         return false;
      }
      const int id = w_.active[static_cast<std::size_t>(worst)];
      w_.in_active[static_cast<std::size_t>(id)] = 0;
      detail::drop_from_factors(w_.J, w_.R, w_.q, w_.active.data(), w_.u.data(), worst);
      ++iterations;
      compute_d(id);
      const double d2 = directions();
      if (d2 != 0.0) {
         w_.z.noalias() += worst_u * w_.step;
      }
      if (w_.q > 0) {
         w_.u.head(w_.q).noalias() += worst_u * w_.r.head(w_.q);
      }
   }
}

// The row with the largest normalized violation beyond the tolerance, or −1 when z is feasible.
int ActiveSetSolve::most_violated() noexcept {
   const double tol = o_.feasibility_tol * std::max(1.0, w_.z.cwiseAbs().maxCoeff());
   double       best = tol;
   int          best_id = -1;
   if (s_.n_ineq > 0) {
      w_.Gz.noalias() = p_.G * w_.z;
      for (int i = 0; i < s_.n_ineq; ++i) {
         const double v = (w_.Gz[i] - p_.h[i]) * w_.g_inv_norm[i];
         if (v > best && w_.in_active[static_cast<std::size_t>(s_.n_eq + i)] == 0) {
            best = v;
            best_id = s_.n_eq + i;
         }
      }
   }
   if (s_.bounds) {
      for (int i = 0; i < n_; ++i) {
         const double zi = w_.z[i];
         const double vl = p_.lb[i] - zi;
         const double vu = zi - p_.ub[i];
         if (vl > best && w_.in_active[static_cast<std::size_t>(lb_base_ + i)] == 0) {
            best = vl;
            best_id = lb_base_ + i;
         } else if (vu > best && w_.in_active[static_cast<std::size_t>(ub_base_ + i)] == 0) {
            best = vu;
            best_id = ub_base_ + i;
         }
      }
   }
   return best_id;
}

void ActiveSetSolve::finish(Result &result) noexcept {
   result.z = w_.z;
   result.lambda_eq.setZero();
   result.lambda_ineq.setZero();
   result.lambda_lb.setZero();
   result.lambda_ub.setZero();
   int out = 0;
   for (int pass = 0; pass < 2; ++pass) { // equalities first
      for (int j = 0; j < w_.q; ++j) {
         const int id = w_.active[static_cast<std::size_t>(j)];
         if ((id < s_.n_eq) == (pass == 0)) {
            w_.active_out[static_cast<std::size_t>(out++)] = id;
         }
      }
   }
   for (int j = 0; j < w_.q; ++j) {
      const int id = w_.active[static_cast<std::size_t>(j)];
      switch (kind(id)) {
      case RowKind::equality:
         result.lambda_eq[id] = w_.u[j];
         break;
      case RowKind::general:
         result.lambda_ineq[id - s_.n_eq] = w_.u[j];
         break;
      case RowKind::lower:
         result.lambda_lb[id - lb_base_] = w_.u[j];
         break;
      case RowKind::upper:
         result.lambda_ub[id - ub_base_] = w_.u[j];
         break;
      }
   }
   result.active.indices =
       std::span<const int>(w_.active_out.data(), static_cast<std::size_t>(w_.q));
   w_.tmp.noalias() = p_.Q * w_.z;
   result.objective = 0.5 * w_.z.dot(w_.tmp) + p_.c.dot(w_.z);

   // Weakly active rule (docs/qp.md): an inequality whose multiplier, scaled by its row norm, is at
   // most active_tol·max(‖Qz‖∞, ‖c‖∞) is treated as inactive by backward().
   const double scale = std::max({w_.tmp.cwiseAbs().maxCoeff(), p_.c.cwiseAbs().maxCoeff(),
                                  std::numeric_limits<double>::min()});
   w_.n_weak = 0;
   w_.reduced_valid = false;
   for (int j = 0; j < w_.q; ++j) {
      const int id = w_.active[static_cast<std::size_t>(j)];
      bool      weak = false;
      if (kind(id) != RowKind::equality) {
         const double norm = kind(id) == RowKind::general ? 1.0 / w_.g_inv_norm[id - s_.n_eq] : 1.0;
         weak = w_.u[j] * norm <= o_.active_tol * scale;
      }
      w_.weak[static_cast<std::size_t>(j)] = weak ? 1 : 0;
      w_.n_weak += weak ? 1 : 0;
   }
}

Status ActiveSetSolve::run(std::span<const int> warm, Result &result) noexcept {
   result.iterations = 0;
   result.warm_rows = 0;
   result.objective = 0.0;
   result.active.indices = std::span<const int>(w_.active_out.data(), 0);

   if (!all_finite(p_.Q) || !all_finite(p_.c) || !all_finite(p_.A) || !all_finite(p_.b) ||
       !all_finite(p_.G) || !all_finite(p_.h) ||
       (s_.bounds && (any_nan(p_.lb) || any_nan(p_.ub)))) {
      return Status::non_finite_input;
   }
   if (s_.bounds) {
      for (int i = 0; i < n_; ++i) {
         if (p_.lb[i] > p_.ub[i] || p_.lb[i] == infinity || p_.ub[i] == -infinity) {
            return Status::infeasible;
         }
      }
   }

   w_.At = p_.A.transpose();
   w_.Gt = p_.G.transpose();
   for (int i = 0; i < s_.n_ineq; ++i) {
      const double norm = w_.Gt.col(i).norm();
      w_.g_inv_norm[i] = norm > 0.0 ? 1.0 / norm : 1.0;
   }

   const bool seeded = !warm.empty();
   Status     st = factorize(warm);
   if (st == Status::optimal) {
      st = add_equalities();
      if (st == Status::dependent_rows && seeded) {
         // An equality may depend on the seeded bounds rather than on the other equalities:
         // factorize without them (warm rows are still seeded below, as forced additions).
         st = factorize({});
         if (st == Status::optimal) {
            st = add_equalities();
         }
      }
   }
   if (st != Status::optimal) {
      result.z = w_.z;
      return st;
   }

   int iterations = 0;
   if (seeded) {
      seed_warm(warm, result);
   }
   recompute_multipliers();
   if (seeded) {
      if (!drop_negative(iterations)) {
         result.iterations = iterations;
         finish(result);
         return Status::iteration_limit;
      }
   }

   // Goldfarb–Idnani main loop: add the most violated row p, taking partial steps (and drops)
   // whenever an inequality multiplier would become negative first.
   for (;;) {
      const int p = most_violated();
      if (p < 0) {
         result.iterations = iterations;
         finish(result);
         return Status::optimal;
      }
      double u_p = 0.0;
      double s = violation(p);
      for (;;) {
         if (iterations >= o_.max_iterations) {
            result.iterations = iterations;
            finish(result);
            return Status::iteration_limit;
         }
         compute_d(p);
         const double d2 = directions();
         const int    q = w_.q;
         // Largest dual step keeping every inequality multiplier ≥ 0.
         double t1 = infinity;
         int    block = -1;
         for (int j = 0; j < q; ++j) {
            if (w_.r[j] > 0.0 && w_.active[static_cast<std::size_t>(j)] >= s_.n_eq) {
               const double ratio = std::max(w_.u[j], 0.0) / w_.r[j];
               if (ratio < t1) {
                  t1 = ratio;
                  block = j;
               }
            }
         }
         const double t2 = d2 > 0.0 ? std::max(s, 0.0) / d2 : infinity;
         const double t = std::min(t1, t2);
         if (t == infinity) {
            // p is a combination of active rows with nonnegative weights and still violated.
            result.iterations = iterations;
            result.z = w_.z;
            return Status::infeasible;
         }
         if (d2 > 0.0) {
            w_.z.noalias() -= t * w_.step;
         }
         if (q > 0) {
            w_.u.head(q).noalias() -= t * w_.r.head(q);
         }
         u_p += t;
         ++iterations;
         if (t2 <= t1) {
            add_to_factors(p, u_p);
            break;
         }
         const int id = w_.active[static_cast<std::size_t>(block)];
         w_.in_active[static_cast<std::size_t>(id)] = 0;
         detail::drop_from_factors(w_.J, w_.R, w_.q, w_.active.data(), w_.u.data(), block);
         s = violation(p);
      }
   }
}

} // namespace

Status Solver::solve(const Problem &problem) noexcept {
   return solve(problem, {});
}

Status Solver::solve(const Problem &problem, std::span<const int> warm_active) noexcept {
   if (!work_) {
      result_.status = Status::not_prepared;
      return result_.status;
   }
   Workspace &w = *work_;
   w.factors_valid = false;
   const Sizes &s = sizes_;
   const bool ok = problem.Q.rows() == s.n && problem.Q.cols() == s.n && problem.c.size() == s.n &&
                   problem.A.rows() == s.n_eq && problem.A.cols() == s.n &&
                   problem.b.size() == s.n_eq && problem.G.rows() == s.n_ineq &&
                   problem.G.cols() == s.n && problem.h.size() == s.n_ineq &&
                   (!s.bounds || (problem.lb.size() == s.n && problem.ub.size() == s.n));
   if (!ok) {
      result_.status = Status::not_prepared;
      return result_.status;
   }
   ActiveSetSolve run(w, s, options_, problem);
   result_.status = run.run(warm_active, result_);
   w.factors_valid = result_.status == Status::optimal;
   return result_.status;
}

} // namespace segue::qp
