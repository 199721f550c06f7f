// Shared test fixtures: a layout shaped like the planar pick-and-place task (docs/method.md §5 A)
// and synthetic samples made by blending random skill outputs with known weights.
#pragma once

#include "segue/compose/blend_layout.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/random.hpp"

#include <cmath>
#include <functional>
#include <vector>

namespace segue::learn_test {

// pick, place on {position (R²), orientation (S¹, tangent 1)}; close, open on the 6 finger joints.
// n_z = 3 + 3 + 6 + 6 = 18, n_y = 9, groups {pick, place} and {close, open}.
inline BlendLayout pickplace_layout() {
   const std::vector<QuantitySpec> quantities{{"wrist.position", Geometry::euclidean, 2},
                                              {"wrist.orientation", Geometry::unit_vector, 2},
                                              {"fingers", Geometry::euclidean, 6}};
   auto                            arm = [](const std::string &name) {
      return SkillSpec{
          name,
          {{"position", Geometry::euclidean, 2, Level::target, "wrist.position"},
           {"orientation", Geometry::unit_vector, 2, Level::target, "wrist.orientation"}},
          -1};
   };
   auto hand = [](const std::string &name) {
      return SkillSpec{name, {{"joints", Geometry::euclidean, 6, Level::target, "fingers"}}, -1};
   };
   return compose(quantities, {arm("pick"), arm("place"), hand("close"), hand("open")});
}

// The shape of samples/pouring (n_z = 34): approach, pour, place, retreat on the tool's position
// and unit-quaternion orientation, open and close on 5 finger joints; two groups.
inline BlendLayout pouring_layout() {
   const std::vector<QuantitySpec> quantities{{"tool.position", Geometry::euclidean, 3},
                                              {"tool.orientation", Geometry::unit_quaternion, 4},
                                              {"hand.joints", Geometry::euclidean, 5}};
   auto                            arm = [](const std::string &name) {
      return SkillSpec{
          name,
          {{"position", Geometry::euclidean, 3, Level::target, "tool.position"},
           {"orientation", Geometry::unit_quaternion, 4, Level::target, "tool.orientation"}},
          -1};
   };
   auto hand = [](const std::string &name) {
      return SkillSpec{
          name, {{"joints", Geometry::euclidean, 5, Level::target, "hand.joints"}}, -1};
   };
   return compose(quantities, {arm("approach"), arm("pour"), arm("place"), arm("retreat"),
                               hand("open"), hand("close")});
}

// The same skills with the groups interleaved in z order (pick, close, place, open; groups arm =
// {pick, place}, hand = {close, open}): coupled ranges that are not contiguous.
inline BlendLayout interleaved_layout() {
   const std::vector<QuantitySpec> quantities{{"wrist.position", Geometry::euclidean, 2},
                                              {"fingers", Geometry::euclidean, 3}};
   auto                            arm = [](const std::string &name) {
      return SkillSpec{
          name, {{"position", Geometry::euclidean, 2, Level::target, "wrist.position"}}, -1};
   };
   auto hand = [](const std::string &name) {
      return SkillSpec{name, {{"joints", Geometry::euclidean, 3, Level::target, "fingers"}}, -1};
   };
   return compose(quantities, {arm("pick"), hand("close"), arm("place"), hand("open")});
}

inline double sigmoid(double x) {
   return 1.0 / (1.0 + std::exp(-x));
}

// Teacher weights per skill at phase s: pick = σ(40(0.5 − s)), place = 1 − pick, close = σ(40(s −
// 0.3)) — i.e. open first then close, open = 1 − close.
inline std::vector<double> teacher_weights(double s) {
   const double pick = sigmoid(40.0 * (0.5 - s)), close = sigmoid(40.0 * (s - 0.3));
   return {pick, 1.0 - pick, close, 1.0 - close};
}

// N samples at s = linspace(0, 1, N): random ẑ per skill (scale `scale`), z̃ = the exact blend with
// the teacher's weights (the QP optimum for diagonal W), replicated per block.
inline std::vector<train::Sample>
synthetic_samples(const BlendLayout &layout, int N, std::uint64_t seed, double scale = 0.05) {
   weights::Random            random(seed);
   std::vector<train::Sample> samples;
   for (int t = 0; t < N; ++t) {
      train::Sample sample;
      sample.phase = N > 1 ? double(t) / double(N - 1) : 0.0;
      sample.z_hat.resize(layout.n_z);
      for (int i = 0; i < layout.n_z; ++i)
         sample.z_hat[i] = scale * random.normal();
      const auto      w = teacher_weights(sample.phase);
      Eigen::VectorXd num = Eigen::VectorXd::Zero(layout.n_y), den = num;
      for (const auto &ch : layout.channels) {
         const auto &q = layout.quantities[ch.quantity];
         num.segment(q.y_offset, q.tangent_dim) +=
             w[ch.skill] * sample.z_hat.segment(ch.z_offset, ch.tangent_dim);
         den.segment(q.y_offset, q.tangent_dim).array() += w[ch.skill];
      }
      sample.z_tilde = layout.E * num.cwiseQuotient(den);
      samples.push_back(std::move(sample));
   }
   return samples;
}

// Central finite-difference gradient of f at x.
inline Eigen::VectorXd numeric_gradient(const std::function<double(const Eigen::VectorXd &)> &f,
                                        Eigen::VectorXd                                       x,
                                        double h = 1e-6) {
   Eigen::VectorXd g(x.size());
   for (int i = 0; i < x.size(); ++i) {
      const double xi = x[i];
      x[i] = xi + h;
      const double fp = f(x);
      x[i] = xi - h;
      const double fm = f(x);
      x[i] = xi;
      g[i] = (fp - fm) / (2.0 * h);
   }
   return g;
}

// max |a − b| / (max |b| + floor): a relative error robust to tiny components.
inline double
relative_error(const Eigen::VectorXd &a, const Eigen::VectorXd &b, double floor = 1e-8) {
   return (a - b).cwiseAbs().maxCoeff() / (b.cwiseAbs().maxCoeff() + floor);
}

} // namespace segue::learn_test
