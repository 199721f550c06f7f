#include "ds_diffeo/diffeo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace segue::ds_diffeo {

namespace {

// k(s) = (1 - s^2)^3 and its gradient at e = x - c (zero outside the ball).
struct Kernel {
   double k = 0.0;
   Point  gradient{};
};
Kernel kernel(const Point &x, const Bump &b, std::size_t dim) noexcept {
   Kernel       out;
   Point        e{};
   double       r2 = 0.0;
   const double inv = 1.0 / (b.radius * b.radius);
   for (std::size_t i = 0; i < dim; ++i) {
      e[i] = x[i] - b.centre[i];
      r2 += e[i] * e[i];
   }
   const double s2 = r2 * inv;
   if (s2 >= 1.0)
      return out;
   const double w = 1.0 - s2;
   out.k = w * w * w;
   for (std::size_t i = 0; i < dim; ++i)
      out.gradient[i] = -6.0 * w * w * e[i] * inv;
   return out;
}

double norm(const Point &a, std::size_t dim) noexcept {
   double s = 0.0;
   for (std::size_t i = 0; i < dim; ++i)
      s += a[i] * a[i];
   return std::sqrt(s);
}

} // namespace

std::vector<double> decreasing_fit(const std::vector<double> &r) {
   // Pool adjacent violators: blocks of (sum, count), merged while a block's mean exceeds the
   // one before it; then every sample takes its block's mean.
   std::vector<double> sum, count;
   for (const double v : r) {
      sum.push_back(v);
      count.push_back(1.0);
      while (sum.size() > 1 &&
             sum[sum.size() - 2] / count[count.size() - 2] < sum.back() / count.back()) {
         sum[sum.size() - 2] += sum.back();
         count[count.size() - 2] += count.back();
         sum.pop_back();
         count.pop_back();
      }
   }
   std::vector<double> out;
   out.reserve(r.size());
   for (std::size_t b = 0; b < sum.size(); ++b)
      out.insert(out.end(), std::size_t(count[b]), sum[b] / count[b]);
   return out;
}

double bump_stiffness(const Bump &b) noexcept {
   return norm(b.vector, 3) * bump_slope / b.radius;
}

Point Diffeo::apply(const Point &x) const noexcept {
   Point y = x;
   for (const Bump &b : bumps) {
      const double k = kernel(y, b, dim).k;
      for (std::size_t i = 0; i < dim; ++i)
         y[i] += k * b.vector[i];
   }
   return y;
}

Point Diffeo::apply(const Point &x, std::array<double, 9> &J) const noexcept {
   Point y = x;
   J = {1, 0, 0, 0, 1, 0, 0, 0, 1};
   for (const Bump &b : bumps) {
      const Kernel kg = kernel(y, b, dim);
      if (kg.k == 0.0)
         continue;
      // J <- (I + v g^T) J = J + v (g^T J)
      double gJ[3] = {0.0, 0.0, 0.0};
      for (std::size_t c = 0; c < dim; ++c)
         for (std::size_t r = 0; r < dim; ++r)
            gJ[c] += kg.gradient[r] * J[r * 3 + c];
      for (std::size_t r = 0; r < dim; ++r) {
         y[r] += kg.k * b.vector[r];
         for (std::size_t c = 0; c < dim; ++c)
            J[r * 3 + c] += b.vector[r] * gJ[c];
      }
   }
   return y;
}

Point Diffeo::invert(const Point &y_in) const noexcept {
   Point y = y_in;
   for (auto it = bumps.rbegin(); it != bumps.rend(); ++it) {
      const Bump &b = *it;
      // f(t) = t - k(y - t v): f(0) <= 0 <= f(1), f' = 1 + grad k . v > 0.
      double     lo = 0.0, hi = 1.0, t = kernel(y, b, dim).k;
      const auto at = [&](double s) {
         Point x = y;
         for (std::size_t i = 0; i < dim; ++i)
            x[i] -= s * b.vector[i];
         return x;
      };
      for (int n = 0; n < 100; ++n) {
         const Kernel kg = kernel(at(t), b, dim);
         const double f = t - kg.k;
         if (f == 0.0)
            break;
         if (f > 0.0)
            hi = t;
         else
            lo = t;
         double slope = 1.0;
         for (std::size_t i = 0; i < dim; ++i)
            slope += kg.gradient[i] * b.vector[i];
         double next = t - f / slope;
         if (!(next > lo && next < hi)) // keep Newton inside the bracket
            next = 0.5 * (lo + hi);
         if (std::abs(next - t) <= 1e-16) {
            t = next;
            break;
         }
         t = next;
      }
      y = at(t);
   }
   return y;
}

