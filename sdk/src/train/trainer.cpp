#include "segue/train/trainer.hpp"

#include "kkt_loss.hpp"

#include "segue/weights/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace segue::train {

const char *to_string(Loss loss) noexcept {
   switch (loss) {
   case Loss::solution:
      return "solution";
   case Loss::paper:
      return "paper";
   case Loss::reference:
      return "reference";
   }
   return "solution";
}

const char *to_string(SolverPath path) noexcept {
   switch (path) {
   case SolverPath::automatic:
      return "auto";
   case SolverPath::closed_form:
      return "closed_form";
   case SolverPath::qp:
      return "qp";
   }
   return "auto";
}

std::optional<Loss> loss_from_string(std::string_view name) noexcept {
   for (const auto loss : {Loss::solution, Loss::paper, Loss::reference})
      if (name == to_string(loss))
         return loss;
   return std::nullopt;
}

std::optional<SolverPath> solver_path_from_string(std::string_view name) noexcept {
   for (const auto path : {SolverPath::automatic, SolverPath::closed_form, SolverPath::qp})
      if (name == to_string(path))
         return path;
   return std::nullopt;
}

bool has_bounds(std::span<const Sample> samples) noexcept {
   for (const auto &s : samples)
      for (const auto *v : {&s.y_lower, &s.y_upper})
         for (Eigen::Index j = 0; j < v->size(); ++j)
            if (std::isfinite((*v)[j]))
               return true;
   return false;
}

SolverPath
resolve_solver(SolverPath requested, Loss loss, const weights::WeightModel &model, bool bounded) {
   if (bounded) {
      if (requested == SolverPath::closed_form)
         throw std::invalid_argument("solver closed_form: with quantity bounds the blend has no "
                                     "closed form; use auto or qp");
      return SolverPath::qp;
   }
   const bool closed_exists = loss != Loss::reference || model.is_diagonal();
   if (requested == SolverPath::closed_form && !closed_exists)
      throw std::invalid_argument("solver closed_form: the reference loss with a full W has no "
                                  "closed form; use auto or qp");
   if (requested == SolverPath::automatic)
      return closed_exists ? SolverPath::closed_form : SolverPath::qp;
   return requested;
}

namespace {

void check(const weights::WeightModel &model,
           const BlendLayout          &layout,
           std::span<const Sample>     s) {
   if (model.n_z() != layout.n_z)
      throw std::invalid_argument(fmt::format("the weight model has n_z = {} but the layout has {}",
                                              model.n_z(), layout.n_z));
   if (s.empty())
      throw std::invalid_argument("no training samples");
}

} // namespace

std::vector<double> quantity_scales(const BlendLayout &layout, std::span<const Sample> samples) {
   std::vector<double> sigma(layout.quantities.size(), 0.0);
   double              largest = 0.0;
   for (std::size_t q = 0; q < sigma.size(); ++q) {
      const auto &quantity = layout.quantities[q];
      // ỹ_q is any channel's block of z̃ (z̃ = E ỹ): the first one's.
      const int offset = layout.channels[quantity.channels.front()].z_offset;
      double    sum = 0.0;
      for (const auto &sample : samples)
         if (sample.z_tilde.size() == layout.n_z)
            sum += sample.z_tilde.segment(offset, quantity.tangent_dim).squaredNorm();
      const double count = double(std::max<std::size_t>(samples.size(), 1)) * quantity.tangent_dim;
      sigma[q] = std::sqrt(sum / count);
      largest = std::max(largest, sigma[q]);
   }
   for (auto &s : sigma)
      s = largest > 0.0 ? std::max(s, 1e-3 * largest) : 1.0;
   return sigma;
}

