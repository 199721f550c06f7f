// Training a WeightModel on demonstrations with the KKT loss of eq. (6) (docs/method.md §4).
//
// One Sample per demonstrated control step (several demonstrations: concatenate their samples). The
// loss of one sample, with W = W(s; θ), z* = E y* the blend QP's solution (Q = W, c = −W ẑ, P z =
// 0) and ỹ the demonstrated displacement (z̃ = E ỹ):
//   Loss::solution   Σ_q ‖ỹ_q − y*_q‖² / σ_q²   (the default: depends on W only through y*)
//   Loss::paper      ‖Π W (z̃ − z*)‖²   (eq. 6, squared, with the projector Π of the layout)
//   Loss::reference  ‖W (z̃ − z*)‖₂      (the reference code's variant: not squared, no projector)
// σ_q, one scale per quantity so that metres and radians are comparable: the RMS of the
// demonstrated displacement's components of q over the samples given, floored at 1e-3 of the
// largest σ (1 when nothing moves); see quantity_scales(). paper and reference are small whenever W
// puts its weight on skills that do not output a quantity (their residual scales with that
// quantity's total weight): the solution loss has no such degenerate minimum (docs/learning.md).
// Batch loss = mean over the batch; epoch loss = mean over the epoch's samples.
//
// Solver paths: closed forms where they exist, the differentiable QP otherwise.
//   solution loss: y* = (EᵀWE)⁻¹ EᵀWẑ, per quantity component Σ w ẑ / Σ w for diagonal W;
//   paper loss: Π W (z̃ − z*) = Π W (z̃ − ẑ) by stationarity, for any W: no QP at all;
//   reference loss, diagonal W: z* per quantity = Σ_k w_k ẑ_k / Σ_k w_k (only shared-variable
//   equalities exist in this problem);
//   reference loss, full W, or SolverPath::qp: segue::qp::Solver forward + backward_blend.
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/train/adam.hpp"
#include "segue/weights/weight_model.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace segue::train {

struct Sample {
   double          phase = 0.0; // s ∈ [0, 1]
   Eigen::VectorXd z_hat;       // n_z: every skill's desired displacement, tangent coordinates
   Eigen::VectorXd z_tilde; // n_z: the demonstrated displacement, E·ỹ (replicated per skill block)
   // Skill-space bounds on this step's solution, y_lower ≤ y* ≤ y_upper (n_y, ±infinity: none;
   // both empty: no bounds): a bound b on a quantity's value x is b − x at the step's start. With
   // bounds the blend is the QP min ½(Ey − ẑ)ᵀW(Ey − ẑ) s.t. the bounds, which has no closed form:
   // the trainer solves it with qp::Solver and differentiates it through its active set.
   Eigen::VectorXd y_lower;
   Eigen::VectorXd y_upper;
};

// True when some sample has a finite bound.
bool has_bounds(std::span<const Sample> samples) noexcept;

enum class Loss { solution, paper, reference };
enum class SolverPath { automatic, closed_form, qp };

// "solution", "paper", "reference" (a manifest's /training/loss) and back; nullopt for any other.
const char         *to_string(Loss loss) noexcept;
std::optional<Loss> loss_from_string(std::string_view name) noexcept;
// "auto", "closed_form", "qp" (a manifest's /training/solver) and back; nullopt for any other.
const char               *to_string(SolverPath path) noexcept;
std::optional<SolverPath> solver_path_from_string(std::string_view name) noexcept;

// Called after every epoch (1-based) with that epoch's mean loss; runs on the training thread.
using ProgressCallback = std::function<void(int epoch, double loss)>;

// Where a training stands after some epochs: with the same samples and options, train() resumed
// from it continues exactly as the uninterrupted run would (the shuffling stream is recreated by
// replaying the seeded shuffles of the epochs done).
struct TrainState {
   int                 epoch = 0;    // epochs done, in [0, TrainOptions::epochs]
   Eigen::VectorXd     theta;        // the model's parameters after them
   AdamState           adam;         // the optimiser's moments and step count after them
   std::vector<double> loss_history; // one entry per epoch done
};