Diffeo fit_diffeo(std::size_t               dim,
                  const std::vector<Point> &sources,
                  const std::vector<Point> &targets,
                  const FitOptions         &options) {
   Diffeo out;
   out.dim = dim;
   std::vector<Point>  S = sources;
   const std::size_t   M = S.size();
   std::vector<double> radii;
   for (double r = 2.0 * options.size; r >= options.size / 60.0; r *= 0.7)
      radii.push_back(r);
   std::vector<double> dist2(M);
   std::mt19937        rng(options.seed);
   std::vector<Point>  probes = options.probes; // mapped by the bumps so far
   std::vector<double> det(probes.size(), 1.0); // det J of the bumps so far at each probe
   std::vector<Point>  residual(M);
   for (std::size_t j = 0; j < options.max_bumps; ++j) {
      std::size_t worst = 0;
      double      top = -1.0, total = 0.0;
      for (std::size_t i = 0; i < M; ++i) {
         double e2 = 0.0;
         for (std::size_t c = 0; c < dim; ++c) {
            residual[i][c] = targets[i][c] - S[i][c];
            e2 += residual[i][c] * residual[i][c];
         }
         total += e2;
         if (e2 > top) {
            top = e2;
            worst = i;
         }
      }
      if (std::sqrt(top) < 1e-5 * options.size)
         break;
      // Centre candidates: the worst point and points drawn with probability ~ residual^2.
      std::vector<std::size_t> centres{worst};
      for (std::size_t n = 1; n < options.candidates; ++n) {
         double pick = std::uniform_real_distribution<double>(0.0, total)(rng), run = 0.0;
         for (std::size_t i = 0; i < M; ++i) {
            double e2 = 0.0;
            for (std::size_t c = 0; c < dim; ++c)
               e2 += residual[i][c] * residual[i][c];
            run += e2;
            if (run >= pick) {
               centres.push_back(i);
               break;
            }
         }
      }
      Bump   best;
      double best_gain = 0.0;
      for (const std::size_t at : centres) {
         const Point centre = S[at];
         for (std::size_t i = 0; i < M; ++i) {
            double d2 = 0.0;
            for (std::size_t c = 0; c < dim; ++c)
               d2 += (S[i][c] - centre[c]) * (S[i][c] - centre[c]);
            dist2[i] = d2;
         }
         for (const double rho : radii) {
            Point        ke{};
            double       kk = 0.0;
            const double inv = 1.0 / (rho * rho);
            for (std::size_t i = 0; i < M; ++i) {
               const double s2 = dist2[i] * inv;
               if (s2 >= 1.0)
                  continue;
               const double w = 1.0 - s2, k = w * w * w;
               kk += k * k;
               for (std::size_t c = 0; c < dim; ++c)
                  ke[c] += k * residual[i][c];
            }
            if (kk <= 0.0)
               continue;
            Point v{};
            for (std::size_t c = 0; c < dim; ++c)
               v[c] = ke[c] / kk;
            const double length = norm(v, dim), cap = bump_fraction * rho / bump_slope;
            if (length > cap)
               for (std::size_t c = 0; c < dim; ++c)
                  v[c] *= cap / length;
            double gain = 0.0, vv = 0.0;
            for (std::size_t c = 0; c < dim; ++c) {
               gain += 2.0 * v[c] * ke[c];
               vv += v[c] * v[c];
            }
            gain -= vv * kk;
            if (gain > best_gain) {
               best_gain = gain;
               best = {centre, v, rho};
            }
         }
      }
      if (!(best_gain > 1e-12 * total))
         break;
      if (!probes.empty()) {
         double scale = 1.0;
         for (std::size_t p = 0; p < probes.size(); ++p) {
            const Kernel kg = kernel(probes[p], best, dim);
            double       g = 0.0;
            for (std::size_t c = 0; c < dim; ++c)
               g += best.vector[c] * kg.gradient[c];
            if (g < 0.0 && det[p] * (1.0 + g) < options.det_floor)
               scale = std::min(scale, (1.0 - options.det_floor / det[p]) / -g);
         }
         if (scale < 0.01)
            break; // nothing useful left within the compression limit
         for (std::size_t c = 0; c < dim; ++c)
            best.vector[c] *= scale;
         for (std::size_t p = 0; p < probes.size(); ++p) {
            const Kernel kg = kernel(probes[p], best, dim);
            double       g = 0.0;
            for (std::size_t c = 0; c < dim; ++c) {
               g += best.vector[c] * kg.gradient[c];
               probes[p][c] += kg.k * best.vector[c];
            }
            det[p] *= 1.0 + g;
         }
      }
      for (std::size_t i = 0; i < M; ++i) {
         double d2 = 0.0;
         for (std::size_t c = 0; c < dim; ++c)
            d2 += (S[i][c] - best.centre[c]) * (S[i][c] - best.centre[c]);
         const double s2 = d2 / (best.radius * best.radius);
         if (s2 >= 1.0)
            continue;
         const double w = 1.0 - s2, k = w * w * w;
         for (std::size_t c = 0; c < dim; ++c)
            S[i][c] += k * best.vector[c];
      }
      out.bumps.push_back(best);
   }
   return out;
}

