#include "segue/exec/executor.hpp"

#include "segue/geometry/manifold.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace segue::exec {

const char *to_string(Fault fault) noexcept {
   switch (fault) {
   case Fault::none:
      return "none";
   case Fault::not_prepared:
      return "not_prepared";
   case Fault::bad_input:
      return "bad_input";
   case Fault::joint_limit:
      return "joint_limit";
   case Fault::non_finite_state:
      return "non_finite_state";
   case Fault::skill_error:
      return "skill_error";
   case Fault::skill_non_finite:
      return "skill_non_finite";
   case Fault::non_finite_weights:
      return "non_finite_weights";
   case Fault::qp_failed:
      return "qp_failed";
   case Fault::skill_overrun:
      return "skill_overrun";
   case Fault::no_skill_left:
      return "no_skill_left";
   }
   return "unknown";
}

namespace {

std::vector<robot::TaskQuantity>
task_quantities(const BlendLayout &layout, const std::vector<robot::QuantityBinding> &bindings) {
   if (bindings.size() != layout.quantities.size())
      throw std::invalid_argument("Executor: " + std::to_string(bindings.size()) +
                                  " robot bindings for " +
                                  std::to_string(layout.quantities.size()) + " quantities");
   std::vector<robot::TaskQuantity> out;
   for (std::size_t i = 0; i < bindings.size(); ++i) {
      const auto &q = layout.quantities[i];
      out.push_back({q.name, q.geometry, q.dim, bindings[i]});
   }
   return out;
}

template <class Derived> bool all_finite(const Eigen::DenseBase<Derived> &x) noexcept {
   return x.allFinite();
}

} // namespace

Executor::Executor(const BlendLayout                         &layout,
                   std::shared_ptr<const robot::RobotModel>   robot,
                   const std::vector<robot::QuantityBinding> &bindings,
                   std::vector<SkillEvaluator *>              skills,
                   WeightSource                              &weights,
                   const ExecutorOptions                     &options)
    : layout_(layout), task_(std::move(robot), task_quantities(layout, bindings)),
      skills_(std::move(skills)), weights_(&weights), options_(options) {
   if (skills_.size() != layout_.skills.size())
      throw std::invalid_argument("Executor: " + std::to_string(skills_.size()) +
                                  " skill evaluators for " + std::to_string(layout_.skills.size()) +
                                  " skills in the layout");
   for (std::size_t k = 0; k < skills_.size(); ++k)
      if (!skills_[k])
         throw std::invalid_argument("Executor: no evaluator for skill '" + layout_.skills[k].name +
                                     "'");
   if (!(options_.dt > 0.0) || !std::isfinite(options_.dt))
      throw std::invalid_argument("Executor: dt must be a positive number of seconds");
   if (!(options_.gain >= 0.0) || !std::isfinite(options_.gain))
      throw std::invalid_argument("Executor: the gain K must be finite and ≥ 0");
   if (!(options_.damping >= 0.0) || !std::isfinite(options_.damping))
      throw std::invalid_argument("Executor: the damping λ must be finite and ≥ 0");
   if (!(options_.quantity_weight_floor >= 0.0) || !std::isfinite(options_.quantity_weight_floor))
      throw std::invalid_argument("Executor: the quantity weight floor must be finite and ≥ 0");
   if (!(options_.limit_tolerance >= 0.0))
      throw std::invalid_argument("Executor: limit_tolerance must be ≥ 0");
   if (!(options_.skill_time_budget >= 0.0))
      throw std::invalid_argument("Executor: skill_time_budget must be ≥ 0 (0: no budget)");
   for (const auto &b : options_.quantity_bounds) {
      if (b.quantity < 0 || b.quantity >= int(layout_.quantities.size()))
         throw std::invalid_argument("Executor: a quantity bound names quantity " +
                                     std::to_string(b.quantity) + " of " +
                                     std::to_string(layout_.quantities.size()));
      const auto &q = layout_.quantities[std::size_t(b.quantity)];
      if (q.geometry != Geometry::euclidean || b.component < 0 || b.component >= q.dim)
         throw std::invalid_argument("Executor: quantity '" + q.name +
                                     "': bounds need a Euclidean quantity and a component below "
                                     "its dim (component " +
                                     std::to_string(b.component) + ")");
      if (std::isnan(b.lower) || std::isnan(b.upper) || b.lower > b.upper ||
          b.lower == std::numeric_limits<double>::infinity() ||
          b.upper == -std::numeric_limits<double>::infinity())
         throw std::invalid_argument("Executor: quantity '" + q.name + "' component " +
                                     std::to_string(b.component) +
                                     ": the bound needs lower ≤ upper (NaN is no bound)");
   }
}

int Executor::bound_rows() const noexcept {
   int rows = 0;
   for (const auto &b : options_.quantity_bounds)
      rows += int(std::isfinite(b.lower)) + int(std::isfinite(b.upper));
   return rows;
}

