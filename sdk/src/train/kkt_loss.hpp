// The per-batch training loss (the solution loss, eq. 6 and the reference variant) and its gradient
// dL/dW, by closed form or through the differentiable QP. Internal to segue::train.
#pragma once

#include "segue/qp/solver.hpp"
#include "segue/train/trainer.hpp"

#include <Eigen/Cholesky>

#include <vector>

namespace segue::train {

class KktLoss {
 public:
   // Precomputes everything that depends only on the data. Throws std::invalid_argument on sizes.
   KktLoss(const BlendLayout      &layout,
           std::span<const Sample> samples,
           Loss                    loss,
           SolverPath              path, // resolved: closed_form or qp
           bool                    diagonal_model,
           int                     capacity);

   // Forward the model on the samples `indices` (≤ capacity), fill dL/dW into ws, and return the
   // SUM of the per-sample losses. The caller then runs model.backward_batch(ws, grad).
   double evaluate(const weights::WeightModel      &model,
                   std::span<const int>             indices,
                   weights::WeightModel::Workspace &ws);

   // When set (n_y entries), the solution loss's residuals of every evaluated sample are added to
   // it component by component: per-quantity losses (train::quantity_losses).
   Eigen::VectorXd *component_losses = nullptr;

 private:
   double sample_closed_solution_diag(const Eigen::Ref<const Eigen::VectorXd> &w,
                                      int                                      i,
                                      Eigen::Ref<Eigen::VectorXd>              dw);
   double sample_closed_solution_full(const weights::WeightModel      &model,
                                      weights::WeightModel::Workspace &ws,
                                      int                              b,
                                      int                              i);
   // Solution loss of y* against ỹ of sample i; leaves dL/dy* in gy_.
   double solution_residual(int i);
   double sample_closed_paper_diag(const Eigen::Ref<const Eigen::VectorXd> &w,
                                   int                                      i,
                                   Eigen::Ref<Eigen::VectorXd>              dw);
   double sample_closed_paper_full(const weights::WeightModel      &model,
                                   weights::WeightModel::Workspace &ws,
                                   int                              b,
                                   int                              i);
   double sample_closed_reference_diag(const Eigen::Ref<const Eigen::VectorXd> &w,
                                       int                                      i,
                                       Eigen::Ref<Eigen::VectorXd>              dw);
   double sample_qp(const Eigen::MatrixXd &W, int i, Eigen::MatrixXd &dW, int position);

   Loss                Loss_;
   SolverPath          path_;
   bool                diagonal_;
   int                 n_z_, n_y_;
   Eigen::MatrixXd     Pi_, P_;
   Eigen::MatrixXd     z_hat_, z_tilde_, d_; // n_z × N; d = z̃ − ẑ
   std::vector<double> phases_, batch_phases_;
   std::vector<int>    y_of_z_;      // the y entry (quantity component) of every z entry
   Eigen::MatrixXd     E_, y_tilde_; // n_z × n_y; n_y × N (ỹ: z̃'s first entry per component)
   Eigen::VectorXd     inv_sigma2_;  // n_y: 1/σ² of the component's quantity (solution loss)
   Eigen::VectorXd     channels_of_y_; // n_y: how many z entries share each y entry
   bool                bounded_ = false;
   Eigen::MatrixXd     y_lower_, y_upper_; // n_y × N when bounded_ (±infinity: none)
   std::vector<int>    first_z_of_y_;      // the z entry that carries y entry j's bound
   // scratch
   Eigen::VectorXd              u_, r_, e_, g_, ysum_, ynum_, ystar_, ybar_, gy_, by_;
   Eigen::MatrixXd              Wd_, dW_scratch_, WE_, M_;
   Eigen::LDLT<Eigen::MatrixXd> ldlt_;
   qp::Solver                   solver_;
   qp::Problem                  problem_;
   qp::BlendGradient            blend_grad_;
};

} // namespace segue::train
