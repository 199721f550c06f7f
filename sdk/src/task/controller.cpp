// segue::Controller (segue/controller.hpp): a task, its weights and an executor behind a facade
// that keeps `segue run`'s phase policy and looks quantities and skills up by name.
#include "segue/controller.hpp"

#include "segue/exec/weight_source.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace segue {

struct Controller::Impl {
   std::shared_ptr<task::Task>                 task;
   std::shared_ptr<const weights::WeightModel> model; // null: the manual sequence
   std::unique_ptr<task::Execution>            execution;
   Eigen::VectorXd                             qdot;   // step(q, t)'s command
   Eigen::VectorXd                             values; // quantities at the last step's q
   int                                         steps_done = 0;
   double                                      start_time = 0.0;
   double                                      phase = 0.0;

   exec::Executor &executor() const noexcept { return *execution->executor; }
};

namespace {

std::vector<int> manual_order(const task::Manifest &m) {
   std::vector<int> order;
   // The manifest reader checked the names; no order given: the skills in manifest order.
   for (const auto &name : m.execution.manual_order)
      order.push_back(m.skill_index(name));
   if (order.empty())
      for (std::size_t k = 0; k < m.skills.size(); ++k)
         order.push_back(int(k));
   return order;
}

std::shared_ptr<task::Task> load(const std::string &manifest, const ControllerOptions &options) {
   return std::make_shared<task::Task>(task::load_task(
       manifest, options.plugin_paths,
       options.variables_file.empty() ? task::Variables{}
                                      : task::read_variables_file(options.variables_file),
       options.variables_file));
}

template <class Names> std::string listed(const Names &names) {
   std::string text;
   for (const auto &name : names)
      text += (text.empty() ? "" : ", ") + std::string(name);
   return text;
}

} // namespace

Controller::Controller(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
   const int dof = impl_->executor().dof();
   impl_->qdot = Eigen::VectorXd::Zero(dof);
   impl_->values = Eigen::VectorXd::Zero(impl_->executor().task_map().value_size());
   reset();
}

Controller::Controller(std::shared_ptr<task::Task>                 task,
                       std::shared_ptr<const weights::WeightModel> model)
    : Controller([&] {
         if (!task || !model)
            throw std::invalid_argument("Controller: needs a task and a weight model (not null)");
         auto impl = std::make_unique<Impl>();
         impl->execution = task::make_execution(*task, *model);
         impl->task = std::move(task);
         impl->model = std::move(model);
         return impl;
      }()) {}

Controller::Controller(const std::string       &manifest,
                       const std::string       &model_file,
                       const ControllerOptions &options)
    : Controller([&] {
         auto                                        task = load(manifest, options);
         std::shared_ptr<const weights::WeightModel> model =
             task::load_model_file(model_file, *task);
         return Controller(std::move(task), std::move(model));
      }()) {}

Controller Controller::manual(std::shared_ptr<task::Task> task) {
   if (!task)
      throw std::invalid_argument("Controller::manual: needs a task (not null)");
   auto        impl = std::make_unique<Impl>();
   const auto &m = task->manifest;
   impl->execution = task::make_execution(
       *task, std::make_unique<exec::SequentialWeights>(task->layout, manual_order(m),
                                                        m.execution.manual_speed_fraction,
                                                        m.execution.manual_min_steps));
   impl->task = std::move(task);
   return Controller(std::move(impl));
}

Controller Controller::manual(const std::string &manifest, const ControllerOptions &options) {
   return manual(load(manifest, options));
}

Controller::Controller(Controller &&) noexcept = default;
Controller &Controller::operator=(Controller &&) noexcept = default;
Controller::~Controller() = default;

void Controller::reset(const Eigen::Ref<const Eigen::VectorXd> &q0) {
   auto &e = impl_->executor();
   if (q0.size() != e.dof())
      throw std::invalid_argument(fmt::format("Controller::reset: q0 has {} entries, the robot {} "
                                              "joints ({})",
                                              q0.size(), e.dof(), listed(joint_names())));
   for (int j = 0; j < e.dof(); ++j)
      if (!std::isfinite(q0[j]))
         throw std::invalid_argument(fmt::format("Controller::reset: q0[{}] (joint '{}') is {}", j,
                                                 joint_names()[std::size_t(j)], q0[j]));
   for (auto &instance : impl_->task->skills)
      if (instance->reset() != SEGUE_OK)
         throw task::PluginFailure(
             fmt::format("skill '{}': {}", instance->info().id, instance->last_error()));
   e.reset();
   e.quantity_values(q0, impl_->values);
   impl_->qdot.setZero();
   impl_->steps_done = 0;
   impl_->phase = 0.0;
}

