// W(s): the phase-dependent weight matrix of the blend QP (docs/method.md §3, eq. 3, 7, 8).
//
// A WeightModel maps the phase s to an n_z × n_z symmetric positive (semi)definite W laid out like
// z (BlendLayout: skill blocks at z_offset, z_dim wide). It knows nothing of skills beyond that
// layout. Two implementations: DiagonalWeights (eq. 7) and FullWeights (eq. 8–9).
//
// Memory: every per-call value lives in a Workspace made once by make_workspace(); evaluate(),
// skill_weights(), forward_batch() and backward_batch() never allocate. A Workspace belongs to one
// thread; the model itself is only read by those calls, so several threads may share one model,
// each with its own Workspace.
#pragma once

#include "segue/compose/blend_layout.hpp"

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace segue::weights {

// The weight model families, as a task chooses them (/weights/type of a manifest):
// diagonal (DiagonalWeights, eq. 7), full (FullWeights, eq. 8–9, trained after the diagonal model
// it starts from) and phase_table (PhaseTableWeights: fitted per demonstrated phase, no network).
enum class WeightType { diagonal, full, phase_table };
// "diagonal", "full", "phase_table": WeightModel::type() of the model trained for it.
const char *to_string(WeightType type) noexcept;
// Those names, and "baseline", the manifests' older name of phase_table. nullopt for any other.
std::optional<WeightType> weight_type_from_string(std::string_view name) noexcept;

// The part of a BlendLayout a weight model needs: skill blocks and softmax groups.
struct SkillBlocks {
   std::vector<std::string>      names;    // skill names, in z order
   std::vector<int>              z_offset; // per skill
   std::vector<int>              z_dim;    // per skill
   std::vector<int>              group;    // per skill: index into groups
   std::vector<std::vector<int>> groups;   // skill indices of each softmax group
   int                           n_z = 0;

   static SkillBlocks from_layout(const BlendLayout &layout);
   int                n_skills() const noexcept { return int(names.size()); }
};

class WeightModel {
 public:
   // Scratch and forward caches of one caller. Use a Workspace only with the model (or a clone, or
   // a model of the same type, layout and network shapes — for full models the same coupling) whose
   // make_workspace() created it. The public matrices are
   // the batch interface used by the trainer: forward_batch() fills w_diag (always) and W (full
   // models only); the caller fills dw_diag (diagonal models) or dW (full models) with dL/dW and
   // calls backward_batch().
   class Workspace {
    public:
      virtual ~Workspace() = default;
      int                          capacity = 0;
      int                          batch = 0;
      Eigen::MatrixXd              w_diag;  // n_z × capacity: diagonal of W for each sample
      std::vector<Eigen::MatrixXd> W;       // capacity matrices n_z × n_z (full models only)
      Eigen::MatrixXd              dw_diag; // n_z × capacity: dL/dW_ii (diagonal models)
      std::vector<Eigen::MatrixXd> dW;      // capacity matrices n_z × n_z: dL/dW (full models)
      // Rank-one gradients, for models whose factored_gradients() is true. A caller that sets
      // `factored` before forward_batch reads W x through batch_multiply() (W may be left unset)
      // and gives dL/dW = dW_left.col(b) dW_right.col(b)ᵀ instead of dW: O(n_z²) per sample where
      // forming W and using a dense dW costs O(n_z³).
      bool            factored = false;
      Eigen::MatrixXd dW_left, dW_right; // n_z × capacity
   };

   virtual ~WeightModel() = default;

   // "diagonal", "full" or "phase_table", the JSON "type" (to_string(WeightType)).
   virtual std::string type() const = 0;
   // True when W is always diagonal (the trainer then uses w_diag / dw_diag only).
   virtual bool                         is_diagonal() const noexcept = 0;
   const SkillBlocks                   &blocks() const noexcept { return blocks_; }
   int                                  n_z() const noexcept { return blocks_.n_z; }
   int                                  n_skills() const noexcept { return blocks_.n_skills(); }
   virtual std::unique_ptr<WeightModel> clone() const = 0;

   // Flat parameter vector θ (the layout is the model's; the trainer only needs its size).
   virtual int  n_parameters() const noexcept = 0;
   virtual void get_parameters(Eigen::Ref<Eigen::VectorXd> theta) const noexcept = 0;
   virtual void set_parameters(const Eigen::Ref<const Eigen::VectorXd> &theta) noexcept = 0;

   // Not real-time: allocates every buffer for batches of up to `capacity` phases.
   virtual std::unique_ptr<Workspace> make_workspace(int capacity = 1) const = 0;

   // W(s) into W (n_z × n_z, every entry written). [realtime]
   void evaluate(double s, Eigen::Ref<Eigen::MatrixXd> W, Workspace &ws) const noexcept;
   // The diagonal weight w_k of every skill (the softmax output; W's diagonal block k is w_k I),
   // for logs and plots. w has n_skills entries. [realtime]
   void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w, Workspace &ws) const noexcept;

   // Training interface. forward_batch: phases.size() ≤ ws.capacity; fills ws.w_diag (and ws.W).
   // [realtime]
   virtual void forward_batch(std::span<const double> phases, Workspace &ws) const noexcept = 0;
   // Adds dL/dθ, summed over the batch of the last forward_batch, to grad (n_parameters), reading
   // ws.dw_diag (diagonal models) or ws.dW (full models, any n_z × n_z matrix: dL/dW_ij for every
   // entry). [realtime]
   virtual void backward_batch(Workspace &ws, Eigen::Ref<Eigen::VectorXd> grad) const noexcept = 0;
   // True when forward_batch/backward_batch honour Workspace::factored (default: false).
   virtual bool factored_gradients() const noexcept { return false; }
   // y = W x for sample b of the last forward_batch (W from ws.W, or the diagonal, by default).
   // [realtime]
   virtual void batch_multiply(Workspace                               &ws,
                               int                                      b,
                               const Eigen::Ref<const Eigen::VectorXd> &x,
                               Eigen::Ref<Eigen::VectorXd>              y) const noexcept;
   // Convenience for tests: dL/dθ of a scalar L with dL/dW = dL_dW at phase s (added to grad).
   void gradient(double                                   s,
                 const Eigen::Ref<const Eigen::MatrixXd> &dL_dW,
                 Eigen::Ref<Eigen::VectorXd>              grad,
                 Workspace                               &ws) const noexcept;

   // {"format": "segue.weights", "version": 1, "type": ..., "skills": [...], ...}. The caller
   // writes the file (atomically) and may add keys of its own; from_json ignores unknown keys.
   virtual nlohmann::json to_json() const = 0;

 protected:
   explicit WeightModel(SkillBlocks blocks) : blocks_(std::move(blocks)) {}
   // Per-skill weights of sample b of the last forward_batch into w.
   virtual void   batch_skill_weights(const Workspace            &ws,
                                      int                         b,
                                      Eigen::Ref<Eigen::VectorXd> w) const noexcept = 0;
   nlohmann::json json_header() const;
   SkillBlocks    blocks_;
};

// Reads either model type; checks the skill names, block sizes and groups against `layout` and
// throws std::invalid_argument with the JSON pointer of the first mismatch.
std::unique_ptr<WeightModel> weight_model_from_json(const nlohmann::json &json,
                                                    const BlendLayout    &layout);

} // namespace segue::weights
