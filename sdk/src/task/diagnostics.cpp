// diagnose(): replays, the per-phase fit and per-skill removal for a trained model. The loss used
// for the comparisons is the solution loss on the skill weights (train::quantity_scales), whatever
// loss trained the model, so that models trained with any loss are judged alike.
#include "segue/task/diagnostics.hpp"

#include "checks/support.hpp"

#include "segue/task/running.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/phase_table_weights.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace segue::task {
namespace {

// Skill weights of the model at every sample's phase: skills × N.
Eigen::MatrixXd skill_weights_at(const weights::WeightModel &model, const Dataset &data) {
   auto            ws = model.make_workspace();
   Eigen::VectorXd w(model.n_skills());
   Eigen::MatrixXd all(model.n_skills(), long(data.phase.size()));
   for (std::size_t i = 0; i < data.phase.size(); ++i) {
      model.skill_weights(data.phase[i], w, *ws);
      all.col(long(i)) = w;
   }
   return all;
}

// Per quantity q, the mean over samples of ‖ỹ_q − y*_q‖²/σ_q², y*_q = Σ_k w_k ẑ_kq / Σ_k w_k over
// q's skills; the solution loss is their sum.
Eigen::VectorXd quantity_losses(const BlendLayout         &layout,
                                const Dataset             &data,
                                const std::vector<double> &sigma,
                                const Eigen::MatrixXd     &w) {
   Eigen::VectorXd sum = Eigen::VectorXd::Zero(long(layout.quantities.size()));
   const long      N = long(data.phase.size());
   Eigen::VectorXd num, y_tilde;
   for (long i = 0; i < N; ++i)
      for (std::size_t q = 0; q < layout.quantities.size(); ++q) {
         const auto &quantity = layout.quantities[q];
         num.setZero(quantity.tangent_dim);
         double total = 0.0;
         for (const int c : quantity.channels) {
            const auto &ch = layout.channels[std::size_t(c)];
            num += w(ch.skill, i) * data.z_hat.col(i).segment(ch.z_offset, ch.tangent_dim);
            total += w(ch.skill, i);
         }
         const auto &first = layout.channels[std::size_t(quantity.channels.front())];
         y_tilde = data.z_tilde.col(i).segment(first.z_offset, quantity.tangent_dim);
         const double error =
             total > 0.0 ? (y_tilde - num / total).squaredNorm() : y_tilde.squaredNorm();
         sum[long(q)] += error / (sigma[q] * sigma[q]);
      }
   return N ? Eigen::VectorXd(sum / double(N)) : sum;
}

double solution_loss(const BlendLayout         &layout,
                     const Dataset             &data,
                     const std::vector<double> &sigma,
                     const Eigen::MatrixXd     &w) {
   return quantity_losses(layout, data, sigma, w).sum();
}

// The replay steps at which quantity qi is compared with the demonstration: those where the model
// drives it (its skills' total weight at least execution.quantity_weight_floor) and has driven it
// for the executor's settling time (the steps the gain K needs to remove 95 % of an error).
// Where the total is below the floor the demonstration gave the model nothing to learn about the
// quantity (a demonstration made with the true weights leaves it free there: it follows the other
// quantities' null-space motion), and the replay shows the executor's floor (docs/learning.md,
// "Diagnostics"); the steps after that start from another value and converge back.
std::vector<bool>
driven_steps(const Manifest &m, const Task &task, const RunRecord &record, int qi, long rows) {
   const double      floor = m.execution.quantity_weight_floor;
   const double      gain = std::clamp(m.execution.gain, 1e-6, 1.0);
   const long        settle = gain < 1.0 ? long(std::ceil(std::log(20.0) / -std::log1p(-gain))) : 1;
   std::vector<bool> driven(std::size_t(rows), true);
   const auto       &layout = task.layout;
   const auto        q =
       std::find_if(layout.quantities.begin(), layout.quantities.end(), [&](const auto &x) {
          return x.name == m.quantities[std::size_t(qi)].spec.name;
       });
   if (floor <= 0.0 || q == layout.quantities.end() || record.skill_weights.cols() == 0)
      return driven;
   long since = settle; // the replay starts where the demonstration does
   for (long r = 0; r < rows && r < record.skill_weights.rows(); ++r) {
      double total = 0.0;
      for (const int c : q->channels)
         total += record.skill_weights(r, layout.channels[std::size_t(c)].skill);
      since = total < floor ? 0 : since + 1;
      driven[std::size_t(r)] = since >= settle;
   }
   return driven;
}

void replay(Task &task, const Dataset &data, const weights::WeightModel &model, Diagnostics &out) {
   const Manifest &m = task.manifest;
   for (std::size_t d = 0; d < m.training->demonstrations.size(); ++d) {
      const auto &demo = m.training->demonstrations[d];
      Variables   values = m.variables;
      for (const auto &[name, value] : demo.variables)
         values[name] = value;
      Task own =
          demo.variables.empty() ? Task{} : load_task(with_variables(m, values), task.options);
      Task       &setup = demo.variables.empty() ? task : own;
      const auto  run = run_task(setup, model);
      const auto &table = data.tables[d];
      const long  rows = std::min<long>(table.rows.rows(), run.record.steps());
      for (std::size_t qi = 0; qi < m.quantities.size(); ++qi) {
         const auto &spec = m.quantities[qi].spec;
         const auto  columns = demo.columns.find(spec.name);
         if (columns == demo.columns.end())
            continue;
         std::vector<long> index;
         for (const auto &name : columns->second)
            index.push_back(table.column(name));
         const auto      driven = driven_steps(m, setup, run.record, int(qi), rows);
         Eigen::VectorXd value(spec.dim), lo, hi;
         double          sum = 0.0;
         long            compared = 0;
         for (long r = 0; r < rows; ++r) {
            for (int i = 0; i < spec.dim; ++i)
               value[i] = table.rows(r, index[std::size_t(i)]);
            lo = r ? lo.cwiseMin(value) : value;
            hi = r ? hi.cwiseMax(value) : value;
            if (!driven[std::size_t(r)])
               continue;
            sum += std::pow(checks::distance_at(m, run.record, int(qi), int(r), value), 2);
            ++compared;
         }
         Diagnostics::Replay replay;
         replay.demonstration = int(d);
         replay.quantity = spec.name;
         replay.compared_steps = int(compared);
         replay.steps = int(rows);
         replay.rmse = compared ? std::sqrt(sum / double(compared)) : 0.0;
         const bool euclidean = spec.geometry == Geometry::euclidean;
         replay.extent = euclidean && rows ? (hi - lo).norm() : 0.0;
         replay.relative = euclidean ? replay.rmse / std::max(replay.extent, 1e-12) : replay.rmse;
         replay.drifts = replay.relative > (euclidean ? replay_tolerance : 0.1);
         if (replay.drifts)
            out.warnings.push_back(
                euclidean
                    ? fmt::format("replaying demonstration {} drifts: '{}' is {:.3g} ({:.1f} % of "
                                  "its extent {:.3g}) from it on average",
                                  d, spec.name, replay.rmse, 100.0 * replay.relative, replay.extent)
                    : fmt::format("replaying demonstration {} drifts: '{}' is {:.3g} rad from it "
                                  "on average",
                                  d, spec.name, replay.rmse));
         out.replays.push_back(replay);
      }
   }
}

} // namespace

