#include "fixtures.hpp"

#include "segue/train/trainer.hpp"
#include "segue/weights/weights.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace segue;
using namespace segue::weights;
using namespace segue::train;
using segue::learn_test::numeric_gradient;
using segue::learn_test::relative_error;

namespace {

// Samples whose z̃ is NOT an exact blend (noise added), so the loss and its gradient are not ~0.
std::vector<Sample> noisy_samples(const BlendLayout &layout, int N, std::uint64_t seed) {
   auto   samples = learn_test::synthetic_samples(layout, N, seed);
   Random random(seed + 100);
   for (auto &s : samples) {
      Eigen::VectorXd y(layout.n_y);
      for (int i = 0; i < y.size(); ++i)
         y[i] = 0.02 * random.normal();
      s.z_tilde += layout.E * y;
   }
   return samples;
}

double loss_gradient_error(const WeightModel         &model,
                           const BlendLayout         &layout,
                           const std::vector<Sample> &samples,
                           Loss                       loss,
                           SolverPath                 path) {
   Eigen::VectorXd grad(model.n_parameters()), theta(model.n_parameters());
   mean_loss_gradient(model, layout, samples, loss, path, grad);
   model.get_parameters(theta);
   auto       probe = model.clone();
   const auto numeric = numeric_gradient(
       [&](const Eigen::VectorXd &t) {
          probe->set_parameters(t);
          return mean_loss(*probe, layout, samples, loss, path);
       },
       theta, 1e-5);
   return relative_error(grad, numeric);
}

double weight_rmse(const WeightModel &model, int N = 200) {
   auto            ws = model.make_workspace();
   Eigen::VectorXd w(model.n_skills());
   double          sum = 0.0;
   for (int t = 0; t < N; ++t) {
      const double s = double(t) / (N - 1);
      model.skill_weights(s, w, *ws);
      const auto teacher = learn_test::teacher_weights(s);
      for (int k = 0; k < model.n_skills(); ++k)
         sum += (w[k] - teacher[k]) * (w[k] - teacher[k]);
   }
   return std::sqrt(sum / (N * model.n_skills()));
}

} // namespace

TEST_CASE("End-to-end loss gradients match finite differences", "[learn][train]") {
   const auto      layout = learn_test::pickplace_layout();
   const auto      samples = noisy_samples(layout, 12, 3);
   DiagonalWeights diagonal(layout, {}, 5);
   FullWeights     full(diagonal, {.v_max = 0.9, .output_scale = 1.0, .norm_bias = 0.0}, 6);
   for (Loss loss : {Loss::solution, Loss::paper, Loss::reference}) {
      CAPTURE(to_string(loss));
      CHECK(loss_gradient_error(diagonal, layout, samples, loss, SolverPath::closed_form) < 1e-5);
      CHECK(loss_gradient_error(diagonal, layout, samples, loss, SolverPath::qp) < 1e-5);
      CHECK(loss_gradient_error(full, layout, samples, loss, SolverPath::qp) < 1e-5);
   }
   for (Loss loss : {Loss::solution, Loss::paper}) {
      CAPTURE(to_string(loss));
      CHECK(loss_gradient_error(full, layout, samples, loss, SolverPath::closed_form) < 1e-5);
   }
   const auto  split = learn_test::interleaved_layout();
   const auto  split_samples = noisy_samples(split, 12, 5);
   const auto  split_diagonal = DiagonalWeights(split, {}, 5);
   FullWeights grouped(
       split_diagonal,
       {.v_max = 0.9, .coupling = Coupling::groups, .output_scale = 1.0, .norm_bias = 0.0}, 6);
   for (Loss loss : {Loss::solution, Loss::paper})
      for (SolverPath path : {SolverPath::closed_form, SolverPath::qp}) {
         CAPTURE(to_string(loss), to_string(path));
         CHECK(loss_gradient_error(grouped, split, split_samples, loss, path) < 1e-5);
      }
}

