#include "kkt_loss.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace segue::train {

KktLoss::KktLoss(const BlendLayout      &layout,
                 std::span<const Sample> samples,
                 Loss                    loss,
                 SolverPath              path,
                 bool                    diagonal_model,
                 int                     capacity)
    : Loss_(loss), path_(path), diagonal_(diagonal_model), n_z_(layout.n_z), n_y_(layout.n_y),
      Pi_(layout.dense_projector()), P_(layout.P), E_(layout.E), ldlt_(layout.n_y) {
   const int N = int(samples.size());
   z_hat_.resize(n_z_, N);
   z_tilde_.resize(n_z_, N);
   phases_.resize(N);
   for (int i = 0; i < N; ++i) {
      const auto &s = samples[i];
      if (s.z_hat.size() != n_z_ || s.z_tilde.size() != n_z_)
         throw std::invalid_argument(
             fmt::format("sample {}: z_hat has {} and z_tilde {} entries; the layout has n_z = {}",
                         i, s.z_hat.size(), s.z_tilde.size(), n_z_));
      if (!s.z_hat.allFinite() || !s.z_tilde.allFinite() || !std::isfinite(s.phase))
         throw std::invalid_argument(
             fmt::format("sample {}: non-finite phase, z_hat or z_tilde", i));
      z_hat_.col(i) = s.z_hat;
      z_tilde_.col(i) = s.z_tilde;
      phases_[i] = s.phase;
   }
   d_ = z_tilde_ - z_hat_;
   bounded_ = has_bounds(samples);
   if (bounded_) {
      constexpr double infinity = std::numeric_limits<double>::infinity();
      y_lower_.setConstant(n_y_, N, -infinity);
      y_upper_.setConstant(n_y_, N, infinity);
      for (int i = 0; i < N; ++i) {
         const auto &s = samples[i];
         for (const auto &[given, into] :
              {std::pair{&s.y_lower, &y_lower_}, std::pair{&s.y_upper, &y_upper_}}) {
            if (given->size() == 0)
               continue;
            if (given->size() != n_y_ || given->hasNaN())
               throw std::invalid_argument(fmt::format(
                   "sample {}: bounds have {} entries (NaN: none allowed); the layout has n_y = {}",
                   i, given->size(), n_y_));
            into->col(i) = *given;
         }
         if ((y_lower_.col(i).array() > y_upper_.col(i).array()).any())
            throw std::invalid_argument(
                fmt::format("sample {}: a lower bound is above its upper bound", i));
      }
   }
   batch_phases_.resize(capacity);
   y_of_z_ = layout.y_of_z;
   y_tilde_.resize(n_y_, N);
   channels_of_y_ = Eigen::VectorXd::Zero(n_y_);
   for (int a = n_z_ - 1; a >= 0; --a) {
      y_tilde_.row(y_of_z_[a]) = z_tilde_.row(a);
      channels_of_y_[y_of_z_[a]] += 1.0;
   }
   inv_sigma2_.resize(n_y_);
   const auto sigma = quantity_scales(layout, samples);
   for (std::size_t q = 0; q < layout.quantities.size(); ++q) {
      const auto &quantity = layout.quantities[q];
      inv_sigma2_.segment(quantity.y_offset, quantity.tangent_dim)
          .setConstant(1.0 / (sigma[q] * sigma[q]));
   }
   gy_.resize(n_y_);
   by_.resize(n_y_);
   WE_.resize(n_z_, n_y_);
   M_.resize(n_y_, n_y_);
   u_.resize(n_z_);
   r_.resize(n_z_);
   e_.resize(n_z_);
   g_.resize(n_z_);
   ysum_.resize(n_y_);
   ynum_.resize(n_y_);
   ystar_.resize(n_y_);
   ybar_.resize(n_y_);
   Wd_ = Eigen::MatrixXd::Zero(n_z_, n_z_);
   dW_scratch_ = Eigen::MatrixXd::Zero(n_z_, n_z_);
   if (bounded_ && path_ != SolverPath::qp)
      throw std::invalid_argument("bounded samples need the QP path");
   if (path_ == SolverPath::qp) {
      const qp::Sizes sizes{n_z_, int(P_.rows()), 0, bounded_};
      qp::Options     options;
      // Round-off multipliers of a bound that is just reached must not count as active.
      options.active_tol = 1e-9;
      solver_.prepare(sizes, bounded_ ? options : qp::Options{});
      problem_.resize(sizes);
      problem_.A = P_;
      problem_.b.setZero();
      blend_grad_.resize(n_z_);
      // One z entry per y component carries its bound; the equalities P z = 0 carry it to the
      // others (bounding every copy would only add dependent rows).
      first_z_of_y_.assign(n_y_, -1);
      for (int a = 0; a < n_z_; ++a)
         if (first_z_of_y_[y_of_z_[a]] < 0)
            first_z_of_y_[y_of_z_[a]] = a;
      if (bounded_) {
         problem_.lb.setConstant(-std::numeric_limits<double>::infinity());
         problem_.ub.setConstant(std::numeric_limits<double>::infinity());
      }
   }
}

