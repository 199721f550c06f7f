// A portable, seeded random source for parameter initialisation and mini-batch shuffling.
//
// std::uniform_real_distribution and friends are implementation-defined, so two standard libraries
// give different numbers for the same seed. Everything here is built on the raw 64-bit output of
// std::mt19937_64 (which the standard fixes bit for bit), so a seed means the same model
// everywhere.
#pragma once

#include <cstdint>
#include <random>
#include <span>

namespace segue::weights {

class Random {
 public:
   explicit Random(std::uint64_t seed) : engine_(seed) {}

   std::uint64_t next() noexcept { return engine_(); }
   // Uniform in [0, 1) with 53 random bits.
   double uniform() noexcept { return double(engine_() >> 11) * 0x1.0p-53; }
   double uniform(double low, double high) noexcept { return low + (high - low) * uniform(); }
   // Standard normal by Box–Muller (one draw per call, no cached second value).
   double normal() noexcept;
   // Uniform integer in [0, n), unbiased (rejection sampling); n ≥ 1.
   std::uint64_t below(std::uint64_t n) noexcept;
   // Fisher–Yates shuffle.
   void shuffle(std::span<int> values) noexcept;

 private:
   std::mt19937_64 engine_;
};

} // namespace segue::weights
