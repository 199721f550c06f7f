// segue.ds_diffeo's learning unit (plugins/ds_diffeo/diffeo.*), linked directly: the fitted
// bumps are invertible (Phi^-1(Phi(x)) = x to 1e-9), the Jacobian is the derivative and has a
// positive determinant, the fit straightens a hook, the speed profile is positive.
#include "demo_shapes.hpp"
#include "ds_diffeo/diffeo.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace segue::ds_diffeo;
using segue::skills_test::FamilyOptions;
using segue::skills_test::make_family;

namespace {
struct Fit {
   Diffeo                          diffeo;
   std::vector<Point>              sources, targets;
   std::vector<std::vector<Point>> paths;
};
Fit fit_shape(const std::string &shape, std::size_t bumps) {
   Fit        f;
   const auto demos = make_family(shape, FamilyOptions{});
   const auto dim = demos[0].dim;
   for (const auto &d : demos) {
      std::vector<Point> p(d.size());
      for (std::size_t i = 0; i < d.size(); ++i)
         for (std::size_t k = 0; k < dim; ++k)
            p[i][k] = d.at(i, k);
      f.paths.push_back(p);
   }
   const Latent latent = choose_latent(dim, f.paths, 1.0);
   for (const auto &p : f.paths) {
      const auto t = latent_targets(dim, p, latent);
      f.sources.insert(f.sources.end(), p.begin(), p.end());
      f.targets.insert(f.targets.end(), t.begin(), t.end());
   }
   FitOptions o;
   o.max_bumps = bumps;
   o.size = 1.5;
   f.diffeo = fit_diffeo(dim, f.sources, f.targets, o);
   return f;
}
double rms(const Diffeo &phi, const Fit &f) {
   double s = 0.0;
   for (std::size_t i = 0; i < f.sources.size(); ++i) {
      const Point y = phi.apply(f.sources[i]);
      for (std::size_t c = 0; c < phi.dim; ++c)
         s += (y[c] - f.targets[i][c]) * (y[c] - f.targets[i][c]);
   }
   return std::sqrt(s / double(f.sources.size()));
}
} // namespace

TEST_CASE("diffeo: fitted bumps are invertible, the inverse holds to 1e-9", "[ds_diffeo]") {
   for (const char *shape : {"hook", "spiral3d"}) {
      INFO(shape);
      const Fit f = fit_shape(shape, 150);
      REQUIRE(f.diffeo.bumps.size() > 10);
      for (const Bump &b : f.diffeo.bumps)
         CHECK(bump_stiffness(b) <= bump_fraction + 1e-12);
      const std::size_t dim = f.diffeo.dim;
      const int         per_axis = dim == 2 ? 41 : 13;
      double            worst = 0.0, smallest_det = 1e300;
      for (int i = 0; i < per_axis * per_axis * (dim == 3 ? per_axis : 1); ++i) {
         Point x{};
         int   rest = i;
         for (std::size_t k = 0; k < dim; ++k) {
            x[k] = -1.5 + 3.0 * double(rest % per_axis) / (per_axis - 1);
            rest /= per_axis;
         }
         std::array<double, 9> J{};
         const Point           y = f.diffeo.apply(x, J);
         const Point           back = f.diffeo.invert(y);
         for (std::size_t k = 0; k < dim; ++k)
            worst = std::max(worst, std::abs(back[k] - x[k]));
         const double det = dim == 2 ? J[0] * J[4] - J[1] * J[3]
                                     : J[0] * (J[4] * J[8] - J[5] * J[7]) -
                                           J[1] * (J[3] * J[8] - J[5] * J[6]) +
                                           J[2] * (J[3] * J[7] - J[4] * J[6]);
         smallest_det = std::min(smallest_det, det);
      }
      CHECK(worst <= 1e-9);
      CHECK(smallest_det > 0.0);
   }
}

TEST_CASE("diffeo: the Jacobian is the derivative of Phi", "[ds_diffeo]") {
   const Fit             f = fit_shape("loop", 100);
   const Point           x{0.2, 0.3, 0.0};
   std::array<double, 9> J{};
   (void)f.diffeo.apply(x, J);
   for (std::size_t c = 0; c < 2; ++c) {
      Point a = x, b = x;
      a[c] -= 1e-6;
      b[c] += 1e-6;
      const Point ya = f.diffeo.apply(a), yb = f.diffeo.apply(b);
      for (std::size_t r = 0; r < 2; ++r)
         CHECK(std::abs((yb[r] - ya[r]) / 2e-6 - J[r * 3 + c]) < 1e-6);
   }
}

