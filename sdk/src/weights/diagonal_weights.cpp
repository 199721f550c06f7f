#include "segue/weights/diagonal_weights.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace segue::weights {

namespace {

struct DiagonalWorkspace final : WeightModel::Workspace {
   std::unique_ptr<DiagonalWeights::Pass> pass;
   Eigen::MatrixXd                        dw_skill; // n_skills × capacity
};

Mlp make_network(const BlendLayout &layout, const DiagonalOptions &options, std::uint64_t seed) {
   MlpArchitecture arch;
   arch.sizes = {1};
   arch.sizes.insert(arch.sizes.end(), options.hidden.begin(), options.hidden.end());
   arch.sizes.push_back(int(layout.skills.size()));
   arch.activation = options.activation;
   arch.negative_slope = options.negative_slope;
   Mlp    mlp(arch);
   Random random(seed);
   mlp.initialize(random);
   return mlp;
}

} // namespace

DiagonalWeights::DiagonalWeights(const BlendLayout     &layout,
                                 const DiagonalOptions &options,
                                 std::uint64_t          seed)
    : DiagonalWeights(SkillBlocks::from_layout(layout),
                      make_network(layout, options, seed),
                      options.logit_floor) {}

DiagonalWeights::DiagonalWeights(SkillBlocks blocks, Mlp network, double logit_floor)
    : WeightModel(std::move(blocks)), network_(std::move(network)), logit_floor_(logit_floor) {
   if (network_.n_inputs() != 1 || network_.n_outputs() != n_skills())
      throw std::invalid_argument(fmt::format(
          "diagonal weight network maps {} → {} values; expected 1 (the phase) → {} (one logit per "
          "skill)",
          network_.n_inputs(), network_.n_outputs(), n_skills()));
   if (!(logit_floor_ < 0.0))
      throw std::invalid_argument("logit_floor must be negative (e.g. -30)");
}

std::unique_ptr<WeightModel> DiagonalWeights::clone() const {
   return std::make_unique<DiagonalWeights>(*this);
}

void DiagonalWeights::get_parameters(Eigen::Ref<Eigen::VectorXd> theta) const noexcept {
   theta = network_.parameters();
}

void DiagonalWeights::set_parameters(const Eigen::Ref<const Eigen::VectorXd> &theta) noexcept {
   network_.parameters() = theta;
}

std::unique_ptr<DiagonalWeights::Pass> DiagonalWeights::make_pass(int capacity) const {
   auto p = std::make_unique<Pass>();
   p->cache = network_.make_cache(capacity);
   p->input = Eigen::MatrixXd::Zero(1, capacity);
   p->w = Eigen::MatrixXd::Zero(n_skills(), capacity);
   p->clamped = Eigen::MatrixXd::Zero(n_skills(), capacity);
   p->d_logit = Eigen::MatrixXd::Zero(n_skills(), capacity);
   return p;
}

void DiagonalWeights::forward_pass(std::span<const double> phases, Pass &pass) const noexcept {
   const int B = int(phases.size());
   for (int b = 0; b < B; ++b)
      pass.input(0, b) = phases[b];
   network_.forward(pass.input.leftCols(B), pass.cache);
   const auto logits = pass.cache.output();
   // eq. (7): one max-subtracted softmax per group; logits below max + floor are clamped.
   for (int b = 0; b < B; ++b) {
      for (const auto &group : blocks_.groups) {
         double top = logits(group.front(), b);
         for (int k : group)
            top = std::max(top, logits(k, b));
         double sum = 0.0;
         for (int k : group) {
            double     t = logits(k, b) - top;
            const bool clamp = !(t > logit_floor_); // also catches NaN
            pass.clamped(k, b) = clamp ? 1.0 : 0.0;
            if (clamp)
               t = logit_floor_;
            pass.w(k, b) = std::exp(t);
            sum += pass.w(k, b);
         }
         for (int k : group)
            pass.w(k, b) /= sum;
      }
   }
}

const Eigen::MatrixXd &DiagonalWeights::pass_weights(const Pass &pass) const noexcept {
   return pass.w;
}

void DiagonalWeights::backward_pass(const Eigen::Ref<const Eigen::MatrixXd> &dL_dw,
                                    Pass                                    &pass,
                                    Eigen::Ref<Eigen::VectorXd>              grad) const noexcept {
   const int B = pass.cache.batch;
   for (int b = 0; b < B; ++b) {
      for (const auto &group : blocks_.groups) {
         double mean = 0.0; // Σ_j w_j dL/dw_j
         for (int k : group)
            mean += pass.w(k, b) * dL_dw(k, b);
         for (int k : group)
            pass.d_logit(k, b) =
                pass.clamped(k, b) != 0.0 ? 0.0 : pass.w(k, b) * (dL_dw(k, b) - mean);
      }
   }
   network_.backward(pass.d_logit.leftCols(B), pass.cache, grad);
}

std::unique_ptr<WeightModel::Workspace> DiagonalWeights::make_workspace(int capacity) const {
   auto ws = std::make_unique<DiagonalWorkspace>();
   ws->capacity = capacity;
   ws->w_diag = Eigen::MatrixXd::Zero(n_z(), capacity);
   ws->dw_diag = Eigen::MatrixXd::Zero(n_z(), capacity);
   ws->pass = make_pass(capacity);
   ws->dw_skill = Eigen::MatrixXd::Zero(n_skills(), capacity);
   return ws;
}

void DiagonalWeights::forward_batch(std::span<const double> phases,
                                    Workspace              &base) const noexcept {
   auto     &ws = static_cast<DiagonalWorkspace &>(base);
   const int B = int(phases.size());
   ws.batch = B;
   forward_pass(phases, *ws.pass);
   for (int b = 0; b < B; ++b)
      for (int k = 0; k < n_skills(); ++k)
         ws.w_diag.col(b)
             .segment(blocks_.z_offset[k], blocks_.z_dim[k])
             .setConstant(ws.pass->w(k, b));
}

void DiagonalWeights::backward_batch(Workspace                  &base,
                                     Eigen::Ref<Eigen::VectorXd> grad) const noexcept {
   auto     &ws = static_cast<DiagonalWorkspace &>(base);
   const int B = ws.batch;
   for (int b = 0; b < B; ++b)
      for (int k = 0; k < n_skills(); ++k)
         ws.dw_skill(k, b) = ws.dw_diag.col(b).segment(blocks_.z_offset[k], blocks_.z_dim[k]).sum();
   backward_pass(ws.dw_skill.leftCols(B), *ws.pass, grad);
}

void DiagonalWeights::batch_skill_weights(const Workspace            &base,
                                          int                         b,
                                          Eigen::Ref<Eigen::VectorXd> w) const noexcept {
   w = static_cast<const DiagonalWorkspace &>(base).pass->w.col(b);
}

nlohmann::json DiagonalWeights::to_json() const {
   auto json = json_header();
   json["logit_floor"] = logit_floor_;
   json["network"] = network_.to_json();
   return json;
}

} // namespace segue::weights