TEST_CASE("Closed form and QP give the same loss history", "[learn][train]") {
   const auto      layout = learn_test::pickplace_layout();
   const auto      samples = noisy_samples(layout, 60, 4);
   DiagonalWeights diagonal(layout, {}, 7);
   FullWeights     full(diagonal, {.output_scale = 1.0, .norm_bias = 0.0}, 8);
   TrainOptions    options;
   options.epochs = 30;
   options.batch_size = 16;
   auto compare = [&](const WeightModel &start, Loss loss) {
      options.loss = loss;
      auto a = start.clone(), b = start.clone();
      options.solver = SolverPath::closed_form;
      const auto closed = segue::train::train(*a, layout, samples, options);
      options.solver = SolverPath::qp;
      const auto qp = segue::train::train(*b, layout, samples, options);
      CHECK(closed.solver == SolverPath::closed_form);
      CHECK(qp.solver == SolverPath::qp);
      REQUIRE(closed.loss_history.size() == qp.loss_history.size());
      double worst = 0.0;
      for (std::size_t e = 0; e < closed.loss_history.size(); ++e)
         worst = std::max(worst, std::abs(closed.loss_history[e] - qp.loss_history[e]) /
                                     std::abs(closed.loss_history[e]));
      CHECK(worst < 1e-9);
      CHECK(closed.loss_history.back() < closed.loss_history.front());
   };
   SECTION("diagonal, solution loss") {
      compare(diagonal, Loss::solution);
   }
   SECTION("full, solution loss") {
      compare(full, Loss::solution);
   }
   SECTION("full with coupling 'groups', solution loss") {
      compare(FullWeights(diagonal,
                          {.coupling = Coupling::groups, .output_scale = 1.0, .norm_bias = 0.0}, 8),
              Loss::solution);
   }
   SECTION("diagonal, paper loss") {
      compare(diagonal, Loss::paper);
   }
   SECTION("diagonal, reference loss") {
      compare(diagonal, Loss::reference);
   }
   SECTION("full, paper loss") {
      compare(full, Loss::paper);
   }
   SECTION("full with coupling 'groups', paper loss") {
      compare(FullWeights(diagonal,
                          {.coupling = Coupling::groups, .output_scale = 1.0, .norm_bias = 0.0}, 8),
              Loss::paper);
   }
   SECTION("full, reference loss has no closed form") {
      auto m = full.clone();
      options.loss = Loss::reference;
      options.solver = SolverPath::closed_form;
      CHECK_THROWS_WITH(segue::train::train(*m, layout, samples, options),
                        Catch::Contains("no closed form"));
      CHECK(resolve_solver(SolverPath::automatic, Loss::reference, full) == SolverPath::qp);
   }
}

TEST_CASE("Same seed, byte-identical model", "[learn][train]") {
   const auto   layout = learn_test::pickplace_layout();
   const auto   samples = noisy_samples(layout, 50, 5);
   TrainOptions options;
   options.epochs = 20;
   options.batch_size = 16;
   options.seed = 42;
   auto run = [&](std::uint64_t init_seed, std::uint64_t shuffle_seed) {
      DiagonalWeights diagonal(layout, {}, init_seed);
      options.seed = shuffle_seed;
      segue::train::train(diagonal, layout, samples, options);
      FullWeights full(diagonal, {}, init_seed + 1);
      segue::train::train(full, layout, samples, options);
      return full.to_json().dump();
   };
   const auto first = run(1, 42);
   CHECK(first == run(1, 42));
   CHECK(first != run(1, 43));
   CHECK(first != run(2, 42));
}

TEST_CASE("Progress is reported once per epoch", "[learn][train]") {
   const auto      layout = learn_test::pickplace_layout();
   const auto      samples = noisy_samples(layout, 30, 6);
   DiagonalWeights model(layout, {}, 1);
   TrainOptions    options;
   options.epochs = 7;
   std::vector<int> epochs;
   options.progress = [&](int epoch, double) { epochs.push_back(epoch); };
   const auto report = segue::train::train(model, layout, samples, options);
   CHECK(epochs == std::vector<int>{1, 2, 3, 4, 5, 6, 7});
   CHECK(report.loss_history.size() == 7);
   CHECK(report.steps == 7); // 30 samples, one batch of ≤ 100 per epoch
}

TEST_CASE("Known weights are recovered from their own blends", "[learn][train]") {
   // z̃ is the exact blend of random skill outputs with sigmoid weights: the diagonal model should
   // find the teacher's profile (the loss optimum is exactly the teacher).
   const auto layout = learn_test::pickplace_layout();
   const auto samples = learn_test::synthetic_samples(layout, 399, 11);
   for (Loss loss : {Loss::solution, Loss::paper, Loss::reference}) {
      CAPTURE(to_string(loss));
      DiagonalWeights model(layout, {}, 3);
      TrainOptions    options;
      options.loss = loss;
      options.epochs = 600;
      const double before = weight_rmse(model);
      const auto   report = segue::train::train(model, layout, samples, options);
      const double after = weight_rmse(model);
      INFO("weight RMSE " << before << " → " << after << ", final loss " << report.final_loss);
      CHECK(after < 0.03);
      CHECK(report.final_loss < 0.01 * report.loss_history.front());
   }
}

