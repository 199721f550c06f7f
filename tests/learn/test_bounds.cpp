// Skill-space bounds in the training problem (docs/learning.md, "Bounds: training through the QP"):
// with a bound the blend is a QP with inequalities, solved and differentiated by qp::Solver.
#include "fixtures.hpp"

#include "segue/train/trainer.hpp"
#include "segue/weights/weights.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace segue;
using namespace segue::weights;
using namespace segue::train;

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// Noisy synthetic samples with a floor on the wrist position's second component placed at the
// demonstrated displacement: where the blend's unconstrained solution lies below it, the bound is
// active (the demonstration "slides along" it).
std::vector<Sample> floored_samples(const BlendLayout &layout, int N, std::uint64_t seed) {
   auto   samples = learn_test::synthetic_samples(layout, N, seed);
   Random random(seed + 100);
   for (auto &s : samples) {
      Eigen::VectorXd y(layout.n_y);
      for (int i = 0; i < y.size(); ++i)
         y[i] = 0.02 * random.normal();
      s.z_tilde += layout.E * y;
      s.y_lower = Eigen::VectorXd::Constant(layout.n_y, -infinity);
      s.y_upper = Eigen::VectorXd::Constant(layout.n_y, infinity);
      s.y_lower[1] = s.z_tilde[1]; // wrist.position y: y_offset 0, component 1
   }
   return samples;
}

// The solution loss with diagonal W and box bounds, by hand: the problem separates per component,
// ½ S_j (y_j − ȳ_j)² + const, so y*_j is the closed form clamped to its bounds.
double clamped_loss(const WeightModel         &model,
                    const BlendLayout         &layout,
                    const std::vector<Sample> &samples,
                    int                       *active) {
   const auto      sigma = quantity_scales(layout, samples);
   auto            ws = model.make_workspace();
   Eigen::MatrixXd W(layout.n_z, layout.n_z);
   double          sum = 0.0;
   *active = 0;
   for (const auto &s : samples) {
      model.evaluate(s.phase, W, *ws);
      for (const auto &q : layout.quantities)
         for (int c = 0; c < q.tangent_dim; ++c) {
            const int j = q.y_offset + c;
            double    num = 0.0, den = 0.0, y_tilde = 0.0;
            for (const int ch : q.channels) {
               const int a = layout.channels[ch].z_offset + c;
               num += W(a, a) * s.z_hat[a];
               den += W(a, a);
               y_tilde = s.z_tilde[a];
            }
            const double free = num / den, y = std::clamp(free, s.y_lower[j], s.y_upper[j]);
            *active += y != free;
            const double sig = sigma[std::size_t(&q - layout.quantities.data())];
            sum += (y_tilde - y) * (y_tilde - y) / (sig * sig);
         }
   }
   return sum / double(samples.size());
}

} // namespace

TEST_CASE("Bounded samples train through the QP: forward = clamped closed form, gradients by "
          "finite differences with an active bound",
          "[learn][train][bounds]") {
   const auto      layout = learn_test::pickplace_layout();
   const auto      samples = floored_samples(layout, 16, 3);
   DiagonalWeights diagonal(layout, {}, 5);
   FullWeights     full(diagonal, {.v_max = 0.9, .output_scale = 1.0, .norm_bias = 0.0}, 6);
   REQUIRE(has_bounds(samples));

   int          active = 0;
   const double expected = clamped_loss(diagonal, layout, samples, &active);
   INFO(active << " of " << samples.size() << " samples have the floor active");
   REQUIRE(active >= 4);
   REQUIRE(active <= 12);
   CHECK(mean_loss(diagonal, layout, samples, Loss::solution) == Approx(expected).epsilon(1e-10));
   // Without the bounds the loss is the closed form's, larger here (the floor fits those samples).
   auto free = samples;
   for (auto &s : free)
      s.y_lower.resize(0), s.y_upper.resize(0);
   CHECK(mean_loss(diagonal, layout, free, Loss::solution) > expected * 1.01);

   for (const WeightModel *model :
        {static_cast<const WeightModel *>(&diagonal), static_cast<const WeightModel *>(&full)}) {
      CAPTURE(model->type());
      Eigen::VectorXd grad(model->n_parameters()), theta(model->n_parameters());
      mean_loss_gradient(*model, layout, samples, Loss::solution, SolverPath::automatic, grad);
      model->get_parameters(theta);
      auto       probe = model->clone();
      const auto numeric = learn_test::numeric_gradient(
          [&](const Eigen::VectorXd &t) {
             probe->set_parameters(t);
             return mean_loss(*probe, layout, samples, Loss::solution);
          },
          theta, 1e-5);
      CHECK(learn_test::relative_error(grad, numeric) < 1e-5);
      // The bounded gradient is not the closed form's.
      Eigen::VectorXd closed(model->n_parameters());
      mean_loss_gradient(*model, layout, free, Loss::solution, SolverPath::closed_form, closed);
      CHECK(learn_test::relative_error(grad, closed) > 1e-2);
   }
}

TEST_CASE("Bounded samples resolve to the QP; the closed form is refused",
          "[learn][train][bounds]") {
   const auto      layout = learn_test::pickplace_layout();
   const auto      samples = floored_samples(layout, 40, 4);
   DiagonalWeights diagonal(layout, {}, 7);
   CHECK(resolve_solver(SolverPath::automatic, Loss::solution, diagonal, true) == SolverPath::qp);
   TrainOptions options;
   options.epochs = 40;
   options.batch_size = 16;
   auto       model = diagonal.clone();
   const auto report = segue::train::train(*model, layout, samples, options);
   CHECK(report.solver == SolverPath::qp);
   CHECK(report.loss_history.back() < report.loss_history.front());
   options.solver = SolverPath::closed_form;
   CHECK_THROWS_WITH(segue::train::train(*model, layout, samples, options),
                     Catch::Contains("no closed form"));
   auto bad = samples;
   bad[3].y_upper[1] = bad[3].y_lower[1] - 1.0;
   options.solver = SolverPath::automatic;
   CHECK_THROWS_WITH(segue::train::train(*model, layout, bad, options),
                     Catch::Contains("sample 3"));
}
