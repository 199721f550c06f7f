// Full W (eq. 8–9): diagonal blocks w_k I from an embedded diagonal model, off-diagonal blocks from
// a second network through the PSD block construction, built skill by skill in z order.
//
// For k = 2..K, Y = the top-left block of skills 1..k−1 (already built), Z = w_k I, and
//     X_k = L_Y K_k Z^½,   K_k = v_k U_k / ‖U_k‖_F,   U_k = tanh(head),   v_k = v_max ·
//     sigmoid(head),
// with L_Y the Cholesky factor of Y (Y = L_Y L_Yᵀ) instead of the paper's symmetric Y^½: any factor
// keeps the Schur complement Z − XᵀY⁻¹X = Z^½(I − K_kᵀK_k)Z^½ ⪰ 0, and this one needs no
// eigensolver. It makes the factor of the whole W block lower triangular with row block k equal to
//     [ √w_k K_kᵀ,  √w_k chol(I − K_kᵀK_k) ],
// so W = L Lᵀ exactly, and full gradients (through Y and Z, unlike the reference's stop-gradient)
// are the chain rule through a product, a small Cholesky factor and the heads.
//
// Guard against the collapse of docs/method.md §6: v_max < 1 bounds ‖K_k‖₂ ≤ v_max, so every Schur
// complement is ⪰ w_k (1 − v_max²) I and W stays well away from singular (docs/learning.md).
// The offdiag network's outputs: K−1 norm logits (v_2..v_K), then U_2, …, U_K, each
// (Σ_{j<k} z_dim_j) × z_dim_k in row-major order (the reference's layout).
//
// Coupling::groups keeps only the rows of U_k (and so of K_k) of earlier skills in skill k's
// softmax group: W is then block diagonal per group (after the permutation that sorts z by group),
// since by induction the factor's row block of a skill is non-zero only on its group's columns.
// Skills of different groups drive different variables, and a coupling between them only ties one
// subsystem's command to the other's skill disagreements; the network then outputs the kept rows
// only, (Σ_{j<k, same group} z_dim_j) × z_dim_k per skill, in the same order.
#pragma once

#include "segue/weights/diagonal_weights.hpp"

#include <optional>
#include <string_view>

namespace segue::weights {

// Which off-diagonal blocks of W are learnt: between every pair of skills (the paper's), or only
// between skills of the same softmax group.
enum class Coupling { all, groups };
const char             *to_string(Coupling coupling) noexcept;
std::optional<Coupling> coupling_from_string(std::string_view name) noexcept; // "all" | "groups"

struct FullOptions {
   std::vector<int> hidden{20, 20};
   Activation       activation = Activation::silu;
   double           negative_slope = 0.01;
   double           v_max = 0.9; // < 1: bound on ‖K_k‖₂ (the collapse guard)
   Coupling         coupling = Coupling::all;
   // Initialisation, so that the untrained full model is close to its diagonal model: the last
   // layer's weights are scaled by `output_scale` and the norm logits start at `norm_bias`
   // (v ≈ v_max · sigmoid(norm_bias)).
   double output_scale = 0.1;
   double norm_bias = -3.0;
};

class FullWeights final : public WeightModel {
 public:
   // Diagonal part copied from a (trained) diagonal model, off-diagonal network initialised from
   // seed.
   FullWeights(const DiagonalWeights &diagonal, const FullOptions &options, std::uint64_t seed);
   // Given networks (used by the JSON reader); offdiag has offdiag_output_size(blocks, coupling)
   // outputs.
   FullWeights(Mlp offdiag, DiagonalWeights diagonal, double v_max, Coupling coupling);

   static int offdiag_output_size(const SkillBlocks &blocks, Coupling coupling);

   std::string                  type() const override { return to_string(WeightType::full); }
   bool                         is_diagonal() const noexcept override { return false; }
   std::unique_ptr<WeightModel> clone() const override;
   // θ = [θ_diagonal, θ_offdiag].
   int  n_parameters() const noexcept override;
   void get_parameters(Eigen::Ref<Eigen::VectorXd> theta) const noexcept override;
   void set_parameters(const Eigen::Ref<const Eigen::VectorXd> &theta) noexcept override;
   std::unique_ptr<Workspace> make_workspace(int capacity = 1) const override;
   void forward_batch(std::span<const double> phases, Workspace &ws) const noexcept override;
   void backward_batch(Workspace &ws, Eigen::Ref<Eigen::VectorXd> grad) const noexcept override;
   // With ws.factored, W = L Lᵀ is never formed: W x = L (Lᵀ x), and dL/dL from the rank-one dL/dW.
   bool           factored_gradients() const noexcept override { return true; }
   void           batch_multiply(Workspace                               &ws,
                                 int                                      b,
                                 const Eigen::Ref<const Eigen::VectorXd> &x,
                                 Eigen::Ref<Eigen::VectorXd>              y) const noexcept override;
   nlohmann::json to_json() const override;

   const DiagonalWeights &diagonal() const noexcept { return diagonal_; }
   const Mlp             &offdiag() const noexcept { return offdiag_; }
   double                 v_max() const noexcept { return v_max_; }
   Coupling               coupling() const noexcept { return coupling_; }

 protected:
   void batch_skill_weights(const Workspace            &ws,
                            int                         b,
                            Eigen::Ref<Eigen::VectorXd> w) const noexcept override;

 private:
   struct FullWorkspace;
   DiagonalWeights  diagonal_;
   Mlp              offdiag_;
   double           v_max_;
   Coupling         coupling_;
   std::vector<int> u_offset_; // per skill k ≥ 1: start of U_k in the offdiag output (k−1 + ...)
   // per skill k ≥ 1: the z entries [first, first + count) of the earlier skills coupled to k
   std::vector<std::vector<std::pair<int, int>>> coupled_;
   std::vector<int> n_coupled_; // per skill k ≥ 1: the entries of those ranges
};

} // namespace segue::weights