TEST_CASE("diffeo: the fit straightens a hook onto its latent lines", "[ds_diffeo]") {
   const Fit f = fit_shape("hook", 200);
   Diffeo    identity;
   identity.dim = 2;
   const double before = rms(identity, f), after = rms(f.diffeo, f);
   INFO("rms before " << before << " after " << after);
   CHECK(after < 0.1 * before);
}

TEST_CASE("diffeo: a bump too stiff to invert is reported as such", "[ds_diffeo]") {
   Bump b;
   b.radius = 0.5;
   b.vector = {0.5 / bump_slope * 0.99, 0.0, 0.0};
   CHECK(bump_stiffness(b) < 1.0);
   b.vector[0] = 0.5 / bump_slope * 1.01;
   CHECK(bump_stiffness(b) > 1.0);
}

TEST_CASE("diffeo: latent targets start at L, turn by |w| per e-fold and end at 0", "[ds_diffeo]") {
   std::vector<Point> path;
   for (int i = 0; i <= 100; ++i)
      path.push_back({1.0 - i / 100.0, 0.0, 0.0});
   const auto t = latent_targets(2, path, Latent{{0.0, 0.0, 1.0}, 2.0});
   CHECK(std::hypot(t.front()[0], t.front()[1]) == Approx(2.0));
   CHECK(std::hypot(t.back()[0], t.back()[1]) == Approx(0.0).margin(1e-15));
   // lambda = 0.5 at the middle: radius 1, angle ln 2 (counter-clockwise)
   CHECK(t[50][0] == Approx(std::cos(std::log(2.0))));
   CHECK(t[50][1] == Approx(std::sin(std::log(2.0))));
}

TEST_CASE("diffeo: the speed profile is positive and follows the demos' timing", "[ds_diffeo]") {
   // r(t) = exp(-2 t) for 2 s: rate 2 wherever the demos pass.
   std::vector<double> t, r;
   for (int i = 0; i <= 200; ++i) {
      t.push_back(0.01 * i);
      r.push_back(std::exp(-2.0 * 0.01 * i));
   }
   const SpeedProfile s = fit_speed({t, t}, {r, r}, 2.0);
   for (const double rate : s.rate)
      CHECK(rate > 0.0);
   for (const double q : {-0.5, -1.5, -3.0})
      CHECK(s.at(q) == Approx(2.0).epsilon(0.05));
   CHECK(s.at(-50.0) >= 3.0 / 2.0); // at the attractor: at least 3 / duration
}

TEST_CASE("diffeo: the speed profile times a start from rest", "[ds_diffeo]") {
   // A demo that leaves rest: the latent radius follows a minimum-jerk profile from 1 to 0 in
   // 2 s, with noise. The latent ODE dq/dt = -s(q), q = ln r, from r(0) must reach every level
   // within 2 % of the duration of the demo's own time (the rate changes sharply near the start:
   // interpolating it linearly between segments put the ODE 0.2 s ahead at half the radius).
   std::vector<double>              t, r;
   std::mt19937                     rng(3);
   std::normal_distribution<double> noise(0.0, 0.002);
   for (int i = 0; i <= 400; ++i) {
      const double tau = i / 400.0;
      t.push_back(2.0 * tau);
      r.push_back(std::max(1.0 - tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau), 0.0) +
                  (i < 400 ? noise(rng) : 0.0));
   }
   r.back() = 1e-6;
   const SpeedProfile s = fit_speed({t}, {r}, 2.0, true);
   CHECK(s.from_start);
   CHECK(s.harmonic);
   for (const double rate : s.rate)
      CHECK(rate > 0.0);
   double q = 0.0, now = 0.0; // from the start
   for (const double level : {0.9, 0.7, 0.5, 0.3, 0.1, 0.03}) {
      while (q > std::log(level)) {
         q -= 1e-5 * s.at(q);
         now += 1e-5;
      }
      std::size_t i = 0;
      while (r[i] > level)
         ++i;
      INFO("level " << level << ": ODE at " << now << " s, demo at " << t[i]);
      CHECK(std::abs(now - t[i]) < 0.04);
   }
}
