#include "segue/weights/random.hpp"

#include <cmath>
#include <numbers>

namespace segue::weights {

double Random::normal() noexcept {
   // 1 − uniform() is in (0, 1], so the logarithm is finite.
   const double u1 = 1.0 - uniform(), u2 = uniform();
   return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::uint64_t Random::below(std::uint64_t n) noexcept {
   // Reject the top partial range so every residue is equally likely.
   const std::uint64_t limit = std::uint64_t(-1) - std::uint64_t(-1) % n;
   std::uint64_t       x = engine_();
   while (x >= limit)
      x = engine_();
   return x % n;
}

void Random::shuffle(std::span<int> values) noexcept {
   for (std::size_t i = values.size(); i > 1; --i) {
      const std::size_t j = std::size_t(below(i));
      std::swap(values[i - 1], values[j]);
   }
}

} // namespace segue::weights
