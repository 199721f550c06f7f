#include "segue/task/checks.hpp"

#include "segue/geometry/manifold.hpp"
#include "segue/task/errors.hpp"

#include <fmt/format.h>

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
         const int             near = quantity_index(manifest, check.near_quantity);
         const Eigen::VectorXd p = as_vector(check.near_point);
         int                   closest = 0;
         double                best = std::numeric_limits<double>::infinity();
         for (int t = 0; t < steps; ++t) {
            const double d = distance_at(manifest, run, near, t, p);
            if (d < best)
               best = d, closest = t;
         }
         const Eigen::VectorXd target = as_vector(check.point);
         out.value = std::numeric_limits<double>::infinity();
         for (int t = std::max(0, closest - check.window);
              t <= std::min(steps - 1, closest + check.window); ++t)
            out.value = std::min(
                out.value, (run.quantities[qi].row(t).transpose() - target).cwiseAbs().maxCoeff());
         out.bound = check.tolerance;
      } else if (check.type == "weight_rmse") {
         const auto &demo = demonstrations.at(std::size_t(check.demonstration));
         const auto &learned = learned_weights_at_demo.at(std::size_t(check.demonstration));
         double      sum = 0.0;
         long        count = 0;
         for (const auto &[skill, column] : check.weight_columns) {
            int k = 0;
            while (manifest.skills[std::size_t(k)].name != skill)
               ++k;
            const int c = demo.column(column);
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
      }
      out.pass = std::isfinite(out.value) && (!out.bound || out.value <= *out.bound);
      outcomes.push_back(out);
   }
   return outcomes;
}

} // namespace segue::task
