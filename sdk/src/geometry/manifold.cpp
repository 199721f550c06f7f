#include "segue/geometry/manifold.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace segue {
namespace {

Eigen::Quaterniond as_quaternion(const Eigen::Ref<const Eigen::VectorXd> &v) noexcept {
   return Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
}

void store(const Eigen::Quaterniond &q, Eigen::Ref<Eigen::VectorXd> out) noexcept {
   out << q.w(), q.x(), q.y(), q.z();
}

// Rotation vector of a unit quaternion, shortest path (w ≥ 0).
Eigen::Vector3d rotation_vector(Eigen::Quaterniond q) noexcept {
   if (q.w() < 0.0)
      q.coeffs() = -q.coeffs();
   const double s = q.vec().norm();
   if (s < 1e-12)
      return 2.0 * q.vec(); // first-order: angle ≈ 2 s
   return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

Eigen::Quaterniond from_rotation_vector(const Eigen::Vector3d &r) noexcept {
   const double angle = r.norm();
   if (angle < 1e-12)
      return Eigen::Quaterniond(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
   return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

} // namespace

std::string_view to_string(Geometry geometry) noexcept {
   switch (geometry) {
   case Geometry::euclidean:
      return "euclidean";
   case Geometry::unit_quaternion:
      return "unit_quaternion";
   case Geometry::unit_vector:
      return "unit_vector";
   }
   return "unknown";
}

std::optional<Geometry> geometry_from_string(std::string_view name) noexcept {
   if (name == "euclidean")
      return Geometry::euclidean;
   if (name == "unit_quaternion")
      return Geometry::unit_quaternion;
   if (name == "unit_vector")
      return Geometry::unit_vector;
   return std::nullopt;
}

bool valid_dimension(Geometry geometry, int dim) noexcept {
   switch (geometry) {
   case Geometry::euclidean:
      return dim >= 1;
   case Geometry::unit_quaternion:
      return dim == 4;
   case Geometry::unit_vector:
      return dim == 2 || dim == 3;
   }
   return false;
}

int tangent_dim(Geometry geometry, int dim) noexcept {
   switch (geometry) {
   case Geometry::euclidean:
      return dim;
   case Geometry::unit_quaternion:
      return 3;
   case Geometry::unit_vector:
      return dim == 2 ? 1 : 3;
   }
   return 0;
}

void log_map(Geometry                                 geometry,
             const Eigen::Ref<const Eigen::VectorXd> &x,
             const Eigen::Ref<const Eigen::VectorXd> &y,
             Eigen::Ref<Eigen::VectorXd>              out) noexcept {
   switch (geometry) {
   case Geometry::euclidean:
      out = y - x;
      return;
   case Geometry::unit_quaternion:
      out = rotation_vector(as_quaternion(y) * as_quaternion(x).conjugate());
      return;
   case Geometry::unit_vector:
      if (x.size() == 2) {
         out[0] = std::atan2(x[0] * y[1] - x[1] * y[0], x[0] * y[0] + x[1] * y[1]);
      } else {
         const Eigen::Vector3d a = x.head<3>().normalized(), b = y.head<3>().normalized();
         const Eigen::Vector3d axis = a.cross(b);
         const double          s = axis.norm();
         const double          angle = std::atan2(s, a.dot(b));
         if (s < 1e-12) {
            // Parallel (no rotation) or antiparallel (any axis ⊥ a; pick a deterministic one).
            if (angle < 1.0) {
               out.setZero();
            } else {
               Eigen::Vector3d perp = a.unitOrthogonal();
               out = angle * perp;
            }
         } else {
            out = (angle / s) * axis;
         }
      }
      return;
   }
}

void exp_map(Geometry                                 geometry,
             const Eigen::Ref<const Eigen::VectorXd> &x,
             const Eigen::Ref<const Eigen::VectorXd> &v,
             Eigen::Ref<Eigen::VectorXd>              out) noexcept {
   switch (geometry) {
   case Geometry::euclidean:
      out = x + v;
      return;
   case Geometry::unit_quaternion:
      store((from_rotation_vector(v.head<3>()) * as_quaternion(x)).normalized(), out);
      return;
   case Geometry::unit_vector:
      if (x.size() == 2) {
         const double c = std::cos(v[0]), s = std::sin(v[0]);
         out[0] = c * x[0] - s * x[1];
         out[1] = s * x[0] + c * x[1];
         out.normalize();
      } else {
         // Only the part of v perpendicular to x rotates x.
         const Eigen::Vector3d a = x.head<3>().normalized();
         const Eigen::Vector3d r = v.head<3>() - a.dot(v.head<3>()) * a;
         out = (from_rotation_vector(r) * a).normalized();
      }
      return;
   }
}

double distance(Geometry                                 geometry,
                const Eigen::Ref<const Eigen::VectorXd> &x,
                const Eigen::Ref<const Eigen::VectorXd> &y) noexcept {
   if (geometry == Geometry::euclidean)
      return (y - x).norm();
   Eigen::Vector3d             t; // the unit geometries' tangents have at most 3 coordinates
   Eigen::Map<Eigen::VectorXd> view(t.data(), tangent_dim(geometry, int(x.size())));
   log_map(geometry, x, y, view);
   return view.norm();
}

} // namespace segue
