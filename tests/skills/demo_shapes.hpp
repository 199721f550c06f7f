// Synthetic demonstration families for the skill library's tests and benchmarks (LASA-like
// shapes drawn from formulas; no third-party data). Every shape ends at the origin; a family is
// several demonstrations with shifted starts, time variation (duration and a monotone time
// warp) and Gaussian noise, all from a seeded generator.
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace segue::skills_test {

struct Demo {
   std::vector<double> time;
   std::vector<double> values; // row-major, `dim` per sample
   std::size_t         dim = 0;
   double              at(std::size_t i, std::size_t d) const { return values[i * dim + d]; }
   std::size_t         size() const { return time.size(); }
};

struct FamilyOptions {
   std::size_t demos = 4;
   std::size_t samples = 200;
   double      duration = 2.0;      // nominal seconds
   double      noise = 0.002;       // std of position noise, relative to the shape's size
   double      start_jitter = 0.05; // relative start offsets
   unsigned    seed = 1;
};

inline const std::vector<std::string> &shapes_2d() {
   static const std::vector<std::string> s{"angle", "sshape", "cshape", "worm", "spiral"};
   return s;
}
inline const std::vector<std::string> &shapes_3d() {
   static const std::vector<std::string> s{"helix", "arc3d", "sshape3d"};
   return s;
}
// Shapes that move away from the attractor before approaching it (issue 19): a hook, a loop
// around the attractor, an S-bend that overshoots it, a spiral in around a centre beside it (2-D)
// and a 3-D spiral in (rising and falling along z). None crosses itself (a first-order DS cannot
// follow a path that does). Their parameters were fixed by the share of velocities that increase
// the best-fit quadratic Lyapunov function (quadratic_lyapunov_increase(), >= 30 % each) before any
// skill was fitted on them.
inline const std::vector<std::string> &shapes_nonmonotone() {
   static const std::vector<std::string> s{"hook", "loop", "overshoot", "spiral_in", "spiral3d"};
   return s;
}

inline double min_jerk(double a) {
   return a * a * a * (10.0 - 15.0 * a + 6.0 * a * a);
}

// The nominal path at u in [0, 1] (u = 1 at the origin), size about 1.
inline std::array<double, 3> shape_point(const std::string &name, double u) {
   constexpr double pi = 3.14159265358979323846;
   const double     v = 1.0 - u; // 1 at the start, 0 at the end
   if (name == "angle")          // two legs with a rounded corner
      return {-v, 0.6 * std::sin(pi * v) * (v < 0.5 ? 2.0 * v : 1.0) * 0.8, 0.0};
   if (name == "sshape")
      return {0.5 * std::sin(2.0 * pi * v), -v, 0.0};
   if (name == "cshape")
      return {0.5 * std::cos(pi * v) - 0.5, 0.5 * std::sin(pi * v), 0.0};
   if (name == "worm")
      return {-v, 0.15 * std::sin(3.0 * pi * v), 0.0};
   if (name == "spiral")
      return {0.8 * v * std::cos(1.5 * pi * v), 0.8 * v * std::sin(1.5 * pi * v), 0.0};
   if (name == "helix")
      return {0.4 * std::sin(2.0 * pi * v), 0.4 * (1.0 - std::cos(2.0 * pi * v)), 0.8 * v};
   if (name == "arc3d")
      return {0.6 * std::sin(pi * v), 0.6 * (1.0 - std::cos(pi * v)) - 0.2 * v, 0.4 * v};
   if (name == "sshape3d")
      return {0.4 * std::sin(2.0 * pi * v), -0.7 * v, 0.3 * std::sin(pi * v)};
   // The non-monotone shapes. Hook and loop: polar about the attractor, the angle monotone over
   // less than a turn; spirals: polar about a centre beside it, the radius shrinking; overshoot:
   // x runs past 0 to ~1.5 and back while y is above on the way out and below on the way back.
   // So none crosses itself.
   if (name == "hook" || name == "loop") { // out first, then around and in
      const bool   hook = name == "hook";
      const double r = v * (hook ? 0.3 + 2.2 * u : 0.25 + 2.6 * u);
      const double phi = hook ? pi - 1.1 * pi * u : 0.5 * pi - 1.7 * pi * u;
      return {r * std::cos(phi), r * std::sin(phi), 0.0};
   }
   if (name == "overshoot") { // an S-bend that runs past the attractor and comes back
      const double x = v * (6.5 * u - 0.1);
      return {x, v * (0.2 * v + 1.6 * std::sin(2.0 * pi * u)), 0.0};
   }
   if (name == "spiral_in" || name == "spiral3d") { // 2 turns around c = (0.45, 0), into the origin
      const double rho = 0.65 - 0.2 * u, phi = pi * (1.0 + 4.0 * (1.0 - u));
      return {0.45 + rho * std::cos(phi), rho * std::sin(phi),
              name == "spiral3d" ? 0.4 * v * std::sin(3.0 * pi * u) : 0.0};
   }
   return {0.0, 0.0, 0.0};
}

inline std::size_t shape_dim(const std::string &name) {
   for (const auto &s : shapes_3d())
      if (s == name)
         return 3;
   return name == "spiral3d" ? 3 : 2;
}

// A family of demonstrations of `name` (positions, dim 2 or 3).
inline std::vector<Demo> make_family(const std::string &name, const FamilyOptions &o) {
   std::mt19937                     rng(o.seed * 7919u + unsigned(name.size()) * 31u + name[0]);
   std::normal_distribution<double> normal(0.0, 1.0);
   std::uniform_real_distribution<double> uniform(-1.0, 1.0);
   const std::size_t                      dim = shape_dim(name);
   std::vector<Demo>                      demos;
   for (std::size_t n = 0; n < o.demos; ++n) {
      Demo d;
      d.dim = dim;
      const double          T = o.duration * (1.0 + 0.2 * uniform(rng)); // duration variation
      const double          warp = 0.25 * uniform(rng);                  // monotone: |warp| < 1/pi
      std::array<double, 3> offset{};
      for (std::size_t k = 0; k < dim; ++k)
         offset[k] = o.start_jitter * normal(rng);
      for (std::size_t i = 0; i < o.samples; ++i) {
         const double tau = double(i) / double(o.samples - 1);
         const double tw = tau + warp * std::sin(3.14159265358979323846 * tau) / 3.2;
         const double u = min_jerk(tw);
         const auto   p = shape_point(name, u);
         d.time.push_back(T * tau);
         for (std::size_t k = 0; k < dim; ++k) {
            const double fade = 1.0 - min_jerk(u); // start offsets fade out toward the goal
            const double noise = i + 1 == o.samples ? 0.0 : o.noise * normal(rng);
            d.values.push_back(p[k] + offset[k] * fade + noise);
         }
      }
      demos.push_back(std::move(d));
   }
   return demos;
}

// Unit quaternion q = Exp(xi) (x) q_goal along a 3-D shape scaled to at most ~1.2 rad.
inline std::array<double, 4> quaternion_exp_times(const std::array<double, 3> &xi,
                                                  const std::array<double, 4> &g) {
   const double          a = std::sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
   std::array<double, 4> e{1.0, 0.0, 0.0, 0.0};
   if (a > 1e-15) {
      const double s = std::sin(0.5 * a) / a;
      e = {std::cos(0.5 * a), xi[0] * s, xi[1] * s, xi[2] * s};
   }
   return {e[0] * g[0] - e[1] * g[1] - e[2] * g[2] - e[3] * g[3],
           e[0] * g[1] + e[1] * g[0] + e[2] * g[3] - e[3] * g[2],
           e[0] * g[2] - e[1] * g[3] + e[2] * g[0] + e[3] * g[1],
           e[0] * g[3] + e[1] * g[2] - e[2] * g[1] + e[3] * g[0]};
}

inline std::vector<Demo> make_quaternion_family(const std::string           &name,
                                                const FamilyOptions         &o,
                                                const std::array<double, 4> &goal) {
   std::vector<Demo> positions = make_family(name, o);
   std::vector<Demo> out;
   for (const auto &p : positions) {
      Demo d;
      d.dim = 4;
      d.time = p.time;
      for (std::size_t i = 0; i < p.size(); ++i) {
         std::array<double, 3> xi{};
         for (std::size_t k = 0; k < p.dim; ++k)
            xi[k] = 1.2 * p.at(i, k);
         const auto q = quaternion_exp_times(xi, goal);
         d.values.insert(d.values.end(), q.begin(), q.end());
      }
      out.push_back(std::move(d));
   }
   return out;
}

} // namespace segue::skills_test

