// segue.ds_diffeo's learning unit (docs/skills.md): a diffeomorphism Phi of R^d built from
// compactly supported translations ("bumps"), fitted greedily so that it maps the demonstrations
// onto straight lines into the attractor, and a positive speed profile along the latent radius.
// The DS is the exactly stable latent system ydot = -s(|y - y*|) (y - y*) pulled back through
// Phi: xdot = J_Phi(x)^-1 ydot. A unit of its own so that tests/skills can check it directly.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace segue::ds_diffeo {

using Point = std::array<double, 3>; // the first `dim` entries are used

// One bump: phi(x) = x + v k(|x - c| / rho), k(s) = (1 - s^2)^3 for s < 1, 0 beyond (C^2).
// Its Jacobian I + v grad k^T has determinant 1 + v . grad k >= 1 - |v| slope / rho > 0 when
// |v| < rho / slope, slope = max_s 6 s (1 - s^2)^2 = 6 / sqrt(5) (4/5)^2 ~ 1.7173: then phi is
// a diffeomorphism of R^d (injective along every line parallel to v, identity outside the ball).
struct Bump {
   Point  centre{}, vector{};
   double radius = 1.0;
};
inline constexpr double bump_slope = 1.7173252359102;
// The largest |v| / rho the fit uses (determinant >= 1 - fraction); create() accepts < 1.
inline constexpr double bump_fraction = 0.5;

// Phi = phi_N o ... o phi_1 (bumps applied in order).
struct Diffeo {
   std::size_t       dim = 2;
   std::vector<Bump> bumps;

   Point apply(const Point &x) const noexcept;
   // y = Phi(x) and its Jacobian J (row-major, 3-stride: J[r * 3 + c]).
   Point apply(const Point &x, std::array<double, 9> &J) const noexcept;
   // x = Phi^-1(y): each bump inverted in reverse order by a safeguarded Newton iteration on the
   // scalar t in x = y - t v, t = k(|y - t v - c| / rho) (strictly monotone, root in [0, 1]).
   Point invert(const Point &y) const noexcept;
};

// |v| / rho * slope for bump b: < 1 means invertible.
double bump_stiffness(const Bump &b) noexcept;

// Greedy fit (in the spirit of Perrin & Schlehuber-Caissier 2016): at each step a bump centred
// on the current point with the largest residual |target - Phi(source)|, its radius chosen from
// a geometric grid (size/40 .. size) and its vector by weighted least squares on the residuals
// inside it, clipped to |v| <= bump_fraction rho / slope; the radius with the largest decrease
// of the squared residual wins. Stops after `max_bumps` or when the residual stops decreasing.
// `checkpoints`: bump counts after which `on_checkpoint(n)` is called (for validation).
struct FitOptions {
   std::size_t max_bumps = 200;
   std::size_t candidates = 16; // centres tried per bump
   double      size = 1.0;      // workspace size (bounding-box diagonal)
   unsigned    seed = 1;
   // Compression limit: the determinant of Phi's Jacobian at every probe point stays
   // >= det_floor (each bump's vector shortened as far as needed; det of one bump is
   // 1 + v . grad k, linear in the vector's length). Far from the data the greedy bumps otherwise
   // compound into regions of det ~ 1e-5, where xdot = J^-1 ydot is huge, the speed saturation
   // cuts it and the latent progress nearly stops (the spiral_in random starts that did not
   // converge).
   std::vector<Point> probes;
   double             det_floor = 0.0;
};
Diffeo fit_diffeo(std::size_t               dim,
                  const std::vector<Point> &sources,
                  const std::vector<Point> &targets,
                  const FitOptions         &options);

// The latent targets of one demonstration (model frame, attractor at the origin) for the latent
// system ydot = s (-(y - y*) + w x (y - y*)): its trajectories turn by |w| rad about w per e-fold
// of the radius, so the sample with remaining arc-length fraction lambda maps to
// lambda L Rot(w / |w|, -|w| ln lambda) u, u the direction of the demo's start: every demo starts
// at the latent radius L (so that one speed profile in the radius times them all).
// w = 0: straight lines into the attractor. 2-D: w = (0, 0, w_z).
struct Latent {
   Point  rotation{};
   double radius = 1.0;
};
std::vector<Point>
latent_targets(std::size_t dim, const std::vector<Point> &path, const Latent &latent);

// The latent start radius L = factor x the mean start distance (at most the largest distance of
// a sample from the attractor) and the latent rotation whose targets are closest to the
// demonstrations (least squares over a grid: 2-D w_z in [-4, 4] step 0.1; 3-D 64 axes x |w| in
// 0.25 .. 4 step 0.25, and w = 0).
Latent choose_latent(std::size_t dim, const std::vector<std::vector<Point>> &paths, double factor);

// Rodrigues: v rotated by the rotation vector r.
Point rotate(const Point &r, const Point &v) noexcept;

// Speed profile: the latent rate s(q) > 0 of ydot = -s (y - y*) as a piecewise-linear table in
// q = ln |y - y*|, clamped at both ends.
// `harmonic` (every fit since the timed-error change): 1 / s is interpolated linearly, so the
// time the latent ODE spends between two entries is the mean of their 1 / s times the step
// (the time the table's rates were measured from); false (older model files): s itself, which
// underestimates that time wherever the rate changes sharply (near a start from rest).
struct SpeedProfile {
   std::vector<double> log_radius; // strictly increasing
   std::vector<double> rate;       // > 0, 1/s
   bool                harmonic = false;
   // from_start: q is ln(r / r_0), r_0 the latent radius where the run started (each demo timed
   // from its own start, which it leaves from rest); false: q = ln r (older model files).
   bool   from_start = false;
   double at(double q) const noexcept;
};

// Learns the profile from the demos' latent radii r_n(t) (each from its start to its end):
// per table level the time each demo takes to fall from one level to the next (its running
// minimum of r, so noise never counts twice), averaged over the demos, gives the rate ln-drop /
// time; beyond the demonstrated levels (far out) the median rate, below them (at the attractor)
// at least 3 / duration so that every rollout reaches the attractor; every rate at least
// 0.05 / duration; the levels are finer near the start, where the demos leave rest.
// The non-increasing sequence closest to r in least squares (isotonic regression, pool adjacent
// violators): the demos' latent radius over time without the noise, whose downward excursions
// would otherwise make the running minimum fall through the first levels at once.
std::vector<double> decreasing_fit(const std::vector<double> &r);

// `from_start`: each demo's radii divided by its own start radius first (SpeedProfile::from_start).
SpeedProfile fit_speed(const std::vector<std::vector<double>> &times,
                       const std::vector<std::vector<double>> &radii,
                       double                                  duration,
                       bool                                    from_start = false);

} // namespace segue::ds_diffeo
