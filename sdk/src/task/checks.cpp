#include "segue/task/checks.hpp"

#include "segue/geometry/manifold.hpp"
#include "segue/task/errors.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace segue::task {
namespace {

int quantity_index(const Manifest &m, const std::string &name) {
   for (std::size_t i = 0; i < m.quantities.size(); ++i)
      if (m.quantities[i].spec.name == name)
         return int(i);
   return -1;
}

Eigen::VectorXd as_vector(const std::vector<double> &v) {
   return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
}

double
distance_at(const Manifest &m, const RunRecord &run, int qi, int step, const Eigen::VectorXd &p) {
   const auto           &spec = m.quantities[qi].spec;
   const Eigen::VectorXd x = run.quantities[qi].row(step).transpose();
   return segue::distance(spec.geometry, x, p);
}

// Smallest max-abs deviation of the quantity from the target over the steps the check looks at:
// around / before / after the reference step (the closest approach of the near quantity to its
// point, or its first / last arrival within the radius), or `within`: from that arrival while the
// near quantity stays within the radius. NaN when it never arrives.
double grasp_window(const Manifest &m, const RunRecord &run, int qi, const CheckEntry &check) {
   const int             near = quantity_index(m, check.near_quantity);
   const Eigen::VectorXd p = as_vector(check.near_point);
   const int             steps = run.steps();
   std::vector<double>   d(static_cast<std::size_t>(steps));
   for (int t = 0; t < steps; ++t)
      d[std::size_t(t)] = distance_at(m, run, near, t, p);
   int reference = -1;
   if (check.near_when == "closest") {
      reference = int(std::min_element(d.begin(), d.end()) - d.begin());
   } else {
      for (int t = 0; t < steps; ++t) {
         const bool arrives = d[std::size_t(t)] <= check.near_radius &&
                              (t == 0 || d[std::size_t(t - 1)] > check.near_radius);
         if (arrives) {
            reference = t;
            if (check.near_when == "first")
               break;
         }
      }
   }
   if (reference < 0 || steps == 0)
      return std::numeric_limits<double>::quiet_NaN();
   int from = reference - check.window, to = reference + check.window;
   if (check.side == "before")
      to = reference;
   else if (check.side == "after")
      from = reference;
   else if (check.side == "within") {
      from = to = reference;
      while (to + 1 < steps && d[std::size_t(to + 1)] <= check.near_radius)
         ++to;
   }
   const Eigen::VectorXd target = as_vector(check.point);
   double                best = std::numeric_limits<double>::infinity();
   for (int t = std::max(0, from); t <= std::min(steps - 1, to); ++t)
      best = std::min(
          best,
          (run.quantities[std::size_t(qi)].row(t).transpose() - target).cwiseAbs().maxCoeff());
   return best;
}

// Longest time [s] the angle between the frame's `axis` (rotated into the world) and the world
// `reference` direction stays at or above the threshold.
double tilt_duration(const RunRecord &run, int qi, const CheckEntry &check) {
   const Eigen::Vector3d axis = Eigen::Vector3d(check.axis.data()).normalized();
   const Eigen::Vector3d reference = Eigen::Vector3d(check.reference.data()).normalized();
   const double          threshold = check.threshold * std::numbers::pi / 180.0;
   int                   longest = 0, current = 0;
   for (int t = 0; t < run.steps(); ++t) {
      const auto              &row = run.quantities[std::size_t(qi)].row(t);
      const Eigen::Quaterniond q(row[0], row[1], row[2], row[3]);
      const double             c = std::clamp((q.normalized() * axis).dot(reference), -1.0, 1.0);
      current = std::acos(c) >= threshold ? current + 1 : 0;
      longest = std::max(longest, current);
   }
   return longest * run.dt;
}

// Mean over the run of |d³x/dt³|², by third differences of the per-step values.
double mean_squared_jerk(const Eigen::MatrixXd &x, double dt) {
   const long n = x.rows() - 3;
   if (n < 1)
      return std::numeric_limits<double>::quiet_NaN();
   double sum = 0.0;
   for (long t = 0; t < n; ++t)
      sum += ((x.row(t + 3) - 3.0 * x.row(t + 2) + 3.0 * x.row(t + 1) - x.row(t)) / (dt * dt * dt))
                 .squaredNorm();
   return sum / double(n);
}

// Indices of the named skills (the manifest reader checked that they exist).
std::vector<int> skill_indices(const Manifest &m, const std::vector<std::string> &names) {
   std::vector<int> k;
   for (const auto &name : names)
      k.push_back(m.skill_index(name));
   return k;
}

// Pauses inside the motion: maximal runs of steps where the speed is below `fraction` of its peak,
// after the motion started and before it ends for good. With `skills`, only the pauses during
// which the dominant one of those skills (the largest weight) changes count: a robot that stops to
// hand over from one skill to the next.
double velocity_dips(const Manifest &m, const RunRecord &run, int qi, const CheckEntry &check) {
   const Eigen::MatrixXd &x = run.quantities[std::size_t(qi)];
   const long             n = x.rows() - 1;
   if (n < 1)
      return 0.0;
   Eigen::VectorXd speed(n);
   for (long t = 0; t < n; ++t)
      speed[t] = (x.row(t + 1) - x.row(t)).norm();
   if (!(speed.maxCoeff() > 0.0))
      return 0.0;
   const double threshold = check.threshold * speed.maxCoeff();
   const auto   k = skill_indices(m, check.skills);
   // speed[t] is the motion of step t + 1 (record rows are the states after each step): its
   // weights are row t + 1.
   const auto dominant = [&](long t) {
      t = std::min<long>(t + 1, run.skill_weights.rows() - 1);
      int best = -1;
      for (int i : k)
         if (best < 0 || run.skill_weights(t, i) > run.skill_weights(t, best))
            best = i;
      return best;
   };
   int  dips = 0;
   long pause = -1; // first step of the current pause, -1: moving (or not started)
   bool started = false;
   for (long t = 0; t < n; ++t) {
      if (speed[t] < threshold) {
         if (started && pause < 0)
            pause = t;
         continue;
      }
      if (pause >= 0) // a pause that ended: the motion goes on
         dips += k.empty() || dominant(pause) != dominant(t) ? 1 : 0;
      started = true;
      pause = -1;
   }
   return dips;
}

// Largest |ŝ_k − s_k| over the hand-overs k: ŝ_k is the first phase, after the previous
// hand-over, at which skill k + 1's weight reaches skill k's. NaN when a hand-over never happens.
double transition_error(const Manifest &m, const RunRecord &run, const CheckEntry &check) {
   const auto k = skill_indices(m, check.skills);
   double     worst = 0.0;
   int        t = 0;
   for (std::size_t i = 0; i + 1 < k.size(); ++i) {
      while (t < run.steps() && run.skill_weights(t, k[i + 1]) < run.skill_weights(t, k[i]))
         ++t;
      if (t == run.steps())
         return std::numeric_limits<double>::quiet_NaN();
      worst = std::max(worst, std::abs(run.phase[t] - check.expected[i]));
      ++t; // the next hand-over comes after this one
   }
   return worst;
}

} // namespace