double KktLoss::evaluate(const weights::WeightModel      &model,
                         std::span<const int>             indices,
                         weights::WeightModel::Workspace &ws) {
   const int B = int(indices.size());
   for (int b = 0; b < B; ++b)
      batch_phases_[b] = phases_[indices[b]];
   // The closed-form paper loss has a rank-one dL/dW: full models that can then skip W do.
   ws.factored = path_ != SolverPath::qp && Loss_ != Loss::reference && !diagonal_ &&
                 model.factored_gradients();
   model.forward_batch(std::span<const double>(batch_phases_.data(), B), ws);
   double sum = 0.0;
   for (int b = 0; b < B; ++b) {
      const int i = indices[b];
      if (path_ == SolverPath::qp) {
         if (diagonal_) {
            Wd_.diagonal() = ws.w_diag.col(b);
            sum += sample_qp(Wd_, i, dW_scratch_, b);
            ws.dw_diag.col(b) = g_; // sample_qp leaves diag(dL/dW) in g_ for diagonal models
         } else {
            sum += sample_qp(ws.W[b], i, ws.dW[b], b);
         }
      } else if (Loss_ == Loss::solution) {
         if (diagonal_)
            sum += sample_closed_solution_diag(ws.w_diag.col(b), i, ws.dw_diag.col(b));
         else
            sum += sample_closed_solution_full(model, ws, b, i);
      } else if (Loss_ == Loss::paper) {
         if (diagonal_)
            sum += sample_closed_paper_diag(ws.w_diag.col(b), i, ws.dw_diag.col(b));
         else
            sum += sample_closed_paper_full(model, ws, b, i);
      } else {
         sum += sample_closed_reference_diag(ws.w_diag.col(b), i, ws.dw_diag.col(b));
      }
   }
   return sum;
}

double KktLoss::solution_residual(int i) {
   double L = 0.0;
   for (int j = 0; j < n_y_; ++j) {
      const double e = y_tilde_(j, i) - ystar_[j];
      L += inv_sigma2_[j] * e * e;
      if (component_losses != nullptr)
         (*component_losses)[j] += inv_sigma2_[j] * e * e;
      gy_[j] = -2.0 * inv_sigma2_[j] * e;
   }
   return L;
}

