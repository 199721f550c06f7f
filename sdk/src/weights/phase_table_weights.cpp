#include "segue/weights/phase_table_weights.hpp"

#include "json_checks.hpp"

#include "segue/qp/solver.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace segue::weights {

PhaseTableWeights::PhaseTableWeights(SkillBlocks     blocks,
                                     Eigen::VectorXd phases,
                                     Eigen::MatrixXd weights)
    : WeightModel(std::move(blocks)), phases_(std::move(phases)), weights_(std::move(weights)) {
   if (phases_.size() < 1 || weights_.cols() != phases_.size() || weights_.rows() != n_skills())
      throw std::invalid_argument(
          "phase table: need n_skills × phases weights and at least one phase");
   for (long i = 1; i < phases_.size(); ++i)
      if (!(phases_[i] > phases_[i - 1]))
         throw std::invalid_argument(fmt::format("/phases/{}: phases must increase strictly", i));
   if (!weights_.allFinite() || (weights_.array() < 0.0).any())
      throw std::invalid_argument("/weights: weights must be finite and non-negative");
}

PhaseTableWeights PhaseTableWeights::fit(const BlendLayout                       &layout,
                                         std::span<const double>                  phases,
                                         const Eigen::Ref<const Eigen::MatrixXd> &z_hat,
                                         const Eigen::Ref<const Eigen::MatrixXd> &z_tilde) {
   const SkillBlocks blocks = SkillBlocks::from_layout(layout);
   const int         K = blocks.n_skills();
   const int         G = int(layout.groups.size());
   qp::Solver        solver;
   solver.prepare({K, G, 0, true});
   qp::Problem problem;
   problem.resize({K, G, 0, true});
   problem.A.setZero();
   for (int g = 0; g < G; ++g)
      for (int k : layout.groups[std::size_t(g)])
         problem.A(g, k) = 1.0;
   problem.b.setOnes();
   problem.lb.setZero();
   problem.ub.setConstant(std::numeric_limits<double>::infinity());
   problem.c.setZero();

   // Samples in phase order; equal phases (several demonstrations) are averaged.
   std::vector<long> order(phases.size());
   std::iota(order.begin(), order.end(), 0L);
   std::stable_sort(order.begin(), order.end(), [&](long a, long b) {
      return phases[std::size_t(a)] < phases[std::size_t(b)];
   });
   std::vector<double>          table_phases;
   std::vector<Eigen::VectorXd> table_weights;
   std::vector<int>             counts;
   Eigen::VectorXd              residual;
   for (long i : order) {
      // H = Σ_q (1/m_q) R_qᵀ R_q with R_q's columns the residuals z̃_q − ẑ_k of the skills on q.
      problem.Q.setZero();
      for (const auto &q : layout.quantities) {
         const double m = double(q.channels.size());
         for (int a : q.channels) {
            const auto &ca = layout.channels[std::size_t(a)];
            for (int b : q.channels) {
               const auto &cb = layout.channels[std::size_t(b)];
               const auto  ra = z_tilde.col(i).segment(ca.z_offset, ca.tangent_dim) -
                               z_hat.col(i).segment(ca.z_offset, ca.tangent_dim);
               const auto rb = z_tilde.col(i).segment(cb.z_offset, cb.tangent_dim) -
                               z_hat.col(i).segment(cb.z_offset, cb.tangent_dim);
               problem.Q(ca.skill, cb.skill) += 2.0 * ra.dot(rb) / m;
            }
         }
      }
      // A tiny ridge keeps Q positive definite where a skill's residual vanishes (weights not
      // identifiable there): it picks the most even split among equally good ones.
      problem.Q.diagonal().array() += 1e-9 * std::max(1e-12, problem.Q.trace() / K);
      if (solver.solve(problem) != qp::Status::optimal)
         throw std::runtime_error(fmt::format("phase-table fit: the QP at phase {} failed: {}",
                                              phases[std::size_t(i)],
                                              qp::to_string(solver.result().status)));
      const Eigen::VectorXd w = solver.result().z.cwiseMax(0.0);
      if (!table_phases.empty() && phases[std::size_t(i)] == table_phases.back()) {
         table_weights.back() += w;
         ++counts.back();
      } else {
         table_phases.push_back(phases[std::size_t(i)]);
         table_weights.push_back(w);
         counts.push_back(1);
      }
   }
   Eigen::VectorXd p(long(table_phases.size()));
   Eigen::MatrixXd W(K, long(table_phases.size()));
   for (std::size_t j = 0; j < table_phases.size(); ++j) {
      p[long(j)] = table_phases[j];
      W.col(long(j)) = table_weights[j] / double(counts[j]);
   }
   return PhaseTableWeights(blocks, std::move(p), std::move(W));
}

