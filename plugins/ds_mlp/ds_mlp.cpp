// segue.ds_mlp: a learned dynamical system on a position, desired = x + speed * MLP(x - goal),
// plus a constant orientation target. The MLP comes from a JSON object in the format of the
// pick-and-place networks (samples/pick_and_place/skills/pick_ds_mlp.json).
#include <segue/plugin.hpp>
#include <segue/plugin/config.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char *ds_mlp_schema = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "segue.ds_mlp config",
  "type": "object",
  "properties": {
    "network": {"type": "object", "required": ["layers"],
                "description": "the MLP inline: {activation, layers: [{weight, bias}], speed?}"},
    "network_file": {"type": "string",
                     "description": "path of a JSON file holding the network (absolute; a relative path is resolved against the working directory)"},
    "goal": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 3},
    "speed": {"type": "number", "minimum": 0,
              "description": "default: the network's own speed field"},
    "orientation": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 4,
                    "description": "constant orientation target: unit vector (2 or 3 values) or unit quaternion (w, x, y, z)"}
  },
  "examples": [{"network": {"activation": "leaky_relu(0.01)", "layers": [{"weight": [[0.5, -0.25], [0.1, 0.3]], "bias": [0.0, 0.1]}, {"weight": [[-1.0, 0.2], [0.3, -1.0]], "bias": [0.0, 0.0]}]}, "goal": [1.0, 2.0], "speed": 0.2, "orientation": [0.0, -1.0]}],
  "required": ["goal", "orientation"],
  "oneOf": [{"required": ["network"]}, {"required": ["network_file"]}],
  "additionalProperties": false
})json";

// One dense layer: y = W h + b, W stored row-major (out x in).
struct Layer {
   std::size_t         in = 0, out = 0;
   std::vector<double> weight, bias;
};

// Reads "leaky_relu(<slope>)", "relu" or "tanh".
struct Activation {
   enum class Kind { leaky_relu, tanh } kind = Kind::leaky_relu;
   double slope = 0.0;
};

Activation parse_activation(const std::string &text, const std::string &key) {
   Activation a;
   if (text == "relu")
      return a;
   if (text == "tanh") {
      a.kind = Activation::Kind::tanh;
      return a;
   }
   const std::string prefix = "leaky_relu(";
   if (text.rfind(prefix, 0) == 0 && text.size() > prefix.size() + 1 && text.back() == ')') {
      const std::string number = text.substr(prefix.size(), text.size() - prefix.size() - 1);
      char             *end = nullptr;
      errno = 0;
      a.slope = std::strtod(number.c_str(), &end);
      if (errno == 0 && end != number.c_str() && *end == '\0' && std::isfinite(a.slope))
         return a;
   }
   throw segue::ConfigError(key, "unknown activation '" + text +
                                     "' (expected \"leaky_relu(<slope>)\", \"relu\" or \"tanh\")");
}

std::string read_file(const std::string &path) {
   std::ifstream file(path, std::ios::binary);
   if (!file)
      throw segue::ConfigError("network_file",
                               "cannot open '" + path + "': " + std::strerror(errno));
   std::ostringstream text;
   text << file.rdbuf();
   return text.str();
}

class DsMlp final : public segue::Skill {
 public:
   static constexpr segue::SkillMeta meta{
       "segue.ds_mlp",
       "Learned DS (MLP) on a position",
       "1.0.0",
       "Segue",
       "Dynamical system skill: desired position = x + speed * MLP(x - goal), with a constant "
       "orientation target (unit vector or unit quaternion).",
       ds_mlp_schema,
       ""};
   static constexpr segue_channel_t channels[] = {
       segue::channel(
           "position", SEGUE_GEOMETRY_EUCLIDEAN, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET),
       segue::channel(
           "orientation", SEGUE_GEOMETRY_CONFIGURED, SEGUE_DIM_CONFIGURED, SEGUE_LEVEL_TARGET)};

   explicit DsMlp(std::string_view config_json) {
      const nlohmann::json  json = segue::config::Object::parse(config_json);
      segue::config::Object config(json, "");

      const bool inline_net = config.has("network");
      const bool file_net = config.has("network_file");
      if (inline_net == file_net)
         throw segue::ConfigError(inline_net ? "network_file" : "network",
                                  inline_net ? "give either 'network' or 'network_file', not both"
                                             : "missing: give 'network' (inline) or "
                                               "'network_file'");
      std::optional<double> network_speed;
      if (inline_net) {
         segue::config::Object network = config.object("network");
         network_speed = load_network(network);
      } else {
         const std::string     path = config.string("network_file");
         const nlohmann::json  file = segue::config::Object::parse(read_file(path), "network_file");
         segue::config::Object network(file, "network_file");
         network_speed = load_network(network);
      }
      const std::size_t dim = layers_.front().in;

      goal_ = config.vector("goal", dim);
      if (config.has("speed"))
         speed_ = config.number("speed");
      else if (network_speed)
         speed_ = *network_speed;
      else
         throw segue::ConfigError("speed", "missing, and the network has no 'speed' field");
      if (speed_ < 0.0)
         throw segue::ConfigError("speed", "expected a number >= 0");

      orientation_ = config.vector("orientation");
      if (orientation_.size() < 2 || orientation_.size() > 4)
         throw segue::ConfigError("orientation",
                                  "expected 2 or 3 numbers (unit vector) or 4 (unit quaternion "
                                  "w, x, y, z), got " +
                                      std::to_string(orientation_.size()));
      double norm = 0.0;
      for (double v : orientation_)
         norm += v * v;
      norm = std::sqrt(norm);
      if (std::abs(norm - 1.0) > 1e-6)
         throw segue::ConfigError("orientation", "expected unit norm, got " + std::to_string(norm));
      for (double &v : orientation_)
         v /= norm;
      config.finish();

      resolve_channel(0, SEGUE_GEOMETRY_EUCLIDEAN, static_cast<uint32_t>(dim));
      resolve_channel(
          1, orientation_.size() == 4 ? SEGUE_GEOMETRY_UNIT_QUATERNION : SEGUE_GEOMETRY_UNIT_VECTOR,
          static_cast<uint32_t>(orientation_.size()));
      std::size_t width = dim;
      for (const auto &l : layers_)
         width = std::max(width, l.out);
      a_.assign(width, 0.0);
      b_.assign(width, 0.0);
   }