// Solution loss, diagonal W: y*_j = Σ w_a ẑ_a / S_j over the z entries a of component j (S_j = Σ
// w_a), dy*_j/dw_a = (ẑ_a − y*_j) / S_j.
double KktLoss::sample_closed_solution_diag(const Eigen::Ref<const Eigen::VectorXd> &w,
                                            int                                      i,
                                            Eigen::Ref<Eigen::VectorXd>              dw) {
   const auto z_hat = z_hat_.col(i);
   ysum_.setZero();
   ynum_.setZero();
   for (int a = 0; a < n_z_; ++a) {
      ysum_[y_of_z_[a]] += w[a];
      ynum_[y_of_z_[a]] += w[a] * z_hat[a];
   }
   ystar_ = ynum_.cwiseQuotient(ysum_);
   const double L = solution_residual(i);
   for (int a = 0; a < n_z_; ++a) {
      const int j = y_of_z_[a];
      dw[a] = gy_[j] * (z_hat[a] - ystar_[j]) / ysum_[j];
   }
   return L;
}

// Solution loss, full W: M y* = EᵀWẑ with M = EᵀWE; with λ = M⁻¹ dL/dy*, dL/dW = (Eλ)(ẑ − E y*)ᵀ,
// rank one. W is read only through products W x (factored models never form it).
double KktLoss::sample_closed_solution_full(const weights::WeightModel      &model,
                                            weights::WeightModel::Workspace &ws,
                                            int                              b,
                                            int                              i) {
   for (int j = 0; j < n_y_; ++j)
      model.batch_multiply(ws, b, E_.col(j), WE_.col(j));
   M_.noalias() = E_.transpose() * WE_;
   model.batch_multiply(ws, b, z_hat_.col(i), u_);
   by_.noalias() = E_.transpose() * u_;
   ldlt_.compute(M_);
   ystar_ = ldlt_.solve(by_);
   const double L = solution_residual(i);
   ybar_ = ldlt_.solve(gy_); // λ
   r_.noalias() = E_ * ybar_;
   e_.noalias() = z_hat_.col(i) - E_ * ystar_;
   if (ws.factored) {
      ws.dW_left.col(b) = r_;
      ws.dW_right.col(b) = e_;
   } else {
      ws.dW[b].noalias() = r_ * e_.transpose();
   }
   return L;
}

// eq. (6) by stationarity: r = Π W (z̃ − ẑ), L = ‖r‖², dL/dW = 2 r (z̃ − ẑ)ᵀ (Π r = r).
double KktLoss::sample_closed_paper_diag(const Eigen::Ref<const Eigen::VectorXd> &w,
                                         int                                      i,
                                         Eigen::Ref<Eigen::VectorXd>              dw) {
   u_ = w.cwiseProduct(d_.col(i));
   r_.noalias() = Pi_ * u_;
   dw = 2.0 * r_.cwiseProduct(d_.col(i));
   return r_.squaredNorm();
}

double KktLoss::sample_closed_paper_full(const weights::WeightModel      &model,
                                         weights::WeightModel::Workspace &ws,
                                         int                              b,
                                         int                              i) {
   model.batch_multiply(ws, b, d_.col(i), u_);
   r_.noalias() = Pi_ * u_;
   if (ws.factored) {
      ws.dW_left.col(b) = 2.0 * r_;
      ws.dW_right.col(b) = d_.col(i);
   } else {
      ws.dW[b].noalias() = 2.0 * r_ * d_.col(i).transpose();
   }
   return r_.squaredNorm();
}

// Reference loss with diagonal W: z*_i = y*_{q(i)} = Σ w ẑ / Σ w over the entries of that quantity
// component; L = ‖W (z̃ − z*)‖.
double KktLoss::sample_closed_reference_diag(const Eigen::Ref<const Eigen::VectorXd> &w,
                                             int                                      i,
                                             Eigen::Ref<Eigen::VectorXd>              dw) {
   const auto z_hat = z_hat_.col(i);
   const auto z_tilde = z_tilde_.col(i);
   ysum_.setZero();
   ynum_.setZero();
   for (int a = 0; a < n_z_; ++a) {
      ysum_[y_of_z_[a]] += w[a];
      ynum_[y_of_z_[a]] += w[a] * z_hat[a];
   }
   ystar_ = ynum_.cwiseQuotient(ysum_);
   for (int a = 0; a < n_z_; ++a) {
      e_[a] = z_tilde[a] - ystar_[y_of_z_[a]];
      u_[a] = w[a] * e_[a];
   }
   const double L = u_.norm();
   if (!(L > 0.0)) {
      dw.setZero();
      return 0.0;
   }
   ybar_.setZero();
   for (int a = 0; a < n_z_; ++a) {
      const double g = u_[a] / L;
      dw[a] = g * e_[a];
      ybar_[y_of_z_[a]] -= w[a] * g; // dL/dz*_a = −w_a g_a, summed per quantity component
   }
   for (int a = 0; a < n_z_; ++a) {
      const int j = y_of_z_[a];
      dw[a] += ybar_[j] * (z_hat[a] - ystar_[j]) / ysum_[j];
   }
   return L;
}