void Controller::reset() {
   reset(q0());
}

exec::StepStatus Controller::step(const Eigen::Ref<const Eigen::VectorXd> &q,
                                  double                                   measured_time,
                                  Eigen::Ref<Eigen::VectorXd>              qdot) noexcept {
   Impl &d = *impl_;
   if (d.steps_done == 0)
      d.start_time = measured_time;
   const double elapsed = measured_time - d.start_time;
   const auto  &x = d.task->manifest.execution;
   // `segue run`'s s_t = t/(N − 1) with t = τ/dt (exec::run). A τ on the dt grid to within 1e-9
   // of a period counts as the grid point: τ/dt is rarely an exact integer in floating point, and
   // the phase is then exactly `segue run`'s (a run stepped at t·dt reproduces its trajectory).
   double       periods = elapsed / x.dt;
   const double nearest = std::round(periods);
   if (std::abs(periods - nearest) <= 1e-9 * std::max(1.0, nearest))
      periods = nearest;
   const double s = x.steps <= 1 ? 1.0 : periods / double(x.steps - 1);
   d.phase = s >= 1.0 ? 1.0 : s <= 0.0 ? 0.0 : s;
   const exec::StepStatus status = d.executor().step(q, d.phase, elapsed, qdot);
   ++d.steps_done;
   const auto &values = d.executor().record().values;
   if (status.ok() && values.size() == d.values.size())
      d.values = values;
   return status;
}

const Eigen::VectorXd &Controller::step(const Eigen::Ref<const Eigen::VectorXd> &q,
                                        double measured_time) noexcept {
   step(q, measured_time, impl_->qdot);
   return impl_->qdot;
}

const exec::StepStatus &Controller::status() const noexcept {
   return impl_->executor().status();
}

double Controller::phase() const noexcept {
   return impl_->phase;
}

bool Controller::finished() const noexcept {
   return impl_->steps_done >= planned_steps();
}

Eigen::Map<const Eigen::VectorXd> Controller::quantity(int index) const noexcept {
   const auto &entry = impl_->executor().task_map().entry(index);
   return {impl_->values.data() + entry.value_offset, entry.dim};
}

Eigen::Map<const Eigen::VectorXd> Controller::quantity(std::string_view name) const {
   return quantity(quantity_index(name));
}

double Controller::skill_weight(int index) const noexcept {
   return impl_->executor().record().skill_weights[index];
}

double Controller::skill_weight(std::string_view name) const {
   return skill_weight(skill_index(name));
}

std::span<const exec::Exclusion> Controller::exclusions() const noexcept {
   return impl_->executor().exclusions();
}

int Controller::quantity_index(std::string_view name) const {
   const auto &map = impl_->executor().task_map();
   for (int i = 0; i < map.size(); ++i)
      if (map.entry(i).name == name)
         return i;
   throw std::invalid_argument(fmt::format("Controller: no quantity '{}' in task '{}' (quantities: "
                                           "{})",
                                           name, impl_->task->manifest.name,
                                           listed(quantity_names())));
}

int Controller::skill_index(std::string_view name) const {
   const auto &skills = impl_->executor().layout().skills;
   for (std::size_t k = 0; k < skills.size(); ++k)
      if (skills[k].name == name)
         return int(k);
   throw std::invalid_argument(fmt::format("Controller: no skill '{}' in task '{}' (skills: {})",
                                           name, impl_->task->manifest.name,
                                           listed(skill_names())));
}

std::vector<std::string> Controller::quantity_names() const {
   const auto              &map = impl_->executor().task_map();
   std::vector<std::string> names;
   for (int i = 0; i < map.size(); ++i)
      names.push_back(map.entry(i).name);
   return names;
}

std::vector<std::string> Controller::skill_names() const {
   std::vector<std::string> names;
   for (const auto &s : impl_->executor().layout().skills)
      names.push_back(s.name);
   return names;
}

const std::vector<std::string> &Controller::joint_names() const noexcept {
   return impl_->executor().robot().joint_names();
}

int Controller::dof() const noexcept {
   return impl_->executor().dof();
}

double Controller::dt() const noexcept {
   return impl_->task->manifest.execution.dt;
}

int Controller::planned_steps() const noexcept {
   const auto &x = impl_->task->manifest.execution;
   return x.steps + x.extra_steps;
}

Eigen::VectorXd Controller::q0() const {
   const auto &q0 = impl_->task->manifest.execution.q0;
   return Eigen::Map<const Eigen::VectorXd>(q0.data(), long(q0.size()));
}

const std::string &Controller::name() const noexcept {
   return impl_->task->manifest.name;
}

const task::Task &Controller::task() const noexcept {
   return *impl_->task;
}

} // namespace segue
