// Config readers the bundled plugins share (config_readers.hpp).
#include "config_readers.hpp"

#include <cmath>

namespace segue::plugin_support {

long integer_in(Object &o, const char *key, long fallback, long lo, long hi) {
   if (!o.has(key)) {
      o.ignore(key);
      return fallback;
   }
   const long v = o.integer(key);
   if (v < lo || v > hi)
      throw segue::ConfigError(o.key(key), "expected an integer in [" + std::to_string(lo) + ", " +
                                               std::to_string(hi) + "], got " + std::to_string(v));
   return v;
}

double number_in(Object &o, const char *key, double fallback, double lo, double hi) {
   if (!o.has(key)) {
      o.ignore(key);
      return fallback;
   }
   const double v = o.number(key);
   if (!(v >= lo && v <= hi))
      throw segue::ConfigError(o.key(key), "expected a number in [" + std::to_string(lo) + ", " +
                                               std::to_string(hi) + "]");
   return v;
}

double positive(Object &o, const char *key) {
   const double v = o.number(key);
   if (!(v > 0.0) || !std::isfinite(v))
      throw segue::ConfigError(o.key(key), "expected a finite number > 0");
   return v;
}

std::size_t ds_dim(Object &o, bool quaternion) {
   std::size_t d = quaternion ? 3 : 0;
   if (o.has("dim")) {
      const long v = o.integer("dim");
      if (quaternion ? v != 4 : (v != 2 && v != 3))
         throw segue::ConfigError("dim", quaternion ? "a unit quaternion has dim 4, got " +
                                                          std::to_string(v)
                                                    : "expected 2 or 3, got " + std::to_string(v));
      if (!quaternion)
         d = std::size_t(v);
   }
   return d;
}

bool unit_quaternion_geometry(Object &o) {
   if (!o.has("geometry"))
      return false;
   const std::string g = o.string("geometry");
   if (g == "unit_quaternion")
      return true;
   if (g != "euclidean")
      throw segue::ConfigError(o.key("geometry"),
                               "expected \"euclidean\" or \"unit_quaternion\", got \"" + g + "\"");
   return false;
}

void normalize_unit(std::vector<double> &q, const std::string &key) {
   const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
   if (std::abs(n - 1.0) > 1e-6)
      throw segue::ConfigError(key, "expected a unit quaternion (w, x, y, z), norm " +
                                        std::to_string(n));
   for (double &v : q)
      v /= n;
}

std::vector<double> point(Object &o, const char *key, std::size_t dim, bool quaternion) {
   std::vector<double> p = o.vector(key, dim);
   if (quaternion)
      normalize_unit(p, o.key(key));
   return p;
}

} // namespace segue::plugin_support