Diagnostics diagnose(Task &task, const Dataset &data, const weights::WeightModel &model) {
   Diagnostics out;
   const auto &layout = task.layout;
   const auto  samples = to_samples(data);
   const auto  sigma = train::quantity_scales(layout, samples);
   const auto  w = skill_weights_at(model, data);
   out.loss = solution_loss(layout, data, sigma, w);

   // Only the diagonal weights carry a full model's blend in part: the per-phase comparisons are
   // for models whose W is diagonal.
   if (model.is_diagonal() &&
       model.type() != weights::to_string(weights::WeightType::phase_table)) {
      const auto table =
          weights::PhaseTableWeights::fit(layout, data.phase, data.z_hat, data.z_tilde);
      out.phase_table_loss = solution_loss(layout, data, sigma, skill_weights_at(table, data));
      // A network is smoother than the per-phase fit and does not match it exactly (a good fit was
      // measured at up to 14× a tiny per-phase loss); a stuck hand-over costs far more.
      out.far_from_phase_fit = out.loss > 10.0 * out.phase_table_loss + 0.2;
      if (out.far_from_phase_fit)
         out.warnings.push_back(fmt::format(
             "the model's loss {:.3g} is {:.1f}× the per-phase fit's {:.3g}: training may have "
             "stopped in a local minimum (try more restarts, or weights type 'phase_table' to "
             "compare)",
             out.loss, out.loss / std::max(out.phase_table_loss, 1e-300), out.phase_table_loss));
      const Eigen::VectorXd per_quantity = quantity_losses(layout, data, sigma, w);
      for (std::size_t k = 0; k < layout.skills.size(); ++k) {
         Diagnostics::SkillUse use;
         use.skill = layout.skills[k].name;
         use.max_weight = w.row(long(k)).maxCoeff();
         Eigen::MatrixXd without = w;
         without.row(long(k)).setZero();
         for (long i = 0; i < without.cols(); ++i) {
            double total = 0.0;
            for (const int j : layout.groups[std::size_t(layout.skills[k].group)])
               total += without(j, i);
            if (total > 0.0)
               for (const int j : layout.groups[std::size_t(layout.skills[k].group)])
                  without(j, i) /= total;
         }
         const Eigen::VectorXd per_quantity_without = quantity_losses(layout, data, sigma, without);
         use.loss_without = per_quantity_without.sum();
         // Idle: no quantity the skill drives is fitted worse without it (a quantity nobody can
         // fit would otherwise hide what the others gain).
         bool helps = false;
         for (const int c : layout.skills[k].channels) {
            const long q = layout.channels[std::size_t(c)].quantity;
            helps = helps || per_quantity_without[q] > 1.01 * per_quantity[q] + 1e-9;
         }
         use.idle_weight = use.max_weight >= 0.1 && !helps;
         if (use.idle_weight)
            out.warnings.push_back(fmt::format(
                "skill '{}' carries weight up to {:.2f} but removing it does not raise the loss "
                "({:.3g} → {:.3g}): it does not explain the demonstration where it has weight",
                use.skill, use.max_weight, out.loss, use.loss_without));
         out.skills.push_back(use);
      }
   }
   replay(task, data, model, out);
   return out;
}