TEST_CASE("A skill that outputs part of its group's quantities does not capture the weight",
          "[learn][train]") {
   // pick and place drive the wrist's position and orientation; `drift` (same group) drives the
   // position only and follows the demonstrated position closely, but it is not in the
   // demonstration (true weight 0). The demonstrated orientation is not an exact blend (noise): the
   // paper's loss then prefers putting the group's weight on drift, which removes the orientation
   // residual with it (it scales with the orientation's total weight). The solution loss depends
   // on W only through y*, where drift can only make the position worse.
   const std::vector<QuantitySpec> quantities{{"wrist.position", Geometry::euclidean, 2},
                                              {"wrist.orientation", Geometry::unit_vector, 2},
                                              {"fingers", Geometry::euclidean, 6}};
   const auto                      arm = [](const std::string &name) {
      return SkillSpec{
          name,
          {{"position", Geometry::euclidean, 2, Level::target, "wrist.position"},
           {"orientation", Geometry::unit_vector, 2, Level::target, "wrist.orientation"}},
          0};
   };
   const SkillSpec drift{
       "drift", {{"position", Geometry::euclidean, 2, Level::target, "wrist.position"}}, 0};
   const auto hand = [](const std::string &name) {
      return SkillSpec{name, {{"joints", Geometry::euclidean, 6, Level::target, "fingers"}}, 1};
   };
   const auto layout =
       compose(quantities, {arm("pick"), arm("place"), drift, hand("close"), hand("open")});
   REQUIRE(layout.skills[2].z_dim == 2);

   const int           N = 300;
   const double        scale = 0.05;
   Random              random(21);
   std::vector<Sample> samples;
   const auto          true_weights = [](double s) {
      const auto t = learn_test::teacher_weights(s);
      return std::vector<double>{t[0], t[1], 0.0, t[2], t[3]};
   };
   for (int t = 0; t < N; ++t) {
      Sample sample;
      sample.phase = double(t) / (N - 1);
      sample.z_hat.resize(layout.n_z);
      for (int i = 0; i < layout.n_z; ++i)
         sample.z_hat[i] = scale * random.normal();
      const auto      w = true_weights(sample.phase);
      Eigen::VectorXd num = Eigen::VectorXd::Zero(layout.n_y), den = num;
      for (const auto &ch : layout.channels) {
         const auto &q = layout.quantities[ch.quantity];
         num.segment(q.y_offset, q.tangent_dim) +=
             w[ch.skill] * sample.z_hat.segment(ch.z_offset, ch.tangent_dim);
         den.segment(q.y_offset, q.tangent_dim).array() += w[ch.skill];
      }
      Eigen::VectorXd y = num.cwiseQuotient(den);
      const auto     &orientation = layout.quantities[1];
      y[orientation.y_offset] += scale * random.normal();
      const auto &drift_block = layout.skills[2];
      for (int i = 0; i < 2; ++i)
         sample.z_hat[drift_block.z_offset + i] = y[i] + 0.3 * scale * random.normal();
      sample.z_tilde = layout.E * y;
      samples.push_back(std::move(sample));
   }

   const auto trained = [&](Loss loss) {
      auto         model = std::make_unique<DiagonalWeights>(layout, DiagonalOptions{}, 3);
      TrainOptions options;
      options.loss = loss;
      options.epochs = 600;
      segue::train::train(*model, layout, samples, options);
      return model;
   };
   // Largest weight of drift over the phase, and the RMSE of the other skills' weights.
   const auto measure = [&](const WeightModel &model) {
      auto            ws = model.make_workspace();
      Eigen::VectorXd w(model.n_skills());
      double          drift_max = 0.0, sum = 0.0;
      const int       M = 200;
      for (int t = 0; t < M; ++t) {
         const double s = double(t) / (M - 1);
         model.skill_weights(s, w, *ws);
         const auto truth = true_weights(s);
         drift_max = std::max(drift_max, w[2]);
         for (int k : {0, 1, 3, 4})
            sum += (w[k] - truth[k]) * (w[k] - truth[k]);
      }
      return std::pair{drift_max, std::sqrt(sum / (4.0 * M))};
   };
   const auto [paper_drift, paper_rmse] = measure(*trained(Loss::paper));
   const auto [drift_max, rmse] = measure(*trained(Loss::solution));
   INFO("paper loss: drift weight up to " << paper_drift << ", RMSE " << paper_rmse
                                          << "; solution loss: " << drift_max << ", " << rmse);
   CHECK(paper_drift > 0.5); // the degeneracy the solution loss removes
   CHECK(drift_max <= 0.05);
   CHECK(rmse <= 0.05);
}

TEST_CASE("Per-quantity solution losses add up to the solution loss", "[learn][train]") {
   // train::quantity_losses is what the full stage's guard compares (docs/learning.md, "The full
   // stage keeps only what improves"): for every model, on every solver path, its terms are the
   // solution loss's, whatever loss the model was trained with.
   const auto      layout = learn_test::pickplace_layout();
   const auto      samples = noisy_samples(layout, 60, 9);
   DiagonalWeights diagonal(layout, {}, 2);
   FullWeights     full(diagonal, {.v_max = 0.9, .output_scale = 1.0, .norm_bias = 0.0}, 3);
   for (const WeightModel *model :
        {static_cast<const WeightModel *>(&diagonal), static_cast<const WeightModel *>(&full)}) {
      CAPTURE(model->type());
      const auto per_quantity = quantity_losses(*model, layout, samples);
      REQUIRE(per_quantity.size() == layout.quantities.size());
      double sum = 0.0;
      for (const double l : per_quantity) {
         CHECK(l > 0.0);
         sum += l;
      }
      CHECK(sum == Approx(mean_loss(*model, layout, samples, Loss::solution)).epsilon(1e-12));
      const auto through_qp = quantity_losses(*model, layout, samples, SolverPath::qp);
      for (std::size_t q = 0; q < per_quantity.size(); ++q)
         CHECK(through_qp[q] == Approx(per_quantity[q]).epsilon(1e-7));
   }
}
