// Backward pass: implicit differentiation of the KKT system at the final (strongly) active set,
// reusing the forward factors (docs/qp.md §backward). With C the strongly active rows and
// K = [Q Cᵀ; C 0], K[v; w] = [g; 0] gives v = J₂J₂ᵀg and w = R⁻¹J₁ᵀg, both O(n²). Then
//    ∂ℓ/∂c = −v,   ∂ℓ/∂Q = −½(v zᵀ + z vᵀ),   ∂ℓ/∂(rhs of active row i) = wᵢ.
#include "workspace.hpp"

#include <algorithm>

namespace segue::qp {

namespace {

// Factors with the weakly active rows removed: the forward ones when there are none, else a copy
// reduced by Givens drops (cached until the next solve).
struct Factors {
   const Eigen::MatrixXd *J;
   const Eigen::MatrixXd *R;
   const int             *ids;
   int                    q;
};

Factors strong_factors(detail::WorkspaceData &w) noexcept {
   if (w.n_weak == 0) {
      return {&w.J, &w.R, w.active.data(), w.q};
   }
   if (!w.reduced_valid) {
      w.Jb = w.J;
      w.Rb.topLeftCorner(w.q, w.q) = w.R.topLeftCorner(w.q, w.q);
      std::copy_n(w.active.begin(), w.q, w.active_b.begin());
      w.u_b.head(w.q) = w.u.head(w.q);
      w.q_b = w.q;
      // Descending positions keep the not-yet-dropped positions valid.
      for (int j = w.q - 1; j >= 0; --j) {
         if (w.weak[static_cast<std::size_t>(j)] != 0) {
            detail::drop_from_factors(w.Jb, w.Rb, w.q_b, w.active_b.data(), w.u_b.data(), j);
         }
      }
      w.reduced_valid = true;
   }
   return {&w.Jb, &w.Rb, w.active_b.data(), w.q_b};
}

// v = J₂J₂ᵀg into w.bv, w = R⁻¹J₁ᵀg into w.bw.head(q).
Factors solve_adjoint(detail::WorkspaceData                   &w,
                      const Eigen::Ref<const Eigen::VectorXd> &g) noexcept {
   const Factors f = strong_factors(w);
   const auto    n = static_cast<int>(w.bd.size());
   w.bd.noalias() = f.J->transpose() * g;
   const int m = n - f.q;
   if (m > 0) {
      w.bv.noalias() = f.J->rightCols(m) * w.bd.tail(m);
   } else {
      w.bv.setZero();
   }
   if (f.q > 0) {
      w.bw.head(f.q) = w.bd.head(f.q);
      f.R->topLeftCorner(f.q, f.q).triangularView<Eigen::Upper>().solveInPlace(w.bw.head(f.q));
   }
   return f;
}

} // namespace

Status Solver::backward(const Eigen::Ref<const Eigen::VectorXd> &dl_dz, Gradient &out) noexcept {
   if (!work_ || !work_->factors_valid || dl_dz.size() != sizes_.n) {
      return Status::not_prepared;
   }
   if (out.dQ.rows() != sizes_.n || out.dQ.cols() != sizes_.n || out.dc.size() != sizes_.n ||
       out.db.size() != sizes_.n_eq || out.dh.size() != sizes_.n_ineq ||
       out.dlb.size() != sizes_.n || out.dub.size() != sizes_.n) {
      out.resize(sizes_); // allocates: call Gradient::resize(sizes()) once beforehand
   }
   detail::WorkspaceData &w = *work_;
   const Factors          f = solve_adjoint(w, dl_dz);
   const auto            &z = result_.z;
   out.dc = -w.bv;
   out.dQ.noalias() = (-0.5 * w.bv) * z.transpose();
   out.dQ.noalias() -= (0.5 * z) * w.bv.transpose();
   out.db.setZero();
   out.dh.setZero();
   out.dlb.setZero();
   out.dub.setZero();
   const int lb_base = sizes_.n_eq + sizes_.n_ineq;
   const int ub_base = lb_base + sizes_.n;
   for (int j = 0; j < f.q; ++j) {
      const int    id = f.ids[j];
      const double wj = w.bw[j];
      if (id < sizes_.n_eq) {
         out.db[id] = wj;
      } else if (id < lb_base) {
         out.dh[id - sizes_.n_eq] = wj;
      } else if (id < ub_base) {
         out.dlb[id - lb_base] = -wj; // the row is −z_i ≤ −lb_i
      } else {
         out.dub[id - ub_base] = wj;
      }
   }
   return Status::optimal;
}

Status Solver::backward_blend(const Eigen::Ref<const Eigen::VectorXd> &dl_dz,
                              const Eigen::Ref<const Eigen::MatrixXd> &W,
                              const Eigen::Ref<const Eigen::VectorXd> &z_hat,
                              BlendGradient                           &out) noexcept {
   if (!work_ || !work_->factors_valid || dl_dz.size() != sizes_.n || W.rows() != sizes_.n ||
       W.cols() != sizes_.n || z_hat.size() != sizes_.n) {
      return Status::not_prepared;
   }
   if (out.dW.rows() != sizes_.n || out.dW.cols() != sizes_.n || out.dz_hat.size() != sizes_.n) {
      out.resize(sizes_.n); // allocates: call BlendGradient::resize(n) once beforehand
   }
   detail::WorkspaceData &w = *work_;
   solve_adjoint(w, dl_dz);
   // e = ẑ − z*; with Q = W, c = −Wẑ the chain rule gives dW = ½(v eᵀ + e vᵀ), dẑ = W v.
   w.tmp = z_hat - result_.z;
   out.dW.noalias() = (0.5 * w.bv) * w.tmp.transpose();
   out.dW.noalias() += (0.5 * w.tmp) * w.bv.transpose();
   out.dz_hat.noalias() = W * w.bv;
   return Status::optimal;
}

} // namespace segue::qp
