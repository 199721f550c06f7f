#include "segue/weights/mlp.hpp"

#include "json_checks.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace segue::weights {

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double sigmoid(double x) noexcept {
   return 1.0 / (1.0 + std::exp(-x));
}

// In place: x ← act(x).
void activate(Activation a, double slope, Eigen::Ref<Eigen::MatrixXd> x) noexcept {
   switch (a) {
   case Activation::identity:
      return;
   case Activation::silu:
      x = x.unaryExpr([](double v) { return v * sigmoid(v); });
      return;
   case Activation::tanh:
      x = x.array().tanh().matrix();
      return;
   case Activation::leaky_relu:
      x = x.unaryExpr([slope](double v) { return v > 0.0 ? v : slope * v; });
      return;
   }
}

// delta ← delta ⊙ act'(pre).
void scale_by_derivative(Activation                               a,
                         double                                   slope,
                         const Eigen::Ref<const Eigen::MatrixXd> &pre,
                         Eigen::Ref<Eigen::MatrixXd>              delta) noexcept {
   switch (a) {
   case Activation::identity:
      return;
   case Activation::silu:
      delta.array() *= pre.unaryExpr([](double v) {
                             const double s = sigmoid(v);
                             return s * (1.0 + v * (1.0 - s));
                          })
                           .array();
      return;
   case Activation::tanh:
      delta.array() *= 1.0 - pre.array().tanh().square();
      return;
   case Activation::leaky_relu:
      delta.array() *= pre.unaryExpr([slope](double v) { return v > 0.0 ? 1.0 : slope; }).array();
      return;
   }
}

} // namespace

Activation activation_from_string(std::string_view name, double *negative_slope) {
   double slope = 0.01;
   if (negative_slope != nullptr)
      *negative_slope = slope;
   if (name == "silu")
      return Activation::silu;
   if (name == "tanh")
      return Activation::tanh;
   if (name == "identity" || name == "linear")
      return Activation::identity;
   if (name.starts_with("leaky_relu")) {
      if (name.size() > 10) {
         if (name[10] != '(' || name.back() != ')')
            throw std::invalid_argument(
                fmt::format("'{}' is not valid; expected leaky_relu or leaky_relu(<slope>)", name));
         try {
            slope = std::stod(std::string(name.substr(11, name.size() - 12)));
         } catch (const std::exception &) {
            throw std::invalid_argument(
                fmt::format("cannot read the slope of '{}'; expected e.g. leaky_relu(0.01)", name));
         }
      }
      if (negative_slope != nullptr)
         *negative_slope = slope;
      return Activation::leaky_relu;
   }
   throw std::invalid_argument(fmt::format(
       "unknown activation '{}'; expected silu, tanh, leaky_relu(<slope>) or identity", name));
}

std::string activation_name(Activation activation, double negative_slope) {
   switch (activation) {
   case Activation::identity:
      return "identity";
   case Activation::silu:
      return "silu";
   case Activation::tanh:
      return "tanh";
   case Activation::leaky_relu:
      return fmt::format("leaky_relu({})", negative_slope);
   }
   return "identity";
}

Mlp::Mlp(MlpArchitecture architecture) : arch_(std::move(architecture)) {
   if (arch_.sizes.size() < 2)
      throw std::invalid_argument("Mlp: at least an input and an output size are needed");
   int n = 0;
   for (std::size_t l = 0; l + 1 < arch_.sizes.size(); ++l) {
      if (arch_.sizes[l] < 1 || arch_.sizes[l + 1] < 1)
         throw std::invalid_argument("Mlp: every layer size must be at least 1");
      offsets_.push_back(n);
      n += arch_.sizes[l + 1] * arch_.sizes[l] + arch_.sizes[l + 1];
   }
   params_ = Eigen::VectorXd::Zero(n);
}

