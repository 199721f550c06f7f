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
   return {0.0, 0.0, 0.0};
}

inline std::size_t shape_dim(const std::string &name) {
   for (const auto &s : shapes_3d())
      if (s == name)
         return 3;
   return 2;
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
