#include "segue/exec/run.hpp"

#include <stdexcept>

namespace segue::exec {

Trajectory
run(Executor &executor, const Eigen::Ref<const Eigen::VectorXd> &q0, const RunOptions &options) {
   const int n = executor.dof();
   if (q0.size() != n)
      throw std::invalid_argument("run: q0 has " + std::to_string(q0.size()) +
                                  " entries, the robot " + std::to_string(n) + " joints");
   if (options.steps < 1 || options.extra_steps < 0)
      throw std::invalid_argument("run: needs steps ≥ 1 and extra_steps ≥ 0");
   const int    total = options.steps + options.extra_steps;
   const int    values = executor.task_map().value_size();
   const int    skills = int(executor.layout().skills.size());
   const double dt = executor.options().dt;

   executor.prepare();
   Trajectory out;
   out.phase.resize(total);
   out.time.resize(total);
   out.q.resize(total + 1, n);
   out.qdot.resize(total, n);
   out.values.resize(total + 1, values);
   out.skill_weights.resize(total, skills);

   Eigen::VectorXd q = q0, qdot(n);
   int             t = 0;
   for (; t < total; ++t) {
      const double     s = t >= options.steps - 1 ? 1.0 : double(t) / double(options.steps - 1);
      const StepStatus status = executor.step(q, s, t * dt, qdot);
      if (!status.ok()) {
         out.status = status;
         out.message = status.message;
         break;
      }
      const StepRecord &r = executor.record();
      out.phase[t] = s;
      out.time[t] = t * dt;
      out.q.row(t) = q.transpose();
      out.qdot.row(t) = qdot.transpose();
      out.values.row(t) = r.values.transpose();
      out.skill_weights.row(t) = r.skill_weights.transpose();
      q += dt * qdot;
   }
   out.completed = t;
   const auto excluded = executor.exclusions();
   out.exclusions.assign(excluded.begin(), excluded.end());
   out.q.row(t) = q.transpose();
   Eigen::VectorXd last(values);
   executor.quantity_values(q, last);
   out.values.row(t) = last.transpose();
   out.phase.conservativeResize(t);
   out.time.conservativeResize(t);
   out.q.conservativeResize(t + 1, n);
   out.qdot.conservativeResize(t, n);
   out.values.conservativeResize(t + 1, values);
   out.skill_weights.conservativeResize(t, skills);
   return out;
}

} // namespace segue::exec
