#include "segue/task/generate.hpp"

#include "segue/exec/executor.hpp"
#include "segue/exec/run.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

namespace segue::task {
namespace {

// W(s) = diag(w_k(s) I) with w_k interpolated linearly between the profile's rows.
class ProfileWeights final : public exec::WeightSource {
 public:
   ProfileWeights(const BlendLayout &layout, const CsvTable &profile) : layout_(&layout) {
      const int phase = profile.column("s");
      phase_ = profile.rows.col(phase);
      if (phase_.size() < 2) // the interpolation below needs two rows
         throw InputError(
             fmt::format("{}: {} data rows, at least 2 are needed", profile.file, phase_.size()));
      for (long r = 1; r < phase_.size(); ++r)
         if (!(phase_[r] > phase_[r - 1]))
            throw InputError(fmt::format(
                "{}: line {}: column 's': the phase must increase strictly", profile.file, r + 2));
      weights_.resize(profile.rows.rows(), long(layout.skills.size()));
      for (std::size_t k = 0; k < layout.skills.size(); ++k) {
         const auto c = profile.column("w_" + layout.skills[k].name);
         weights_.col(long(k)) = profile.rows.col(c);
         if ((weights_.col(long(k)).array() < 0.0).any())
            throw InputError(fmt::format("{}: column 'w_{}': weights must be non-negative",
                                         profile.file, layout.skills[k].name));
      }
      current_.resize(long(layout.skills.size()));
   }

   void weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept override {
      skill_weights(s, current_);
      exec::diagonal_weights(*layout_, current_, W);
   }

   void skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept override {
      const auto  *begin = phase_.data(), *end = phase_.data() + phase_.size();
      const auto  *it = std::upper_bound(begin, end, s);
      const long   hi = std::clamp<long>(it - begin, 1, phase_.size() - 1), lo = hi - 1;
      const double a = std::clamp((s - phase_[lo]) / (phase_[hi] - phase_[lo]), 0.0, 1.0);
      w = (1.0 - a) * weights_.row(lo).transpose() + a * weights_.row(hi).transpose();
   }

 private:
   const BlendLayout *layout_;
   Eigen::VectorXd    phase_;
   Eigen::MatrixXd    weights_; // rows × skills
   Eigen::VectorXd    current_;
};

} // namespace

std::string generate_demonstration(Task &task, const CsvTable &profile) {
   const Manifest &m = task.manifest;
   auto execution = make_execution(task, std::make_unique<ProfileWeights>(task.layout, profile));
   for (auto &instance : task.skills)
      instance->reset();
   const Eigen::Map<const Eigen::VectorXd> q0(m.execution.q0.data(), long(m.execution.q0.size()));
   const auto traj = exec::run(*execution->executor, q0, {m.execution.steps, 0});
   // A demonstration is only worth its name if every skill took part to the end.
   if (!traj.exclusions.empty())
      throw PluginFailure(
          fmt::format("{}: the generating run lost skill '{}' at step {}: {}", m.file,
                      task.layout.skills[std::size_t(traj.exclusions[0].skill)].name,
                      traj.exclusions[0].step, traj.exclusions[0].message.data()));
   if (!traj.status.ok())
      throw PluginFailure(fmt::format("{}: the generating run stopped at step {}: {}", m.file,
                                      traj.status.step, traj.message));

   // Columns: the joints, then every quantity under its demonstration column names, each name once
   // (a joints quantity mapped to the q_<joint> columns is already there).
   struct Column {
      std::string name;
      bool        joint; // from q, else from the quantity values
      long        index;
   };
   std::vector<Column> columns;
   const auto          add = [&](std::string name, bool joint, long index) {
      for (const auto &c : columns)
         if (c.name == name)
            return;
      columns.push_back({std::move(name), joint, index});
   };
   for (std::size_t j = 0; j < task.robot->joint_names().size(); ++j)
      add("q_" + task.robot->joint_names()[j], true, long(j));
   const auto &map = execution->executor->task_map();
   for (int i = 0; i < map.size(); ++i) {
      const auto &q = m.quantities[std::size_t(i)];
      for (int j = 0; j < q.spec.dim; ++j)
         add(m.training ? m.training->demonstrations.front().columns.at(q.spec.name)[std::size_t(j)]
                        : fmt::format("{}[{}]", q.spec.name, j),
             false, map.entry(i).value_offset + j);
   }
   std::ostringstream csv;
   csv << "step,s";
   for (const auto &c : columns)
      csv << ',' << c.name;
   for (const auto &s : task.layout.skills)
      csv << ",w_" << s.name;
   csv << '\n';
   for (int t = 0; t < traj.completed; ++t) {
      csv << t << ',' << fmt::format("{:.17g}", traj.phase[t]);
      for (const auto &c : columns)
         csv << ','
             << fmt::format("{:.17g}",
                            c.joint ? traj.q(t + 1, c.index) : traj.values(t + 1, c.index));
      for (long k = 0; k < traj.skill_weights.cols(); ++k)
         csv << ',' << fmt::format("{:.17g}", traj.skill_weights(t, k));
      csv << '\n';
   }
   return csv.str();
}

} // namespace segue::task