void Mlp::initialize(Random &random) {
   for (int l = 0; l < n_layers(); ++l) {
      const int    in = arch_.sizes[l], out = arch_.sizes[l + 1];
      const double bound = 1.0 / std::sqrt(double(in));
      for (int i = 0; i < out * in + out; ++i)
         params_[offsets_[l] + i] = random.uniform(-bound, bound);
   }
}

Mlp::RowMajorMap Mlp::weight(int layer) const noexcept {
   return RowMajorMap(params_.data() + offsets_[layer], arch_.sizes[layer + 1], arch_.sizes[layer]);
}

Eigen::Map<const Eigen::VectorXd> Mlp::bias(int layer) const noexcept {
   const int out = arch_.sizes[layer + 1];
   return Eigen::Map<const Eigen::VectorXd>(
       params_.data() + offsets_[layer] + out * arch_.sizes[layer], out);
}

Mlp::Cache Mlp::make_cache(int capacity) const {
   Cache c;
   c.capacity = capacity;
   c.post.emplace_back(Eigen::MatrixXd::Zero(n_inputs(), capacity));
   int widest = 0;
   for (int l = 0; l < n_layers(); ++l) {
      c.pre.emplace_back(Eigen::MatrixXd::Zero(arch_.sizes[l + 1], capacity));
      c.post.emplace_back(Eigen::MatrixXd::Zero(arch_.sizes[l + 1], capacity));
      widest = std::max({widest, arch_.sizes[l], arch_.sizes[l + 1]});
   }
   c.delta = Eigen::MatrixXd::Zero(widest, capacity);
   c.delta_next = Eigen::MatrixXd::Zero(widest, capacity);
   return c;
}

void Mlp::forward(const Eigen::Ref<const Eigen::MatrixXd> &input, Cache &cache) const noexcept {
   const int B = int(input.cols());
   cache.batch = B;
   cache.post[0].leftCols(B) = input;
   for (int l = 0; l < n_layers(); ++l) {
      auto pre = cache.pre[l].leftCols(B);
      pre.noalias() = weight(l) * cache.post[l].leftCols(B);
      pre.colwise() += bias(l);
      auto post = cache.post[l + 1].leftCols(B);
      post = pre;
      if (l + 1 < n_layers())
         activate(arch_.activation, arch_.negative_slope, post);
   }
}

void Mlp::backward(const Eigen::Ref<const Eigen::MatrixXd> &d_output,
                   Cache                                   &cache,
                   Eigen::Ref<Eigen::VectorXd>              grad,
                   Eigen::MatrixXd                         *d_input) const noexcept {
   const int B = cache.batch;
   cache.delta.topLeftCorner(n_outputs(), B) = d_output.leftCols(B);
   for (int l = n_layers() - 1; l >= 0; --l) {
      const int                   in = arch_.sizes[l], out = arch_.sizes[l + 1];
      auto                        delta = cache.delta.topLeftCorner(out, B);
      Eigen::Map<RowMajorMatrix>  gW(grad.data() + offsets_[l], out, in);
      Eigen::Map<Eigen::VectorXd> gb(grad.data() + offsets_[l] + out * in, out);
      gW.noalias() += delta * cache.post[l].leftCols(B).transpose();
      gb.noalias() += delta.rowwise().sum();
      if (l > 0) {
         auto next = cache.delta_next.topLeftCorner(in, B);
         next.noalias() = weight(l).transpose() * delta;
         scale_by_derivative(arch_.activation, arch_.negative_slope, cache.pre[l - 1].leftCols(B),
                             next);
         cache.delta.swap(cache.delta_next);
      } else if (d_input != nullptr) {
         d_input->leftCols(B).noalias() = weight(0).transpose() * delta;
      }
   }
}

