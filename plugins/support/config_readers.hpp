// Config readers the bundled plugins share: ranges, positive numbers, the geometry enum and unit
// quaternion points, each throwing segue::ConfigError that names the full key.
#pragma once

#include <segue/plugin/config.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace segue::plugin_support {

using segue::config::Object;

// `key` as an integer in [lo, hi], or `fallback` when absent.
long integer_in(Object &o, const char *key, long fallback, long lo, long hi);

// `key` as a number in [lo, hi], or `fallback` when absent.
double number_in(Object &o, const char *key, double fallback, double lo, double hi);

// `key` as a finite number > 0 (required).
double positive(Object &o, const char *key);

// "geometry": "euclidean" (the default when absent) or "unit_quaternion"; true for the latter.
bool unit_quaternion_geometry(Object &o);

// q (w, x, y, z) divided by its norm, which must be 1 to 1e-6; `key` names it in the error.
void normalize_unit(std::vector<double> &q, const std::string &key);

// "dim" of a DS on positions (2 or 3; 0 when absent) or on unit quaternions (must be 4 when given;
// the model frame is then the 3-D tangent space: returns 3).
std::size_t ds_dim(Object &o, bool quaternion);

// `key` as a point of `dim` numbers; a unit quaternion (normalised) when `quaternion`.
std::vector<double> point(Object &o, const char *key, std::size_t dim, bool quaternion);

} // namespace segue::plugin_support