std::vector<CheckOutcome>
evaluate_checks(const Manifest                     &manifest,
                const RunRecord                    &run,
                const std::vector<CsvTable>        &demonstrations,
                const std::vector<Eigen::MatrixXd> &learned_weights_at_demo) {
   std::vector<CheckOutcome> outcomes;
   const int                 steps = run.steps();
   for (const auto &check : manifest.checks) {
      CheckOutcome out{check.name, 0.0, check.max, true};
      const int    qi = check.quantity.empty() ? -1 : quantity_index(manifest, check.quantity);
      const int    last = check.at_step >= 0 ? check.at_step : steps - 1;
      if (steps == 0 || last >= steps) { // the run stopped before the step the check looks at
         out.value = std::numeric_limits<double>::quiet_NaN();
      } else if (check.type == "min_distance" || check.type == "final_distance") {
         const Eigen::VectorXd p = as_vector(check.point);
         if (check.type == "final_distance") {
            out.value = distance_at(manifest, run, qi, last, p);
         } else {
            out.value = std::numeric_limits<double>::infinity();
            for (int t = 0; t < steps; ++t)
               out.value = std::min(out.value, distance_at(manifest, run, qi, t, p));
         }
         if (check.degrees)
            out.value *= 180.0 / std::numbers::pi;
      } else if (check.type == "final_within") {
         const Eigen::VectorXd target = as_vector(check.point);
         out.value = (run.quantities[qi].row(last).transpose() - target).cwiseAbs().maxCoeff();
         if (!out.bound)
            out.bound = check.tolerance;
      } else if (check.type == "grasp_window") {
         out.value = grasp_window(manifest, run, qi, check);
         out.bound = check.tolerance;
      } else if (check.type == "weight_rmse" && learned_weights_at_demo.empty()) {
         out.value = std::numeric_limits<double>::quiet_NaN(); // no learned model (manual run)
      } else if (check.type == "weight_rmse") {
         const auto &demo = demonstrations.at(std::size_t(check.demonstration));
         const auto &learned = learned_weights_at_demo.at(std::size_t(check.demonstration));
         double      sum = 0.0;
         long        count = 0;
         for (const auto &[skill, column] : check.weight_columns) {
            const int k = manifest.skill_index(skill), c = demo.column(column);
            for (long r = 0; r < demo.rows.rows(); ++r, ++count)
               sum += std::pow(learned(r, k) - demo.rows(r, c), 2);
         }
         out.value = count ? std::sqrt(sum / double(count)) : 0.0;
      } else if (check.type == "path_rmse") {
         const auto &demo = demonstrations.at(std::size_t(check.demonstration));
         const auto &columns =
             manifest.training->demonstrations[std::size_t(check.demonstration)].columns.at(
                 check.quantity);
         const long       rows = std::min<long>(demo.rows.rows(), steps);
         const auto      &spec = manifest.quantities[std::size_t(qi)].spec;
         double           sum = 0.0;
         Eigen::VectorXd  demo_value(spec.dim);
         std::vector<int> column_index;
         for (const auto &name : columns)
            column_index.push_back(demo.column(name));
         for (long r = 0; r < rows; ++r) {
            for (int i = 0; i < spec.dim; ++i)
               demo_value[i] = demo.rows(r, column_index[std::size_t(i)]);
            sum += std::pow(distance_at(manifest, run, qi, int(r), demo_value), 2);
         }
         out.value = rows ? std::sqrt(sum / double(rows)) : 0.0;
      } else if (check.type == "tilt_duration") {
         out.value = tilt_duration(run, qi, check);
      } else if (check.type == "mean_squared_jerk") {
         out.value = mean_squared_jerk(run.quantities[std::size_t(qi)], run.dt);
      } else if (check.type == "velocity_dips") {
         out.value = velocity_dips(manifest, run, qi, check);
      } else if (check.type == "transitions") {
         out.value = transition_error(manifest, run, check);
      }
      out.min_bound = check.min;
      out.pass = std::isfinite(out.value) && (!out.bound || out.value <= *out.bound) &&
                 (!out.min_bound || out.value >= *out.min_bound);
      outcomes.push_back(out);
   }
   return outcomes;
}

} // namespace segue::task