Executor::~Executor() = default;

void Executor::prepare() {
   const int n = dof(), n_z = layout_.n_z;
   int       state = 0, output = 0;
   state_base_.clear();
   output_base_.clear();
   for (const auto &skill : layout_.skills) {
      state_base_.push_back(state);
      output_base_.push_back(output);
      state += skill.state_size;
      output += skill.output_size;
   }
   state_ = Eigen::VectorXd::Zero(state);
   output_ = Eigen::VectorXd::Zero(output);
   J_ = Eigen::MatrixXd::Zero(n_z, n);
   W_ = Eigen::MatrixXd::Zero(n_z, n_z);
   WJ_ = Eigen::MatrixXd::Zero(n_z, n);
   const int       rows = bound_rows();
   const qp::Sizes sizes{n, 0, rows, true};
   problem_.resize(sizes);
   solver_.prepare(sizes, options_.qp);
   warm_.assign(std::size_t(2 * n + rows), 0);
   record_.q = Eigen::VectorXd::Zero(n);
   record_.qdot = Eigen::VectorXd::Zero(n);
   record_.values = Eigen::VectorXd::Zero(task_.value_size());
   record_.skill_weights = Eigen::VectorXd::Zero(Eigen::Index(layout_.skills.size()));
   record_.d = Eigen::VectorXd::Zero(n_z);
   excluded_.assign(layout_.skills.size(), 0);
   exclusions_.assign(layout_.skills.size(), Exclusion{});
   scale_ = Eigen::VectorXd::Ones(n_z);
   floor_scale_ = Eigen::VectorXd::Ones(n_z);
   group_sum_ = Eigen::VectorXd::Zero(Eigen::Index(layout_.groups.size()));
   prepared_ = true;
   reset();
}

void Executor::reset() noexcept {
   step_ = 0;
   warm_count_ = 0;
   status_ = StepStatus{};
   message_[0] = '\0';
   record_.step = -1;
   std::fill(excluded_.begin(), excluded_.end(), 0);
   exclusion_count_ = 0;
   weights_->reset();
}

void Executor::exclude(int k, Fault fault, int code, int step) noexcept {
   excluded_[std::size_t(k)] = 1;
   Exclusion &e = exclusions_[std::size_t(exclusion_count_++)];
   e.skill = k;
   e.step = step;
   e.fault = fault;
   e.code = code;
   const std::size_t length = std::min(std::strlen(message_.data()), e.message.size() - 1);
   std::memcpy(e.message.data(), message_.data(), length); // truncated, always terminated
   e.message[length] = '\0';
}

void Executor::renormalise_weights() noexcept {
   const auto &w = record_.skill_weights;
   group_sum_.setZero();
   for (std::size_t k = 0; k < layout_.skills.size(); ++k)
      if (!excluded_[k])
         group_sum_[layout_.skills[k].group] += w[Eigen::Index(k)];
   for (std::size_t k = 0; k < layout_.skills.size(); ++k) {
      const auto  &skill = layout_.skills[k];
      const double factor = excluded_[k] ? 0.0 : 1.0 / std::max(group_sum_[skill.group], 1e-12);
      scale_.segment(skill.z_offset, skill.z_dim).setConstant(std::sqrt(factor));
      record_.skill_weights[Eigen::Index(k)] *= factor;
   }
   W_.array().colwise() *= scale_.array();
   W_.array().rowwise() *= scale_.transpose().array();
}

void Executor::floor_quantity_weights() noexcept {
   bool floored = false;
   for (const auto &quantity : layout_.quantities) {
      double total = 0.0;
      for (const int c : quantity.channels)
         total += W_(layout_.channels[std::size_t(c)].z_offset,
                     layout_.channels[std::size_t(c)].z_offset);
      const double factor =
          total < options_.quantity_weight_floor
              ? std::sqrt(options_.quantity_weight_floor / std::max(total, 1e-300))
              : 1.0;
      for (const int c : quantity.channels) {
         const auto &channel = layout_.channels[std::size_t(c)];
         floor_scale_.segment(channel.z_offset, channel.tangent_dim).setConstant(factor);
      }
      floored = floored || factor != 1.0;
   }
   if (!floored)
      return; // bit for bit eq. (5) whenever no quantity is below the floor
   W_.array().colwise() *= floor_scale_.array();
   W_.array().rowwise() *= floor_scale_.transpose().array();
}

StepStatus
Executor::fail(Fault fault, int skill, int constraint, Eigen::Ref<Eigen::VectorXd> qdot) noexcept {
   qdot.setZero();
   record_.qdot.setZero();
   status_.fault = fault;
   status_.skill = skill;
   status_.constraint = constraint;
   status_.message = message_.data();
   return status_;
}