// Called with the state after epoch `epoch` (1-based) every checkpoint_every epochs and after the
// last one; runs on the training thread. An exception thrown here ends train() and propagates.
using CheckpointCallback = std::function<void(int epoch, const TrainState &state)>;

struct TrainOptions {
   Loss             loss = Loss::solution;
   int              epochs = 2000;
   int              batch_size = 100;
   std::uint64_t    seed = 1; // mini-batch shuffling (the model's initialisation has its own seed)
   AdamOptions      adam;     // default lr 0.01, cosine decay to 5 %: stable for both losses
   SolverPath       solver = SolverPath::automatic;
   ProgressCallback progress;
   // Continue from this state instead of the model's current parameters (resumed checkpoints).
   std::optional<TrainState> resume;
   int                       checkpoint_every = 0; // > 0: call `checkpoint` every this many epochs
   CheckpointCallback        checkpoint;           // also called after the last epoch when set
};

struct TrainReport {
   std::vector<double> loss_history; // per epoch: mean loss over the epoch's samples (before steps)
   double              final_loss = 0.0; // mean loss over all samples with the final parameters
   double              seconds = 0.0;    // wall time of train()
   SolverPath          solver = SolverPath::closed_form; // the path actually used
   int                 steps = 0;                        // Adam steps taken
};

// The path `requested` resolves to for this model and loss (automatic → closed form when one
// exists; with bounds, the QP). Throws std::invalid_argument when closed_form is requested but none
// exists (reference loss with a full W, or bounded samples).
SolverPath resolve_solver(SolverPath                  requested,
                          Loss                        loss,
                          const weights::WeightModel &model,
                          bool                        bounded = false);

// Trains `model` in place. Throws std::invalid_argument on inconsistent sizes (naming the sample),
// or a `resume` state that does not fit the model and options, and std::runtime_error if the QP
// path meets a QP it cannot solve.
TrainReport train(weights::WeightModel   &model,
                  const BlendLayout      &layout,
                  std::span<const Sample> samples,
                  const TrainOptions     &options);

// σ_q of the solution loss for these samples: one entry per layout quantity.
std::vector<double> quantity_scales(const BlendLayout &layout, std::span<const Sample> samples);

// Fits a diagonal model's skill weights to `targets` (skills × N, at `phases`) by least squares,
// Σ_k (w_k(s) − t_k)² averaged over the samples, with Adam (options.epochs, batch_size, seed, adam;
// not the loss): the initialisation from a per-phase fit (docs/learning.md). Returns the last
// epoch's mean error. Throws std::invalid_argument for a full model or mismatched sizes.
double imitate(weights::WeightModel                    &model,
               std::span<const double>                  phases,
               const Eigen::Ref<const Eigen::MatrixXd> &targets,
               const TrainOptions                      &options);

// Mean loss over `samples` for the current parameters.
double mean_loss(const weights::WeightModel &model,
                 const BlendLayout          &layout,
                 std::span<const Sample>     samples,
                 Loss                        loss,
                 SolverPath                  solver = SolverPath::automatic);

// The solution loss per layout quantity (Σ over q's components of ‖ỹ_q − y*_q‖² / σ_q², mean over
// the samples; their sum is mean_loss(.., Loss::solution)), whatever loss trained the model.
std::vector<double> quantity_losses(const weights::WeightModel &model,
                                    const BlendLayout          &layout,
                                    std::span<const Sample>     samples,
                                    SolverPath                  solver = SolverPath::automatic);

// Mean loss and its gradient dL/dθ (written to grad, size model.n_parameters()): exactly what one
// training step on all samples as a single batch would use. For gradient checks and diagnostics.
double mean_loss_gradient(const weights::WeightModel &model,
                          const BlendLayout          &layout,
                          std::span<const Sample>     samples,
                          Loss                        loss,
                          SolverPath                  solver,
                          Eigen::Ref<Eigen::VectorXd> grad);

} // namespace segue::train