// Through the QP: z* from the solver, dL/dW = ∂L/∂W|explicit + backward_blend(∂L/∂z*).
// For diagonal models the diagonal of dL/dW is left in g_.
double KktLoss::sample_qp(const Eigen::MatrixXd &W, int i, Eigen::MatrixXd &dW, int position) {
   problem_.Q = W;
   problem_.c.noalias() = -W * z_hat_.col(i);
   if (bounded_)
      for (int j = 0; j < n_y_; ++j) {
         problem_.lb[first_z_of_y_[j]] = y_lower_(j, i);
         problem_.ub[first_z_of_y_[j]] = y_upper_(j, i);
      }
   const qp::Status status = solver_.solve(problem_);
   if (status != qp::Status::optimal)
      throw std::runtime_error(fmt::format(
          "training sample {} (batch position {}, phase {}): the blend QP failed ({}); check that "
          "W is positive definite (weights not saturated to 0) or use the closed form",
          i, position, phases_[i], qp::to_string(status)));
   const auto &z_star = solver_.result().z;
   e_ = z_tilde_.col(i) - z_star;
   double L = 0.0;
   if (Loss_ == Loss::solution) {
      // y* = the mean of z* over each component's entries (equal, by the equalities); dL/dz*
      // spreads dL/dy* evenly over them (any split gives the same dL/dW: the difference is in
      // range(Pᵀ)).
      ystar_.noalias() = E_.transpose() * z_star;
      ystar_ = ystar_.cwiseQuotient(channels_of_y_);
      L = solution_residual(i);
      gy_ = gy_.cwiseQuotient(channels_of_y_);
      g_.noalias() = E_ * gy_;
      solver_.backward_blend(g_, W, z_hat_.col(i), blend_grad_);
      if (diagonal_)
         g_ = blend_grad_.dW.diagonal();
      else
         dW = blend_grad_.dW;
   } else if (Loss_ == Loss::paper) {
      u_.noalias() = W * e_;
      r_.noalias() = Pi_ * u_;
      L = r_.squaredNorm();
      g_.noalias() = -2.0 * W * r_; // dL/dz*
      solver_.backward_blend(g_, W, z_hat_.col(i), blend_grad_);
      if (diagonal_) {
         g_ = 2.0 * r_.cwiseProduct(e_) + blend_grad_.dW.diagonal();
      } else {
         dW.noalias() = 2.0 * r_ * e_.transpose();
         dW += blend_grad_.dW;
      }
   } else {
      u_.noalias() = W * e_;
      L = u_.norm();
      if (!(L > 0.0)) {
         if (diagonal_)
            g_.setZero();
         else
            dW.setZero();
         return 0.0;
      }
      r_ = u_ / L;            // dL/du
      g_.noalias() = -W * r_; // dL/dz*
      solver_.backward_blend(g_, W, z_hat_.col(i), blend_grad_);
      if (diagonal_) {
         g_ = r_.cwiseProduct(e_) + blend_grad_.dW.diagonal();
      } else {
         dW.noalias() = r_ * e_.transpose();
         dW += blend_grad_.dW;
      }
   }
   return L;
}

} // namespace segue::train
