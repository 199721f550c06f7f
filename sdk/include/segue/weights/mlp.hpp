// A small fully connected network with hand-written forward and backward passes (docs/method.md §3:
// the reference maps the phase s through 1→20→20→out, SiLU, no output activation).
//
// Parameters live in one flat vector, layer by layer: the weight (out × in, row-major, as in the
// JSON and in PyTorch) then the bias. Gradients use the same layout. Forward and backward work on a
// batch of column vectors and touch only a preallocated Mlp::Cache, so they never allocate.
#pragma once

#include "segue/weights/random.hpp"

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace segue::weights {

enum class Activation { identity, silu, tanh, leaky_relu };

// JSON spelling of the reference's format: "identity", "silu", "tanh", "leaky_relu(<slope>)".
std::string activation_name(Activation activation, double negative_slope = 0.01);
// The one reader of that spelling (networks in JSON, the manifest's /weights/activation): also
// "linear" for identity, and "leaky_relu" with the slope 0.01. The slope goes to *negative_slope
// when given. Throws std::invalid_argument saying what is wrong with `name` (without a location).
Activation activation_from_string(std::string_view name, double *negative_slope = nullptr);

struct MlpArchitecture {
   std::vector<int> sizes{1, 20, 20, 1}; // input, hidden..., output; at least 2 entries, all ≥ 1
   Activation       activation = Activation::silu; // between layers; the output layer is linear
   double           negative_slope = 0.01;         // LeakyReLU only
};

class Mlp {
 public:
   // Forward values of one batch, needed by backward. Sized once by make_cache(); forward() and
   // backward() accept any batch size up to the capacity.
   struct Cache {
      int                          capacity = 0;
      int                          batch = 0;
      std::vector<Eigen::MatrixXd> pre;  // pre-activation of each layer, layer_out × capacity
      std::vector<Eigen::MatrixXd> post; // post[0] = input, post[l+1] = activation of layer l
      Eigen::MatrixXd              delta, delta_next; // backward scratch, widest × capacity
      // The network's output for the last forward(): n_outputs × batch.
      Eigen::Block<const Eigen::MatrixXd> output() const {
         return Eigen::Block<const Eigen::MatrixXd>(post.back(), 0, 0, post.back().rows(), batch);
      }
   };

   Mlp() = default;
   // All parameters zero; call initialize() or set parameters().
   explicit Mlp(MlpArchitecture architecture);

   // PyTorch's default for nn.Linear: weight and bias uniform in ±1/√fan_in, drawn from `random`.
   void initialize(Random &random);

   const MlpArchitecture &architecture() const noexcept { return arch_; }
   int                    n_inputs() const noexcept { return arch_.sizes.front(); }
   int                    n_outputs() const noexcept { return arch_.sizes.back(); }
   int                    n_layers() const noexcept { return int(arch_.sizes.size()) - 1; }
   int                    n_parameters() const noexcept { return int(params_.size()); }
   Eigen::VectorXd       &parameters() noexcept { return params_; }
   const Eigen::VectorXd &parameters() const noexcept { return params_; }

   // Views into the flat parameter vector (weight is out × in).
   using RowMajorMap =
       Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
   RowMajorMap                       weight(int layer) const noexcept;
   Eigen::Map<const Eigen::VectorXd> bias(int layer) const noexcept;

   Cache make_cache(int capacity) const;

   // input: n_inputs × B, B ≤ cache.capacity. Result in cache.output(). [realtime]
   void forward(const Eigen::Ref<const Eigen::MatrixXd> &input, Cache &cache) const noexcept;
   // d_output: n_outputs × B for the batch of the last forward(). Adds dL/dθ (summed over the
   // batch) to grad (size n_parameters). When d_input is non-null it receives dL/d(input), n_inputs
   // × B (it must have at least B columns). [realtime]
   void backward(const Eigen::Ref<const Eigen::MatrixXd> &d_output,
                 Cache                                   &cache,
                 Eigen::Ref<Eigen::VectorXd>              grad,
                 Eigen::MatrixXd                         *d_input = nullptr) const noexcept;

   // The reference's format: {"activation": "silu", "layers": [{"weight": [[...]], "bias":
   // [...]}]}.
   nlohmann::json to_json() const;
   // Throws std::invalid_argument naming the JSON pointer `where` of the offending entry.
   static Mlp from_json(const nlohmann::json &json, const std::string &where = "");

 private:
   MlpArchitecture  arch_;
   Eigen::VectorXd  params_;
   std::vector<int> offsets_; // start of each layer's weight in params_
};

} // namespace segue::weights
