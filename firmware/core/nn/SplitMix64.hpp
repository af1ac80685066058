// SplitMix64.hpp — a tiny seeded PRNG for the NN weight initialisation. Exists because <random>'s
// distributions are implementation-defined (different numbers per standard library), while weight
// initialisation must be bit-reproducible on every target (host, ARM Linux, bare-metal Cortex-M7).
// Algorithm: SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators",
// OOPSLA 2014; constants as in Vigna's public-domain reference). 64-bit state, period 2⁶⁴.
#pragma once

#include <cstdint>

#include "core/Types.hpp"

namespace auv::core {

class SplitMix64 {
 public:
  constexpr explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  /// Next 64-bit output. O(1), no branches.
  [[nodiscard]] constexpr std::uint64_t next() {
    state_ += kGoldenGamma;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30U)) * kMix1;
    z = (z ^ (z >> 27U)) * kMix2;
    return z ^ (z >> 31U);
  }

  /// Uniform in [0, 1): the top 53 bits scaled by 2⁻⁵³ (every value exactly representable). O(1).
  [[nodiscard]] constexpr Scalar uniform01() {
    constexpr Scalar kTwoPowMinus53 = 1.0 / 9007199254740992.0;  // 2⁻⁵³
    return static_cast<Scalar>(next() >> 11U) * kTwoPowMinus53;
  }

  /// Uniform in [−range, range). O(1).
  [[nodiscard]] constexpr Scalar uniformSymmetric(Scalar range) { return range * (2.0 * uniform01() - 1.0); }

 private:
  static constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;  //!< 2⁶⁴/φ, odd
  static constexpr std::uint64_t kMix1 = 0xBF58476D1CE4E5B9ULL;
  static constexpr std::uint64_t kMix2 = 0x94D049BB133111EBULL;
  std::uint64_t state_;
};

}  // namespace auv::core