nlohmann::ordered_json Diagnostics::to_json() const {
   nlohmann::ordered_json j;
   j["loss"] = loss;
   j["phase_table_loss"] = phase_table_loss;
   j["far_from_phase_fit"] = far_from_phase_fit;
   j["replays"] = nlohmann::ordered_json::array();
   for (const auto &r : replays)
      j["replays"].push_back({{"demonstration", r.demonstration},
                              {"quantity", r.quantity},
                              {"rmse", r.rmse},
                              {"extent", r.extent},
                              {"relative", r.relative},
                              {"steps", r.steps},
                              {"compared_steps", r.compared_steps},
                              {"drifts", r.drifts}});
   j["skills"] = nlohmann::ordered_json::array();
   for (const auto &s : skills)
      j["skills"].push_back({{"skill", s.skill},
                             {"max_weight", s.max_weight},
                             {"loss_without", s.loss_without},
                             {"idle_weight", s.idle_weight}});
   j["warnings"] = warnings;
   j["flagged"] = !warnings.empty();
   return j;
}

Diagnostics diagnose_trained(Task &task, const Dataset &data, const weights::WeightModel &model) {
   try {
      return diagnose(task, data, model);
   } catch (const std::exception &e) {
      Diagnostics diagnostics;
      diagnostics.warnings.push_back(fmt::format("no diagnosis of the model: {}", e.what()));
      return diagnostics;
   }
}

} // namespace segue::task