std::unique_ptr<WeightModel> PhaseTableWeights::clone() const {
   return std::make_unique<PhaseTableWeights>(*this);
}

std::unique_ptr<WeightModel::Workspace> PhaseTableWeights::make_workspace(int capacity) const {
   auto ws = std::make_unique<Workspace>();
   ws->capacity = capacity;
   ws->w_diag.resize(n_z(), capacity);
   ws->dw_diag.resize(n_z(), capacity);
   return ws;
}

void PhaseTableWeights::forward_batch(std::span<const double> phases,
                                      Workspace              &ws) const noexcept {
   ws.batch = int(phases.size());
   const long n = phases_.size();
   for (std::size_t b = 0; b < phases.size(); ++b) {
      const double s = phases[b];
      const auto  *it = std::upper_bound(phases_.data(), phases_.data() + n, s);
      const long   hi = std::clamp<long>(it - phases_.data(), 0, n - 1);
      const long   lo = std::max<long>(hi - 1, 0);
      const double a =
          hi == lo ? 0.0 : std::clamp((s - phases_[lo]) / (phases_[hi] - phases_[lo]), 0.0, 1.0);
      for (int k = 0; k < n_skills(); ++k) {
         const double w = (1.0 - a) * weights_(k, lo) + a * weights_(k, hi);
         ws.w_diag.col(long(b))
             .segment(blocks_.z_offset[std::size_t(k)], blocks_.z_dim[std::size_t(k)])
             .setConstant(w);
      }
   }
}

void PhaseTableWeights::batch_skill_weights(const Workspace            &ws,
                                            int                         b,
                                            Eigen::Ref<Eigen::VectorXd> w) const noexcept {
   for (int k = 0; k < n_skills(); ++k)
      w[k] = ws.w_diag(blocks_.z_offset[std::size_t(k)], b);
}

nlohmann::json PhaseTableWeights::to_json() const {
   nlohmann::json j = json_header();
   j["phases"] = std::vector<double>(phases_.data(), phases_.data() + phases_.size());
   nlohmann::json rows = nlohmann::json::array();
   for (int k = 0; k < n_skills(); ++k) {
      const Eigen::VectorXd row = weights_.row(k).transpose();
      rows.push_back(std::vector<double>(row.data(), row.data() + row.size()));
   }
   j["weights"] = rows;
   return j;
}

PhaseTableWeights PhaseTableWeights::from_json(const nlohmann::json &json,
                                               const SkillBlocks    &blocks) {
   if (!json.contains("phases") || !json["phases"].is_array())
      throw std::invalid_argument("/phases: missing; expected the demonstrated phases");
   if (!json.contains("weights") || !json["weights"].is_array() ||
       int(json["weights"].size()) != blocks.n_skills())
      throw std::invalid_argument("/weights: expected one row of weights per skill");
   const auto     &phases = json["phases"];
   Eigen::VectorXd p(long(phases.size()));
   for (std::size_t i = 0; i < phases.size(); ++i) {
      p[long(i)] = detail::bounded_number(phases[i], 1.0, fmt::format("/phases/{}", i));
      if (p[long(i)] < 0.0 || (i > 0 && p[long(i)] < p[long(i) - 1]))
         throw std::invalid_argument(fmt::format(
             "/phases/{}: {} is not a phase in [0, 1] after the previous one", i, p[long(i)]));
   }
   Eigen::MatrixXd W(blocks.n_skills(), p.size());
   for (int k = 0; k < blocks.n_skills(); ++k) {
      const auto &row = json["weights"][std::size_t(k)];
      if (!row.is_array() || long(row.size()) != p.size())
         throw std::invalid_argument(
             fmt::format("/weights/{}: {} values for {} phases", k, row.size(), p.size()));
      for (long i = 0; i < p.size(); ++i)
         W(k, i) = detail::bounded_number(row[std::size_t(i)], detail::max_parameter,
                                          fmt::format("/weights/{}/{}", k, i));
   }
   return PhaseTableWeights(blocks, std::move(p), std::move(W));
}

} // namespace segue::weights
