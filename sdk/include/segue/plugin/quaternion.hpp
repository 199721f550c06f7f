// Unit-quaternion helpers for plugin authors: header-only, allocation-free, scalar-first (w, x, y,
// z) as the ABI stores them. Rotation vectors are world-frame, on the shortest path (|r| ≤ π).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace segue::quaternion {

using Quaternion = std::array<double, 4>;
using Rotation = std::array<double, 3>;

inline Quaternion multiply(const Quaternion &a, const Quaternion &b) noexcept {
   return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
           a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
           a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
           a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

inline Quaternion conjugate(const Quaternion &q) noexcept {
   return {q[0], -q[1], -q[2], -q[3]};
}

inline double dot(const Quaternion &a, const Quaternion &b) noexcept {
   return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

// Normalised; the identity if (near) zero.
inline Quaternion normalized(const Quaternion &q) noexcept {
   const double n = std::sqrt(dot(q, q));
   if (!(n > 1e-12))
      return {1.0, 0.0, 0.0, 0.0};
   return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

// Rotation vector of q (2 log q), shortest path.
inline Rotation rotation_log(Quaternion q) noexcept {
   if (q[0] < 0.0)
      for (double &v : q)
         v = -v;
   const double n = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
   if (n < 1e-15)
      return {2.0 * q[1], 2.0 * q[2], 2.0 * q[3]}; // first order
   const double k = 2.0 * std::atan2(n, q[0]) / n;
   return {k * q[1], k * q[2], k * q[3]};
}

// exp of a rotation vector r (not renormalised below 1e-15: first order).
inline Quaternion rotation_exp(const Rotation &r) noexcept {
   const double a = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
   if (a < 1e-15)
      return {1.0, 0.5 * r[0], 0.5 * r[1], 0.5 * r[2]};
   const double k = std::sin(0.5 * a) / a;
   return {std::cos(0.5 * a), k * r[0], k * r[1], k * r[2]};
}

// Shortest-path SLERP from a to b.
inline Quaternion slerp(const Quaternion &a, Quaternion b, double t) noexcept {
   double c = dot(a, b);
   if (c < 0.0) {
      c = -c;
      for (double &v : b)
         v = -v;
   }
   if (c > 1.0 - 1e-12) {
      Quaternion q;
      for (int i = 0; i < 4; ++i)
         q[std::size_t(i)] = a[std::size_t(i)] + t * (b[std::size_t(i)] - a[std::size_t(i)]);
      return normalized(q);
   }
   const double theta = std::acos(std::min(1.0, c));
   const double s = std::sin(theta);
   const double wa = std::sin((1.0 - t) * theta) / s, wb = std::sin(t * theta) / s;
   return {wa * a[0] + wb * b[0], wa * a[1] + wb * b[1], wa * a[2] + wb * b[2],
           wa * a[3] + wb * b[3]};
}

} // namespace segue::quaternion
