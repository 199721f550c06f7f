// The geometries a control quantity can have, and the maps between points and tangent vectors that
// turn a skill's target point into a tangent error (docs/method.md §1) and integrate a tangent step
// back.
//
//   euclidean        R^n, tangent R^n, Log_x(y) = y − x
//   unit_quaternion  S^3 (w, x, y, z scalar first), tangent R^3: world-frame rotation vector,
//                    Log_x(y) = 2 log(y ⊗ x̄) on the shortest path (sign of y ⊗ x̄ chosen with w ≥ 0)
//   unit_vector      S^1 ⊂ R^2: tangent R^1, the signed angle from x to y;
//                    S^2 ⊂ R^3: tangent R^3, the rotation vector (x × y)/|x × y| · angle (⊥ x)
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string_view>

namespace segue {

enum class Geometry { euclidean = 1, unit_quaternion = 2, unit_vector = 3 };

std::string_view        to_string(Geometry geometry) noexcept;
std::optional<Geometry> geometry_from_string(std::string_view name) noexcept;

// Whether `dim` is an ambient dimension this geometry supports (quaternion: 4; unit vector: 2 or
// 3).
bool valid_dimension(Geometry geometry, int dim) noexcept;
// Size of the tangent coordinates used in W's blocks and in the QP.
int tangent_dim(Geometry geometry, int dim) noexcept;

// out = Log_x(y), the tangent vector at x pointing to y. Sizes: x, y ambient; out tangent.
// [realtime]
void log_map(Geometry                                 geometry,
             const Eigen::Ref<const Eigen::VectorXd> &x,
             const Eigen::Ref<const Eigen::VectorXd> &y,
             Eigen::Ref<Eigen::VectorXd>              out) noexcept;

// out = Exp_x(v): the point reached from x along tangent v; renormalised for the unit geometries.
// [realtime]
void exp_map(Geometry                                 geometry,
             const Eigen::Ref<const Eigen::VectorXd> &x,
             const Eigen::Ref<const Eigen::VectorXd> &v,
             Eigen::Ref<Eigen::VectorXd>              out) noexcept;

// Geodesic distance |Log_x(y)| (radians for the unit geometries). [realtime]
double distance(Geometry                                 geometry,
                const Eigen::Ref<const Eigen::VectorXd> &x,
                const Eigen::Ref<const Eigen::VectorXd> &y) noexcept;

} // namespace segue
