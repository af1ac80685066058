// GaussianRng.hpp — a small, seeded, platform-independent pseudo-random source for the simulator's noise
// and current models: SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number
// generators", OOPSLA) for uniform 64-bit words and the Box–Muller transform (Box & Muller 1958) for standard
// normal samples. Written out here instead of <random> distributions, whose output is
// implementation-defined, so a seed gives the same sequence with every standard library.
#pragma once

#include <cstdint>

#include "core/Types.hpp"

namespace auv::sim {

using core::Scalar;

class GaussianRng {
 public:
  explicit GaussianRng(std::uint64_t seed = 0) { reseed(seed); }

  /// Restart the sequence. O(1).
  void reseed(std::uint64_t seed);

  /// Next 64-bit word (SplitMix64). O(1).
  std::uint64_t nextU64();

  /// Uniform in (0, 1]: (k + 1)·2⁻⁵³ from the top 53 bits, never 0 (log-safe). O(1).
  Scalar uniformOpenClosed();

  /// Standard normal N(0, 1) (Box–Muller; the second value of each pair is cached). O(1), no loop.
  Scalar gaussian();

 private:
  std::uint64_t state_ = 0;
  Scalar cached_ = 0.0;
  bool has_cached_ = false;
};

}  // namespace auv::sim