Point rotate(const Point &r, const Point &v) noexcept {
   const double th = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
   if (th < 1e-300)
      return v;
   const Point  k{r[0] / th, r[1] / th, r[2] / th};
   const Point  kv{k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]};
   const double kd = k[0] * v[0] + k[1] * v[1] + k[2] * v[2], c = std::cos(th), s = std::sin(th);
   Point        out{};
   for (std::size_t i = 0; i < 3; ++i)
      out[i] = v[i] * c + kv[i] * s + k[i] * kd * (1.0 - c);
   return out;
}

std::vector<Point>
latent_targets(std::size_t dim, const std::vector<Point> &path, const Latent &latent) {
   const Point        &w = latent.rotation;
   std::vector<double> remaining(path.size(), 0.0);
   for (std::size_t i = path.size() - 1; i-- > 0;) {
      Point d{};
      for (std::size_t c = 0; c < dim; ++c)
         d[c] = path[i + 1][c] - path[i][c];
      remaining[i] = remaining[i + 1] + norm(d, dim);
   }
   std::vector<Point> out(path.size());
   const double       length = std::max(remaining[0], 1e-300);
   Point              start{};
   const double       scale = latent.radius / std::max(norm(path[0], dim), 1e-300);
   for (std::size_t c = 0; c < dim; ++c)
      start[c] = path[0][c] * scale;
   for (std::size_t i = 0; i < path.size(); ++i) {
      const double lambda = remaining[i] / length;
      if (lambda <= 0.0)
         continue;
      const double angle = -std::log(lambda);
      const Point  p = rotate({w[0] * angle, w[1] * angle, w[2] * angle}, start);
      for (std::size_t c = 0; c < dim; ++c)
         out[i][c] = lambda * p[c];
   }
   return out;
}

Latent choose_latent(std::size_t dim, const std::vector<std::vector<Point>> &paths, double factor) {
   std::vector<Point> rotations{{0.0, 0.0, 0.0}};
   if (dim == 2) {
      for (int n = -40; n <= 40; ++n)
         if (n != 0)
            rotations.push_back({0.0, 0.0, 0.1 * n});
   } else {
      const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
      for (int n = 0; n < 64; ++n) { // a Fibonacci sphere of axes
         const double z = 1.0 - 2.0 * (n + 0.5) / 64.0, r = std::sqrt(1.0 - z * z);
         const Point  axis{r * std::cos(golden * n), r * std::sin(golden * n), z};
         for (int m = 1; m <= 16; ++m)
            rotations.push_back({0.25 * m * axis[0], 0.25 * m * axis[1], 0.25 * m * axis[2]});
      }
   }
   double start = 0.0, extent = 0.0;
   for (const auto &p : paths) {
      start += norm(p[0], dim) / double(paths.size());
      for (const auto &x : p)
         extent = std::max(extent, norm(x, dim));
   }
   // At most ~400 samples per candidate, evenly strided.
   std::size_t total = 0;
   for (const auto &p : paths)
      total += p.size();
   const std::size_t stride = std::max<std::size_t>(1, total / 400);
   Latent            best;
   double            best_cost = std::numeric_limits<double>::infinity();
   {
      const double radius = std::min(factor * start, std::max(extent, start));
      for (const Point &w : rotations) {
         const Latent candidate{w, radius};
         double       cost = 0.0;
         for (const auto &p : paths) {
            const auto t = latent_targets(dim, p, candidate);
            for (std::size_t i = 0; i < p.size(); i += stride)
               for (std::size_t c = 0; c < dim; ++c)
                  cost += (t[i][c] - p[i][c]) * (t[i][c] - p[i][c]);
         }
         if (cost < best_cost) {
            best_cost = cost;
            best = candidate;
         }
      }
   }
   return best;
}

double SpeedProfile::at(double q) const noexcept {
   if (q <= log_radius.front())
      return rate.front();
   if (q >= log_radius.back())
      return rate.back();
   const auto   it = std::upper_bound(log_radius.begin(), log_radius.end(), q);
   const auto   b = std::size_t(it - log_radius.begin()), a = b - 1;
   const double w = (q - log_radius[a]) / (log_radius[b] - log_radius[a]);
   if (harmonic)
      return 1.0 / ((1.0 - w) / rate[a] + w / rate[b]);
   return rate[a] + w * (rate[b] - rate[a]);
}

