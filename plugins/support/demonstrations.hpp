// Demonstration helpers the bundled plugins share: the unit-quaternion check of every sample and
// linear resampling on a grid uniform in time.
#pragma once

#include <segue/plugin/fit.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace segue::plugin_support {

// Throws segue::DemonstrationError naming the demo, the sample and `field` for the first sample
// of `demo` whose norm is not 1 to 1e-3.
void check_unit_quaternions(const segue::Demonstration &demo, const std::string &field);

// The first `dim` columns of every sample of `demo`, row-major.
std::vector<double> rows_of(const segue::Demonstration &demo, std::size_t dim);

// `rows` (row-major, `dim` per sample of `demo`) linearly interpolated at n >= 2 times uniform
// over the demonstration's time span, row-major n x dim. `align_pairs` (quaternions, dim 4): the
// later of the two interpolated rows is sign-aligned with the earlier one first.
std::vector<double> resample_uniform(const segue::Demonstration &demo,
                                     std::span<const double>     rows,
                                     std::size_t                 dim,
                                     std::size_t                 n,
                                     bool                        align_pairs);

// The one-attractor check of a DS fit: `ends[n]` is demos[n]'s last sample (first `dim` values,
// in any common frame; orientation: its rotation vector about a common goal, in rad). Returns ""
// when every two ends are within tolerance * size (size: the workspace diagonal), else the
// problem naming the two demonstrations farthest apart and their distance, e.g.
// "demos[0] and demos[3] end 0.256 apart (42 % of the workspace diagonal 0.61, more than
// goal_tolerance 10 %): they do not share one goal".
std::string goal_spread_problem(const std::vector<std::array<double, 3>> &ends,
                                std::size_t                               dim,
                                double                                    size,
                                double                                    tolerance,
                                bool                                      quaternion,
                                std::span<const segue::Demonstration>     demos);

// The fit quality of a trajectory skill (vmp, dmp), recorded in the model's "fit_quality"
// (docs/abi.md section 9): `point(n, phase, out)` writes the skill's output for demos[n]
// (reproduced with that demo's own start and goal) at `phase`; the demo's sample at normalised
// time u is compared with the output at phase u * phase_scale (timed) and with the nearest of
// 2001 outputs over phases [0, 1] (spatial). Distances: Euclidean on the first `dim` values, or
// the rotation angle (quaternions); / the workspace diagonal (quaternions: the largest angle
// between a demo's start and goal).
nlohmann::json trajectory_quality(std::span<const segue::Demonstration> demos,
                                  std::size_t                           dim,
                                  bool                                  quaternion,
                                  double                                phase_scale,
                                  const std::function<void(std::size_t, double, double *)> &point);

} // namespace segue::plugin_support