namespace {

// The mean loss over every sample; `grad` (when set) its gradient; `components` (when set, the
// solution loss only) the sum of its residuals per y component.
double loss_over_all(const weights::WeightModel &model,
                     const BlendLayout          &layout,
                     std::span<const Sample>     samples,
                     Loss                        loss,
                     SolverPath                  solver,
                     Eigen::VectorXd            *grad,
                     Eigen::VectorXd            *components = nullptr) {
   check(model, layout, samples);
   const SolverPath path = resolve_solver(solver, loss, model, has_bounds(samples));
   const int        N = int(samples.size()), capacity = std::min(N, 256);
   KktLoss          kkt(layout, samples, loss, path, model.is_diagonal(), capacity);
   auto             ws = model.make_workspace(capacity);
   kkt.component_losses = components;
   std::vector<int> indices(N);
   std::iota(indices.begin(), indices.end(), 0);
   if (grad != nullptr)
      grad->setZero(model.n_parameters());
   double sum = 0.0;
   for (int start = 0; start < N; start += capacity) {
      const int n = std::min(capacity, N - start);
      sum += kkt.evaluate(model, std::span<const int>(indices.data() + start, n), *ws);
      if (grad != nullptr)
         model.backward_batch(*ws, *grad);
   }
   if (grad != nullptr)
      *grad /= double(N);
   return sum / N;
}

} // namespace

double mean_loss(const weights::WeightModel &model,
                 const BlendLayout          &layout,
                 std::span<const Sample>     samples,
                 Loss                        loss,
                 SolverPath                  solver) {
   return loss_over_all(model, layout, samples, loss, solver, nullptr);
}

std::vector<double> quantity_losses(const weights::WeightModel &model,
                                    const BlendLayout          &layout,
                                    std::span<const Sample>     samples,
                                    SolverPath                  solver) {
   Eigen::VectorXd components = Eigen::VectorXd::Zero(layout.n_y);
   loss_over_all(model, layout, samples, Loss::solution, solver, nullptr, &components);
   const int           N = int(samples.size());
   std::vector<double> out;
   for (const auto &quantity : layout.quantities)
      out.push_back(components.segment(quantity.y_offset, quantity.tangent_dim).sum() / N);
   return out;
}

double mean_loss_gradient(const weights::WeightModel &model,
                          const BlendLayout          &layout,
                          std::span<const Sample>     samples,
                          Loss                        loss,
                          SolverPath                  solver,
                          Eigen::Ref<Eigen::VectorXd> grad) {
   Eigen::VectorXd g;
   const double    value = loss_over_all(model, layout, samples, loss, solver, &g);
   grad = g;
   return value;
}

double imitate(weights::WeightModel                    &model,
               std::span<const double>                  phases,
               const Eigen::Ref<const Eigen::MatrixXd> &targets,
               const TrainOptions                      &options) {
   const int N = int(phases.size());
   if (!model.is_diagonal() || targets.rows() != model.n_skills() || targets.cols() != N || N == 0)
      throw std::invalid_argument(fmt::format(
          "imitate: a diagonal model and {} × {} targets expected, got a {} model and {} × {}",
          model.n_skills(), N, model.type(), targets.rows(), targets.cols()));
   const int       B = std::min(std::max(options.batch_size, 1), N), batches = (N + B - 1) / B;
   auto            ws = model.make_workspace(B);
   const auto     &blocks = model.blocks();
   const int       n_theta = model.n_parameters();
   Eigen::VectorXd theta(n_theta), grad(n_theta);
   model.get_parameters(theta);
   Adam                adam(n_theta, options.adam, std::max(options.epochs, 1) * batches);
   weights::Random     shuffle_random(options.seed);
   std::vector<int>    order(N);
   std::vector<double> batch_phases(B);
   std::iota(order.begin(), order.end(), 0);
   double last = 0.0;
   for (int epoch = 0; epoch < options.epochs; ++epoch) {
      shuffle_random.shuffle(order);
      double sum = 0.0;
      for (int first = 0; first < N; first += B) {
         const int n = std::min(B, N - first);
         for (int b = 0; b < n; ++b)
            batch_phases[b] = phases[order[first + b]];
         model.forward_batch(std::span<const double>(batch_phases.data(), n), *ws);
         for (int b = 0; b < n; ++b)
            for (int k = 0; k < model.n_skills(); ++k) {
               const int    offset = blocks.z_offset[k], width = blocks.z_dim[k];
               const double e = ws->w_diag(offset, b) - targets(k, order[first + b]);
               sum += e * e;
               // W's diagonal repeats w_k over the block: dL/dw_k is the sum over its entries.
               ws->dw_diag.col(b).segment(offset, width).setConstant(2.0 * e / width);
            }
         grad.setZero();
         model.backward_batch(*ws, grad);
         grad /= double(n);
         adam.step(theta, grad);
         model.set_parameters(theta);
      }
      last = sum / N;
   }
   return last;
}