   segue_status_t
   evaluate(const segue::State &state, double, std::span<double> out, segue::ErrorSink &) override {
      const auto x = input(state, 0);
      auto       desired = output(out, 0);
      // Forward pass in preallocated buffers: h = x - goal, then the layers.
      double *h = a_.data();
      double *y = b_.data();
      for (std::size_t i = 0; i < x.size(); ++i)
         h[i] = x[i] - goal_[i];
      for (std::size_t l = 0; l < layers_.size(); ++l) {
         const Layer &layer = layers_[l];
         const bool   last = l + 1 == layers_.size();
         for (std::size_t r = 0; r < layer.out; ++r) {
            const double *w = &layer.weight[r * layer.in];
            double        acc = layer.bias[r];
            for (std::size_t c = 0; c < layer.in; ++c)
               acc += w[c] * h[c];
            y[r] = last ? acc : activate(acc);
         }
         std::swap(h, y);
      }
      for (std::size_t i = 0; i < x.size(); ++i)
         desired[i] = x[i] + speed_ * h[i];
      auto orientation = output(out, 1);
      std::copy(orientation_.begin(), orientation_.end(), orientation.begin());
      return SEGUE_OK;
   }

 private:
   double activate(double v) const noexcept {
      if (activation_.kind == Activation::Kind::tanh)
         return std::tanh(v);
      return v >= 0.0 ? v : activation_.slope * v;
   }

   // Reads {activation, layers, speed?, lyapunov_wsaqf?}; returns the network's speed if given.
   std::optional<double> load_network(segue::config::Object &network) {
      activation_ = parse_activation(network.string("activation"), network.key("activation"));
      const nlohmann::json &layers = network.at("layers");
      const std::string     key = network.key("layers");
      if (!layers.is_array() || layers.empty())
         throw segue::ConfigError(key, "expected a non-empty array of {weight, bias} layers");
      for (std::size_t l = 0; l < layers.size(); ++l) {
         segue::config::Object layer(layers[l], key + "[" + std::to_string(l) + "]");
         Layer                 dense;
         const nlohmann::json &weight = layer.at("weight");
         const std::string     weight_key = layer.key("weight");
         if (!weight.is_array() || weight.empty())
            throw segue::ConfigError(weight_key, "expected a non-empty array of rows");
         dense.out = weight.size();
         for (std::size_t r = 0; r < weight.size(); ++r) {
            const std::string   row_key = weight_key + "[" + std::to_string(r) + "]";
            std::vector<double> row = segue::config::Object::to_vector(weight[r], row_key);
            if (r == 0)
               dense.in = row.size();
            if (row.empty() || row.size() != dense.in)
               throw segue::ConfigError(row_key, "expected " + std::to_string(dense.in) +
                                                     " numbers, got " + std::to_string(row.size()));
            dense.weight.insert(dense.weight.end(), row.begin(), row.end());
         }
         if (!layers_.empty() && dense.in != layers_.back().out)
            throw segue::ConfigError(weight_key, "has " + std::to_string(dense.in) +
                                                     " columns but the previous layer has " +
                                                     std::to_string(layers_.back().out) +
                                                     " outputs");
         dense.bias = layer.vector("bias", dense.out);
         layer.finish();
         layers_.push_back(std::move(dense));
      }
      const std::size_t dim = layers_.front().in;
      if (dim != 2 && dim != 3)
         throw segue::ConfigError(key + "[0].weight",
                                  "the input size must be 2 or 3 (a position), got " +
                                      std::to_string(dim));
      if (layers_.back().out != dim)
         throw segue::ConfigError(key + "[" + std::to_string(layers_.size() - 1) + "].weight",
                                  "the output size must equal the input size " +
                                      std::to_string(dim) + ", got " +
                                      std::to_string(layers_.back().out));
      std::optional<double> speed;
      if (network.has("speed"))
         speed = network.number("speed");
      network.ignore("lyapunov_wsaqf"); // training-time data, not needed to evaluate
      network.finish();
      return speed;
   }

   std::vector<Layer>  layers_;
   Activation          activation_;
   std::vector<double> goal_, orientation_;
   double              speed_ = 0.0;
   std::vector<double> a_, b_; // forward-pass buffers, sized at construction
};

} // namespace

SEGUE_EXPORT_SKILLS(DsMlp);
