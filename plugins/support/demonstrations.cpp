// Demonstration helpers the bundled plugins share (demonstrations.hpp).
#include "demonstrations.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace segue::plugin_support {

void check_unit_quaternions(const segue::Demonstration &demo, const std::string &field) {
   for (std::size_t i = 0; i < demo.size(); ++i) {
      const auto   q = demo.sample(i);
      const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (std::abs(n - 1.0) > 1e-3)
         throw segue::DemonstrationError::at(demo.index, i, field,
                                             "not a unit quaternion (norm " + std::to_string(n) +
                                                 ", expected 1 +- 1e-3)");
   }
}

std::vector<double> rows_of(const segue::Demonstration &demo, std::size_t dim) {
   std::vector<double> rows(demo.size() * dim);
   for (std::size_t i = 0; i < demo.size(); ++i)
      for (std::size_t d = 0; d < dim; ++d)
         rows[i * dim + d] = demo.sample(i)[d];
   return rows;
}

std::vector<double> resample_uniform(const segue::Demonstration &demo,
                                     std::span<const double>     rows,
                                     std::size_t                 dim,
                                     std::size_t                 n,
                                     bool                        align_pairs) {
   std::vector<double> out(n * dim);
   const double        t0 = demo.time.front(), T = demo.duration();
   std::size_t         seg = 0;
   for (std::size_t j = 0; j < n; ++j) {
      const double t = t0 + T * double(j) / double(n - 1);
      while (seg + 2 < demo.size() && demo.time[seg + 1] < t)
         ++seg;
      const double a =
          std::clamp((t - demo.time[seg]) / (demo.time[seg + 1] - demo.time[seg]), 0.0, 1.0);
      const double *p = &rows[seg * dim], *q = &rows[(seg + 1) * dim];
      const double  sign =
          align_pairs && p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3] < 0.0 ? -1.0 : 1.0;
      for (std::size_t d = 0; d < dim; ++d)
         out[j * dim + d] = (1.0 - a) * p[d] + a * sign * q[d];
   }
   return out;
}

std::string goal_spread_problem(const std::vector<std::array<double, 3>> &ends,
                                std::size_t                               dim,
                                double                                    size,
                                double                                    tolerance,
                                bool                                      quaternion,
                                std::span<const segue::Demonstration>     demos) {
   std::size_t a = 0, b = 0;
   double      spread = 0.0;
   for (std::size_t i = 0; i < ends.size(); ++i)
      for (std::size_t j = i + 1; j < ends.size(); ++j) {
         double s = 0.0;
         for (std::size_t c = 0; c < dim; ++c)
            s += (ends[i][c] - ends[j][c]) * (ends[i][c] - ends[j][c]);
         if (std::sqrt(s) > spread) {
            spread = std::sqrt(s);
            a = i;
            b = j;
         }
      }
   if (!(spread > tolerance * size))
      return "";
   const auto number = [](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", v);
      return std::string(text);
   };
   const std::string unit = quaternion ? " rad" : "";
   return "demos[" + std::to_string(demos[a].index) + "] and demos[" +
          std::to_string(demos[b].index) + "] end " + number(spread) + unit + " apart (" +
          number(100.0 * spread / size) + " % of the workspace diagonal " + number(size) + unit +
          ", more than goal_tolerance " + number(100.0 * tolerance) +
          " %): they do not share one goal";
}

nlohmann::json trajectory_quality(std::span<const segue::Demonstration> demos,
                                  std::size_t                           dim,
                                  bool                                  quaternion,
                                  double                                phase_scale,
                                  const std::function<void(std::size_t, double, double *)> &point) {
   const auto distance = [&](const double *a, const double *b) {
      if (quaternion) { // angle of a (x) b^-1 by atan2
         const double w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
         const double x = -a[0] * b[1] + a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
         const double y = -a[0] * b[2] + a[1] * b[3] + a[2] * b[0] - a[3] * b[1];
         const double z = -a[0] * b[3] - a[1] * b[2] + a[2] * b[1] + a[3] * b[0];
         return 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
      }
      double s = 0.0;
      for (std::size_t c = 0; c < dim; ++c)
         s += (a[c] - b[c]) * (a[c] - b[c]);
      return std::sqrt(s);
   };
   double size = 0.0;
   if (quaternion) {
      for (const auto &demo : demos)
         size =
             std::max(size, distance(demo.sample(0).data(), demo.sample(demo.size() - 1).data()));
   } else {
      std::vector<double> lo(dim, 1e300), hi(dim, -1e300);
      for (const auto &demo : demos)
         for (std::size_t i = 0; i < demo.size(); ++i)
            for (std::size_t c = 0; c < dim; ++c) {
               lo[c] = std::min(lo[c], demo.sample(i)[c]);
               hi[c] = std::max(hi[c], demo.sample(i)[c]);
            }
      for (std::size_t c = 0; c < dim; ++c)
         size += (hi[c] - lo[c]) * (hi[c] - lo[c]);
      size = std::sqrt(size);
   }
   size = std::max(size, 1e-12);
   const std::size_t   width = quaternion ? 4 : dim, steps = 2000;
   std::vector<double> path((steps + 1) * width), at(width);
   double              spatial = 0.0, timed = 0.0, worst = 0.0;
   std::size_t         count = 0, worst_demo = 0;
   for (std::size_t n = 0; n < demos.size(); ++n) {
      const auto &demo = demos[n];
      for (std::size_t j = 0; j <= steps; ++j)
         point(n, double(j) / double(steps), &path[j * width]);
      double sum = 0.0;
      for (std::size_t i = 0; i < demo.size(); ++i) {
         const double *x = demo.sample(i).data();
         double        best = 1e300;
         for (std::size_t j = 0; j <= steps; ++j)
            best = std::min(best, distance(x, &path[j * width]));
         sum += best;
         const double u = (demo.time[i] - demo.time.front()) / demo.duration();
         point(n, std::min(1.0, u * phase_scale), at.data());
         timed += distance(x, at.data());
      }
      spatial += sum;
      count += demo.size();
      if (sum / double(demo.size()) / size > worst) {
         worst = sum / double(demo.size()) / size;
         worst_demo = demo.index;
      }
   }
   return {
       {"reproduction_percent", 100.0 * spatial / double(count) / size},
       {"timed_percent", 100.0 * timed / double(count) / size},
       {"worst_demo", worst_demo},
       {"worst_demo_reproduction_percent", 100.0 * worst},
       {"measure", std::string("each demo reproduced with its own start and goal: mean distance "
                               "of its samples to the reproduced path (spatial) and to the point "
                               "at the sample's normalised time (timed), % of the ") +
                       (quaternion ? "largest start-goal angle" : "workspace diagonal")}};
}

} // namespace segue::plugin_support