TrainReport train(weights::WeightModel   &model,
                  const BlendLayout      &layout,
                  std::span<const Sample> samples,
                  const TrainOptions     &options) {
   const auto start_time = std::chrono::steady_clock::now();
   check(model, layout, samples);
   if (options.epochs < 0 || options.batch_size < 1)
      throw std::invalid_argument(
          fmt::format("epochs = {}, batch_size = {}: need epochs ≥ 0 and batch_size ≥ 1",
                      options.epochs, options.batch_size));
   TrainReport report;
   report.solver = resolve_solver(options.solver, options.loss, model, has_bounds(samples));

   const int N = int(samples.size());
   const int B = std::min(options.batch_size, N);
   const int batches = (N + B - 1) / B;
   KktLoss   kkt(layout, samples, options.loss, report.solver, model.is_diagonal(), B);
   auto      ws = model.make_workspace(B);

   const int       n_theta = model.n_parameters();
   Eigen::VectorXd theta(n_theta), grad(n_theta);
   model.get_parameters(theta);
   Adam adam(n_theta, options.adam, options.epochs * batches);

   weights::Random  shuffle_random(options.seed);
   std::vector<int> order(N);
   std::iota(order.begin(), order.end(), 0);
   report.loss_history.reserve(options.epochs);

   int first_epoch = 0;
   if (options.resume) {
      const TrainState &r = *options.resume;
      if (r.epoch < 0 || r.epoch > options.epochs || int(r.loss_history.size()) != r.epoch ||
          r.theta.size() != n_theta)
         throw std::invalid_argument(fmt::format(
             "cannot resume from epoch {} with {} losses and {} parameters: expected an epoch in "
             "[0, {}], one loss per epoch and {} parameters",
             r.epoch, r.loss_history.size(), r.theta.size(), options.epochs, n_theta));
      adam.restore(r.adam);
      theta = r.theta;
      model.set_parameters(theta);
      report.loss_history = r.loss_history;
      first_epoch = r.epoch;
      // The shuffles are cumulative (each permutes the last order): replay them, cheap next to an
      // epoch.
      for (int epoch = 0; epoch < first_epoch; ++epoch)
         shuffle_random.shuffle(order);
   }
   const auto save = [&](int epochs_done) {
      TrainState state;
      state.epoch = epochs_done;
      state.theta = theta;
      state.adam = adam.state();
      state.loss_history = report.loss_history;
      options.checkpoint(epochs_done, state);
   };

   for (int epoch = first_epoch; epoch < options.epochs; ++epoch) {
      shuffle_random.shuffle(order);
      double epoch_sum = 0.0;
      for (int batch = 0; batch < batches; ++batch) {
         const int first = batch * B, n = std::min(B, N - first);
         grad.setZero();
         epoch_sum += kkt.evaluate(model, std::span<const int>(order.data() + first, n), *ws);
         model.backward_batch(*ws, grad);
         grad /= double(n); // batch loss = mean over the batch
         adam.step(theta, grad);
         model.set_parameters(theta);
      }
      report.loss_history.push_back(epoch_sum / N);
      if (options.progress)
         options.progress(epoch + 1, report.loss_history.back());
      if (options.checkpoint &&
          ((options.checkpoint_every > 0 && (epoch + 1) % options.checkpoint_every == 0) ||
           epoch + 1 == options.epochs))
         save(epoch + 1);
   }
   report.steps = adam.steps_taken();
   report.final_loss = mean_loss(model, layout, samples, options.loss, report.solver);
   report.seconds =
       std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
   return report;
}

} // namespace segue::train