void Executor::quantity_values(const Eigen::Ref<const Eigen::VectorXd> &q,
                               Eigen::Ref<Eigen::VectorXd>              out) noexcept {
   task_.update(q);
   out = task_.values();
}

StepStatus Executor::step(const Eigen::Ref<const Eigen::VectorXd> &q,
                          double                                   phase,
                          double                                   time,
                          Eigen::Ref<Eigen::VectorXd>              qdot) noexcept {
   const int n = dof();
   if (!prepared_) {
      qdot.setZero();
      StepStatus s;
      s.fault = Fault::not_prepared;
      s.message = "Executor::step() called before prepare()";
      return s;
   }
   const int t = step_++;
   record_.step = t;
   record_.phase = phase;
   record_.time = time;
   if (status_.fault != Fault::none) { // latched: hold zero until reset()
      qdot.setZero();
      record_.qdot.setZero();
      return status_;
   }
   status_.step = t;
   status_.qp_status = qp::Status::optimal;
   const auto message = [this](const char *format, auto... args) noexcept {
      std::snprintf(message_.data(), message_.size(), format, args...);
   };

   if (q.size() != n || qdot.size() != n) {
      message("step %d: q has %d entries and qdot %d, the robot has %d joints", t, int(q.size()),
              int(qdot.size()), n);
      if (qdot.size() != n) {
         status_.fault = Fault::bad_input;
         status_.message = message_.data();
         return status_;
      }
      return fail(Fault::bad_input, -1, -1, qdot);
   }
   record_.q = q;
   const auto &names = task_.model().joint_names();
   const auto &limits = task_.model().limits();
   for (int j = 0; j < n; ++j) {
      if (!std::isfinite(q[j])) {
         message("step %d: measured joint '%s' is %g", t, names[std::size_t(j)].c_str(), q[j]);
         return fail(Fault::bad_input, -1, j, qdot);
      }
      const auto  &l = limits[std::size_t(j)];
      const double tol = options_.limit_tolerance;
      if (options_.position_limits && (q[j] < l.lower - tol || q[j] > l.upper + tol)) {
         message("step %d: joint '%s' at %.6g is beyond its limits [%.6g, %.6g] (tolerance %g)", t,
                 names[std::size_t(j)].c_str(), q[j], l.lower, l.upper, tol);
         return fail(Fault::joint_limit, -1, j, qdot);
      }
   }

   // 1. Quantities and their Jacobians.
   task_.update(q);
   for (int i = 0; i < task_.size(); ++i) {
      if (!all_finite(task_.value(i)) || !all_finite(task_.jacobian(i))) {
         message("step %d: quantity '%s' is not finite at this q", t, task_.entry(i).name.c_str());
         return fail(Fault::non_finite_state, -1, i, qdot);
      }
   }
   record_.values = task_.values();

   // 2. Skills, 3. desired displacement per step d and the stacked Jacobian J (z order).
   bool newly_excluded = false;
   for (std::size_t k = 0; k < skills_.size(); ++k) {
      const BlendLayout::Skill &skill = layout_.skills[k];
      double *const             state = state_.data() + state_base_[k];
      double *const             out = output_.data() + output_base_[k];
      if (excluded_[k]) {
         record_.d.segment(skill.z_offset, skill.z_dim).setZero();
         continue;
      }
      for (const int c : skill.channels) {
         const BlendLayout::Channel &ch = layout_.channels[std::size_t(c)];
         Eigen::Map<Eigen::VectorXd>(state + ch.state_offset, ch.dim) = task_.value(ch.quantity);
      }
      const bool timed = options_.skill_time_budget > 0.0; // no clock reads without a budget
      const auto start =
          timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
      const int code = skills_[k]->evaluate(state, skill.state_size, phase, time, options_.dt, out,
                                            skill.output_size);
      const double seconds =
          timed ? std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                : 0.0;
      Fault fault = Fault::none;
      int   output_index = -1;
      if (code != 0) {
         const char *why = skills_[k]->last_error();
         message("step %d: skill '%s' failed with code %d: %s", t, skill.name.c_str(), code,
                 why ? why : "");
         fault = Fault::skill_error;
      } else {
         for (int i = 0; i < skill.output_size && fault == Fault::none; ++i) {
            if (!std::isfinite(out[i])) {
               message("step %d: skill '%s' output %d is %g", t, skill.name.c_str(), i, out[i]);
               fault = Fault::skill_non_finite;
               output_index = i;
            }
         }
      }
      if (fault == Fault::none && timed && seconds > options_.skill_time_budget) {
         message("step %d: skill '%s' took %.1f us, over its budget of %.1f us", t,
                 skill.name.c_str(), seconds * 1e6, options_.skill_time_budget * 1e6);
         fault = Fault::skill_overrun;
      }
      if (fault != Fault::none) {
         if (!options_.exclude_faulty_skills) {
            status_.code = code;
            return fail(fault, int(k), output_index, qdot);
         }
         exclude(int(k), fault, code, t);
         newly_excluded = true;
         record_.d.segment(skill.z_offset, skill.z_dim).setZero();
         continue;
      }
      for (const int c : skill.channels) {
         const BlendLayout::Channel       &ch = layout_.channels[std::size_t(c)];
         const auto                       &quantity = layout_.quantities[std::size_t(ch.quantity)];
         Eigen::Map<const Eigen::VectorXd> output(out + ch.output_offset, ch.output_size);
         auto                              d = record_.d.segment(ch.z_offset, ch.tangent_dim);
         desired_displacement(ch, quantity.geometry, task_.value(ch.quantity), output,
                              options_.gain, options_.dt, d);
         J_.middleRows(ch.z_offset, ch.tangent_dim) = task_.jacobian(ch.quantity);
      }
   }

   // A quantity every skill of which is excluded cannot be driven: hold still from now on.
   if (newly_excluded) {
      for (std::size_t i = 0; i < layout_.quantities.size(); ++i) {
         const auto &channels = layout_.quantities[i].channels;
         const bool  left = std::any_of(channels.begin(), channels.end(), [&](int c) {
            return !excluded_[std::size_t(layout_.channels[std::size_t(c)].skill)];
         });
         if (left)
            continue;
         const Exclusion &last = exclusions_[std::size_t(exclusion_count_ - 1)];
         message("step %d: no skill left for quantity '%s' (%s)", t,
                 layout_.quantities[i].name.c_str(), last.message.data());
         status_.code = last.code;
         return fail(Fault::no_skill_left, last.skill, int(i), qdot);
      }
   }

   // 4. W(s), renormalised over the skills left when some were excluded.
   weights_->weights(phase, W_);
   weights_->skill_weights(phase, record_.skill_weights);
   if (!all_finite(W_)) {
      message("step %d: W(s = %g) has a non-finite entry", t, phase);
      return fail(Fault::non_finite_weights, -1, -1, qdot);
   }
   if (exclusion_count_ > 0)
      renormalise_weights();
   if (options_.quantity_weight_floor > 0.0)
      floor_quantity_weights();

   // 5. eq. (5): Q = JᵀWJ + λI, c = −JᵀW d, bounds from the position and velocity limits.
   WJ_.noalias() = W_ * J_;
   problem_.Q.noalias() = J_.transpose() * WJ_;
   problem_.Q.diagonal().array() += options_.damping;
   problem_.c.noalias() = -WJ_.transpose() * record_.d;
   constexpr double infinity = std::numeric_limits<double>::infinity();
   for (int j = 0; j < n; ++j) {
      const auto  &l = limits[std::size_t(j)];
      const double v = options_.velocity_limits ? l.velocity * options_.dt : infinity;
      const double lo = options_.position_limits ? l.lower - q[j] : -infinity;
      const double hi = options_.position_limits ? l.upper - q[j] : infinity;
      // Clamping keeps lb ≤ ub when q overshoots a limit within the tolerance: the step moves back.
      problem_.lb[j] = std::clamp(lo, -v, v);
      problem_.ub[j] = std::clamp(hi, -v, v);
   }
   // Skill-space bounds, linearised: lower ≤ x + J Δq ≤ upper per bounded component.
   int row = 0;
   for (const auto &b : options_.quantity_bounds) {
      const double x = task_.value(b.quantity)[b.component];
      const auto   J = task_.jacobian(b.quantity).row(b.component);
      if (std::isfinite(b.lower)) { // −J Δq ≤ x − lower
         problem_.G.row(row) = -J;
         problem_.h[row++] = x - b.lower;
      }
      if (std::isfinite(b.upper)) { // J Δq ≤ upper − x
         problem_.G.row(row) = J;
         problem_.h[row++] = b.upper - x;
      }
   }
   const qp::Status qp_status =
       solver_.solve(problem_, std::span<const int>(warm_.data(), std::size_t(warm_count_)));
   const qp::Result &result = solver_.result();
   record_.qp_iterations = result.iterations;
   if (qp_status != qp::Status::optimal || !all_finite(result.z)) {
      message("step %d: the joint-space QP failed: %s", t, qp::to_string(qp_status));
      status_.qp_status = qp_status;
      warm_count_ = 0;
      return fail(Fault::qp_failed, -1, -1, qdot);
   }
   warm_count_ = int(std::min(result.active.indices.size(), warm_.size()));
   std::copy_n(result.active.indices.begin(), warm_count_, warm_.begin());

   // 6. The command.
   qdot = result.z / options_.dt;
   record_.qdot = qdot;
   status_.message = "";
   weights_->observe(record_);
   return status_;
}

} // namespace segue::exec