namespace segue::skills_test {

// The share of demonstrated velocities that increase the best-fit quadratic Lyapunov function
// V = (x - x*)^T P (x - x*): the smallest share of samples with (x - x*)^T P xdot > 0 over SPD P
// (2-D: a grid over P's eigenvector angle and eigenvalue ratio; 3-D: a seeded random search over
// Cholesky factors, then a shrinking local search). x* = the mean last sample, xdot = central
// differences; samples slower than 10 % of the demo's top speed are left out (near rest the
// noise decides the sign). A single quadratic Lyapunov function allows none of these samples.
struct LyapunovIncrease {
   double      share = 0.0;          // best P
   double      share_identity = 0.0; // P = I (distance to the attractor grows)
   std::size_t samples = 0;
};

inline LyapunovIncrease quadratic_lyapunov_increase(const std::vector<Demo> &demos) {
   const std::size_t   dim = demos[0].dim;
   std::vector<double> end(dim, 0.0), xs, vs;
   for (const auto &d : demos)
      for (std::size_t k = 0; k < dim; ++k)
         end[k] += d.at(d.size() - 1, k) / double(demos.size());
   for (const auto &d : demos) {
      std::vector<double> speed(d.size(), 0.0), v(d.size() * dim);
      double              top = 0.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
         const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == d.size() ? i : i + 1;
         for (std::size_t k = 0; k < dim; ++k) {
            v[i * dim + k] = (d.at(b, k) - d.at(a, k)) / (d.time[b] - d.time[a]);
            speed[i] += v[i * dim + k] * v[i * dim + k];
         }
         top = std::max(top, speed[i] = std::sqrt(speed[i]));
      }
      for (std::size_t i = 0; i < d.size(); ++i)
         if (speed[i] >= 0.1 * top)
            for (std::size_t k = 0; k < dim; ++k) {
               xs.push_back(d.at(i, k) - end[k]);
               vs.push_back(v[i * dim + k]);
            }
   }
   const std::size_t n = xs.size() / dim;
   // share of increasing samples for P = L L^T (L lower triangular, row-major 3 x 3)
   const auto share = [&](const std::array<double, 9> &L) {
      std::size_t up = 0;
      for (std::size_t i = 0; i < n; ++i) {
         double lx[3] = {0, 0, 0}, lv[3] = {0, 0, 0};
         for (std::size_t r = 0; r < dim; ++r)
            for (std::size_t c = 0; c <= r; ++c) {
               lx[r] += L[r * 3 + c] * xs[i * dim + c];
               lv[r] += L[r * 3 + c] * vs[i * dim + c];
            }
         double s = 0.0; // x^T L^T L v (= x^T P v with P = L^T L, any SPD P)
         for (std::size_t r = 0; r < dim; ++r)
            s += lx[r] * lv[r];
         up += s > 0.0 ? 1 : 0;
      }
      return double(up) / double(std::max<std::size_t>(n, 1));
   };
   LyapunovIncrease out;
   out.samples = n;
   out.share_identity = share({1, 0, 0, 0, 1, 0, 0, 0, 1});
   out.share = out.share_identity;
   if (dim == 2) {
      constexpr double pi = 3.14159265358979323846;
      for (int a = 0; a < 180; ++a) // P = M^T M, M = diag(1, l) R(theta)^T (P up to scale)
         for (int b = -60; b <= 60; ++b) {
            const double th = pi * a / 180.0, l = std::exp(0.1 * b);
            const double c = std::cos(th), s = std::sin(th);
            std::size_t  up = 0;
            for (std::size_t i = 0; i < n; ++i) {
               const double x0 = c * xs[2 * i] + s * xs[2 * i + 1],
                            x1 = l * (-s * xs[2 * i] + c * xs[2 * i + 1]);
               const double v0 = c * vs[2 * i] + s * vs[2 * i + 1],
                            v1 = l * (-s * vs[2 * i] + c * vs[2 * i + 1]);
               up += x0 * v0 + x1 * v1 > 0.0 ? 1 : 0;
            }
            out.share = std::min(out.share, double(up) / double(std::max<std::size_t>(n, 1)));
         }
      return out;
   }
   std::mt19937                           rng(12345);
   std::uniform_real_distribution<double> u(-1.0, 1.0);
   std::array<double, 9>                  best{1, 0, 0, 0, 1, 0, 0, 0, 1};
   const auto random_factor = [&](const std::array<double, 9> &base, double scale) {
      std::array<double, 9> L = base;
      for (std::size_t r = 0; r < 3; ++r)
         for (std::size_t c = 0; c <= r; ++c)
            L[r * 3 + c] = r == c ? base[r * 3 + c] * std::exp(2.0 * scale * u(rng))
                                  : base[r * 3 + c] + 2.0 * scale * u(rng);
      return L;
   };
   for (int i = 0; i < 6000; ++i) {
      const auto   L = random_factor({1, 0, 0, 0, 1, 0, 0, 0, 1}, 1.5);
      const double s = share(L);
      if (s < out.share) {
         out.share = s;
         best = L;
      }
   }
   for (double scale = 0.5; scale > 0.01; scale *= 0.7)
      for (int i = 0; i < 300; ++i) {
         const auto   L = random_factor(best, scale);
         const double s = share(L);
         if (s <= out.share) {
            out.share = s;
            best = L;
         }
      }
   return out;
}

} // namespace segue::skills_test
