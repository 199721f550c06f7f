// Demonstration helpers the bundled plugins share (demonstrations.hpp).
#include "demonstrations.hpp"

#include <algorithm>
#include <cmath>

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

} // namespace segue::plugin_support
