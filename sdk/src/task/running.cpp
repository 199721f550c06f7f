// Running a task: its skills and robot wired to an executor with learned weights or the manual
// sequence, the run, and its checks evaluated.
#include "segue/task/running.hpp"

#include "segue/exec/weight_source.hpp"
#include "segue/task/csv_table.hpp"
#include "segue/task/errors.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

namespace segue::task {

int InstanceEvaluator::evaluate(const double *state,
                                int           state_size,
                                double        phase,
                                double        time,
                                double        dt,
                                double       *out,
                                int           out_size) noexcept {
   return instance_->evaluate(state, state_size, phase, time, dt, out, out_size);
}

const char *InstanceEvaluator::last_error() const noexcept {
   return instance_->last_error();
}

ModelWeights::ModelWeights(const weights::WeightModel &model)
    : model_(&model), workspace_(model.make_workspace(1)) {}

void ModelWeights::weights(double s, Eigen::Ref<Eigen::MatrixXd> W) noexcept {
   model_->evaluate(s, W, *workspace_);
}

void ModelWeights::skill_weights(double s, Eigen::Ref<Eigen::VectorXd> w) noexcept {
   model_->skill_weights(s, w, *workspace_);
}

std::unique_ptr<Execution> make_execution(Task &task, const weights::WeightModel &model) {
   return make_execution(task, std::make_unique<ModelWeights>(model));
}

std::unique_ptr<Execution> make_execution(Task &task, std::unique_ptr<exec::WeightSource> weights) {
   auto run = std::make_unique<Execution>();
   run->evaluators.reserve(task.skills.size());
   std::vector<exec::SkillEvaluator *> skills;
   for (auto &instance : task.skills) {
      run->evaluators.emplace_back(*instance);
      skills.push_back(&run->evaluators.back());
   }
   run->weights = std::move(weights);
   exec::ExecutorOptions options;
   options.dt = task.manifest.execution.dt;
   options.gain = task.manifest.execution.gain;
   options.damping = task.manifest.execution.damping;
   options.quantity_weight_floor = task.manifest.execution.quantity_weight_floor;
   options.skill_time_budget = task.manifest.execution.skill_time_budget_us * 1e-6;
   options.exclude_faulty_skills = task.manifest.execution.exclude_faulty_skills;
   for (const auto &q : task.manifest.quantities)
      for (std::size_t i = 0; i < q.lower.size(); ++i)
         if (std::isfinite(q.lower[i]) || std::isfinite(q.upper[i]))
            options.quantity_bounds.push_back(
                {task.layout.quantity_index(q.spec.name), int(i), q.lower[i], q.upper[i]});
   run->executor = std::make_unique<exec::Executor>(task.layout, task.robot, task.bindings, skills,
                                                    *run->weights, options);
   run->executor->prepare();
   return run;
}

namespace {

// The demonstrations' CSV tables, and the skill weights `model` gives at their phases (one matrix
// per demonstration: rows, skills) when there is a model: what weight_rmse and path_rmse compare.
void read_demonstrations(const Manifest               &m,
                         const weights::WeightModel   *model,
                         std::vector<CsvTable>        &demos,
                         std::vector<Eigen::MatrixXd> &learned) {
   if (!m.training)
      return;
   for (const auto &d : m.training->demonstrations)
      demos.push_back(read_csv(d.file));
   if (!model)
      return;
   auto workspace = model->make_workspace(1);
   for (std::size_t i = 0; i < demos.size(); ++i) {
      const auto     &table = demos[i];
      const int       phase_column = table.column(m.training->demonstrations[i].phase_column);
      Eigen::MatrixXd w(table.rows.rows(), model->n_skills());
      Eigen::VectorXd row(model->n_skills());
      for (long r = 0; r < table.rows.rows(); ++r) {
         model->skill_weights(table.rows(r, phase_column), row, *workspace);
         w.row(r) = row.transpose();
      }
      learned.push_back(std::move(w));
   }
}

// The memory the kernel says a new allocation can get (/proc/meminfo's MemAvailable), 0 when it
// does not say.
std::uint64_t available_memory_bytes() {
   std::ifstream meminfo("/proc/meminfo");
   std::string   key;
   std::uint64_t kib = 0;
   std::string   unit;
   while (meminfo >> key >> kib >> unit)
      if (key == "MemAvailable:")
         return kib * 1024;
   return 0;
}

RunOutcome run_with(Task &task, Execution &execution, const weights::WeightModel *model) {
   const Manifest &m = task.manifest;
   check_run_memory(task);
   for (auto &instance : task.skills)
      instance->reset();
   const Eigen::Map<const Eigen::VectorXd> q0(m.execution.q0.data(), long(m.execution.q0.size()));
   return finish_run(
       task, exec::run(*execution.executor, q0, {m.execution.steps, m.execution.extra_steps}),
       execution.executor->task_map(), model);
}

} // namespace

RunOutcome finish_run(Task                       &task,
                      exec::Trajectory            trajectory,
                      const robot::TaskMap       &map,
                      const weights::WeightModel *model) {
   const Manifest &m = task.manifest;
   RunOutcome      outcome;
   outcome.trajectory = std::move(trajectory);
   const auto &traj = outcome.trajectory;

   // One record row per completed step: the state after it (trajectory row t + 1).
   const int steps = traj.completed;
   auto     &record = outcome.record;
   record.dt = m.execution.dt;
   record.phase = traj.phase.head(steps);
   record.q = traj.q.middleRows(1, steps);
   record.skill_weights = traj.skill_weights.topRows(steps);
   for (int i = 0; i < map.size(); ++i)
      record.quantities.push_back(
          traj.values.block(1, map.entry(i).value_offset, steps, map.entry(i).dim));

   std::vector<CsvTable>        demos;
   std::vector<Eigen::MatrixXd> learned;
   read_demonstrations(m, model, demos, learned);
   outcome.checks = evaluate_checks(m, record, demos, learned);
   return outcome;
}

void check_run_memory(const Task &task) {
   const auto   &e = task.manifest.execution;
   std::uint64_t values = 0;
   for (const auto &q : task.layout.quantities)
      values += std::uint64_t(q.dim) + 1; // ambient coordinates: at most one more (a quaternion)
   const std::uint64_t rows = std::uint64_t(e.steps) + std::uint64_t(e.extra_steps) + 2;
   const std::uint64_t per_row = 8 * (3 + 3 * std::uint64_t(task.robot->joint_names().size()) +
                                      2 * values + 2 * std::uint64_t(task.skills.size()));
   const std::uint64_t needed = rows * per_row + predicted_run_bytes(task);
   const std::uint64_t available = available_memory_bytes();
   if (available > 0 && needed > available)
      throw InputError(fmt::format(
          "{}: /execution/steps: {} steps (and {} extra) need about {:.1f} GiB of memory for the "
          "trajectory, more than the {:.1f} GiB available; run fewer steps",
          task.manifest.file, e.steps, e.extra_steps, double(needed) / double(1ull << 30),
          double(available) / double(1ull << 30)));
}

RunOutcome run_task(Task &task, const weights::WeightModel &model) {
   const auto execution = make_execution(task, model);
   return run_with(task, *execution, &model);
}

RunOutcome run_task_manual(Task &task) {
   const Manifest  &m = task.manifest;
   std::vector<int> order;
   // The manifest reader checked the names; no order given: the skills in manifest order.
   for (const auto &name : m.execution.manual_order)
      order.push_back(m.skill_index(name));
   if (order.empty())
      for (std::size_t k = 0; k < m.skills.size(); ++k)
         order.push_back(int(k));
   const auto execution =
       make_execution(task, std::make_unique<exec::SequentialWeights>(
                                task.layout, order, m.execution.manual_speed_fraction,
                                m.execution.manual_min_steps));
   auto outcome = run_with(task, *execution, nullptr);
   outcome.mode = "manual";
   return outcome;
}

} // namespace segue::task