SpeedProfile fit_speed(const std::vector<std::vector<double>> &times,
                       const std::vector<std::vector<double>> &radii,
                       double                                  duration,
                       bool                                    from_start) {
   std::vector<std::vector<double>> fitted;
   std::vector<double>              starts;
   for (const auto &r : radii) {
      fitted.push_back(from_start ? decreasing_fit(r) : r);
      if (from_start) {
         const double r0 = std::max(fitted.back().front(), 1e-300);
         for (double &v : fitted.back())
            v /= r0;
      }
      starts.push_back(fitted.back().front());
   }
   std::nth_element(starts.begin(), starts.begin() + long(starts.size() / 2), starts.end());
   const double top = std::log(std::max(starts[starts.size() / 2], 1e-300));
   // Levels (ln of the radius): fine near the start, where the demos leave rest slowly (0.5 %,
   // 1 %, 2 %, 3.5 %, 5 %, 7.5 % below it), then 40 even steps in ln r down to 1 % of it.
   std::vector<double> level{top};
   for (const double f : {0.995, 0.99, 0.98, 0.965, 0.95, 0.925})
      level.push_back(top + std::log(f));
   for (int b = 1; b <= 40; ++b)
      level.push_back(top + std::log(0.925) + (std::log(0.01) - std::log(0.925)) * b / 40.0);
   const std::size_t levels = level.size() - 1;
   const double      step = level[levels - 1] - level[levels];
   const double      floor = 0.05 / duration;
   // t_n(level b): when demo n's running minimum of r first falls to exp(top - b step); the
   // segment between levels b and b + 1 counts for the demos that started above level b.
   std::vector<double> sum_dt(levels, 0.0), count(levels, 0.0);
   for (std::size_t n = 0; n < radii.size(); ++n) {
      const auto         &r = fitted[n];
      const auto         &t = times[n];
      std::size_t         i = 0;
      double              low = r[0];
      std::vector<double> when(levels + 1, -1.0); // -1: not reached
      for (std::size_t b = 0; b <= levels; ++b) {
         const double radius = std::exp(level[b]);
         if (low <= radius) {
            when[b] = i == 0 ? 0.0 : t[i] - t.front();
            continue;
         }
         for (; i + 1 < r.size(); ++i) {
            const double next = std::min(low, r[i + 1]);
            if (next <= radius) { // crosses between samples i and i + 1
               const double w = (low - radius) / std::max(low - next, 1e-300);
               when[b] = t[i] - t.front() + w * (t[i + 1] - t[i]);
               low = next;
               ++i;
               break;
            }
            low = next;
         }
         if (when[b] < 0.0)
            break;
      }
      for (std::size_t b = 0; b < levels; ++b)
         // from_start: every demo starts at level 0 and counts for the first segment too (the
         // strict test left the slow departure from rest unmeasured: the segment below's rate)
         if ((from_start ? r[0] >= std::exp(level[b]) * (1.0 - 1e-12)
                         : r[0] > std::exp(level[b])) &&
             when[b] >= 0.0 && when[b + 1] >= 0.0) {
            sum_dt[b] += when[b + 1] - when[b];
            count[b] += 1.0;
         }
   }
   SpeedProfile out;
   out.harmonic = from_start;
   out.from_start = from_start;
   std::vector<double> rates;
   double              previous = 3.0 / duration;
   for (std::size_t b = levels; b-- > 0;) { // ascending q: segment b between levels b and b + 1
      double s = previous;                  // no demo measured it: the segment below's rate
      if (count[b] > 0.0 && sum_dt[b] > 0.0)
         s = (level[b] - level[b + 1]) / (sum_dt[b] / count[b]);
      s = std::clamp(s, floor, 1e3 / duration);
      out.log_radius.push_back(0.5 * (level[b] + level[b + 1]));
      out.rate.push_back(s);
      rates.push_back(s);
      previous = s;
   }
   std::nth_element(rates.begin(), rates.begin() + long(rates.size() / 2), rates.end());
   const double median = rates[rates.size() / 2];
   // Below the table (at the attractor): at least 3 / duration; at the demos' median start the
   // rate of the first segment, rising to the median rate far out (3x the start radius).
   out.log_radius.insert(out.log_radius.begin(), out.log_radius.front() - step);
   out.rate.insert(out.rate.begin(), std::max(out.rate.front(), 3.0 / duration));
   out.log_radius.push_back(top);
   out.rate.push_back(out.rate.back());
   out.log_radius.push_back(top + std::log(3.0));
   out.rate.push_back(std::max(median, out.rate.back()));
   return out;
}

} // namespace segue::ds_diffeo