nlohmann::json Mlp::to_json() const {
   nlohmann::json layers = nlohmann::json::array();
   for (int l = 0; l < n_layers(); ++l) {
      const auto     W = weight(l);
      const auto     b = bias(l);
      nlohmann::json rows = nlohmann::json::array();
      for (int i = 0; i < W.rows(); ++i) {
         nlohmann::json row = nlohmann::json::array();
         for (int j = 0; j < W.cols(); ++j)
            row.push_back(W(i, j));
         rows.push_back(std::move(row));
      }
      nlohmann::json bias_json = nlohmann::json::array();
      for (int i = 0; i < b.size(); ++i)
         bias_json.push_back(b[i]);
      layers.push_back({{"weight", std::move(rows)}, {"bias", std::move(bias_json)}});
   }
   return {{"activation", activation_name(arch_.activation, arch_.negative_slope)},
           {"layers", std::move(layers)}};
}

Mlp Mlp::from_json(const nlohmann::json &json, const std::string &where) {
   if (!json.is_object())
      throw std::invalid_argument(fmt::format("{}: expected an object with activation and layers",
                                              where.empty() ? "/" : where));
   if (!json.contains("activation") || !json["activation"].is_string())
      throw std::invalid_argument(fmt::format("{}/activation: missing; expected a string such as "
                                              "\"silu\"",
                                              where));
   if (!json.contains("layers") || !json["layers"].is_array() || json["layers"].empty())
      throw std::invalid_argument(fmt::format(
          "{}/layers: missing or empty; expected [{{\"weight\": ..., \"bias\": ...}}]", where));
   detail::require_only_keys(json, {"activation", "layers"}, where);
   MlpArchitecture arch;
   try {
      arch.activation =
          activation_from_string(json["activation"].get<std::string>(), &arch.negative_slope);
   } catch (const std::invalid_argument &e) {
      throw std::invalid_argument(fmt::format("{}/activation: {}", where, e.what()));
   }
   const auto &layers = json["layers"];
   arch.sizes.clear();
   for (std::size_t l = 0; l < layers.size(); ++l) {
      const std::string at = fmt::format("{}/layers/{}", where, l);
      const auto       &layer = layers[l];
      if (!layer.is_object() || !layer.contains("weight") || !layer.contains("bias") ||
          !layer["weight"].is_array() || layer["weight"].empty() ||
          !layer["weight"][0].is_array() || !layer["bias"].is_array())
         throw std::invalid_argument(
             fmt::format("{}: expected {{\"weight\": [[...], ...], \"bias\": [...]}}", at));
      detail::require_only_keys(layer, {"weight", "bias"}, at);
      const int out = int(layer["weight"].size()), in = int(layer["weight"][0].size());
      if (l == 0)
         arch.sizes.push_back(in);
      if (in != arch.sizes.back())
         throw std::invalid_argument(
             fmt::format("{}/weight: has {} columns but the previous layer has {} outputs", at, in,
                         arch.sizes.back()));
      if (int(layer["bias"].size()) != out)
         throw std::invalid_argument(
             fmt::format("{}/bias: has {} entries, expected {} (the weight's "
                         "rows)",
                         at, layer["bias"].size(), out));
      arch.sizes.push_back(out);
   }
   Mlp mlp(arch);
   for (std::size_t l = 0; l < layers.size(); ++l) {
      const auto &layer = layers[l];
      const int   out = arch.sizes[l + 1], in = arch.sizes[l];
      double     *p = mlp.params_.data() + mlp.offsets_[l];
      for (int i = 0; i < out; ++i) {
         const auto &row = layer["weight"][i];
         if (!row.is_array() || int(row.size()) != in)
            throw std::invalid_argument(
                fmt::format("{}/layers/{}/weight/{}: expected {} numbers", where, l, i, in));
         for (int j = 0; j < in; ++j) {
            p[i * in + j] =
                detail::bounded_number(row[j], detail::max_parameter,
                                       fmt::format("{}/layers/{}/weight/{}/{}", where, l, i, j));
         }
      }
      for (int i = 0; i < out; ++i) {
         p[out * in + i] = detail::bounded_number(layer["bias"][i], detail::max_parameter,
                                                  fmt::format("{}/layers/{}/bias/{}", where, l, i));
      }
   }
   return mlp;
}

} // namespace segue::weights
