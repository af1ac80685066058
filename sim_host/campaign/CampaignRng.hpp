// CampaignRng.hpp — the random numbers of one campaign draw, the same on every machine and standard library:
// std::mt19937_64 (its output sequence is fixed by the C++ standard) seeded from (SEED, K) by a fixed mixing,
// and our own mapping to [0, 1) (std::uniform_real_distribution's output is implementation-defined, so it is
// not used). docs/campaign.md §3.
//
// Mixing: seed_K = splitmix64(SEED + 0x9E3779B97F4A7C15 · (K + 1)) (mod 2⁶⁴), splitmix64 being Steele, Lea &
// Flood's finaliser (SplittableRandom, OOPSLA 2014; the constants of Vigna's splitmix64.c). Neighbouring K
// and neighbouring SEED give unrelated engines.
#pragma once

#include <cstdint>
#include <random>

namespace auv::sim::campaign {

/// splitmix64's output function of x (a bijection of 64-bit words). O(1).
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t x);

/// The engine seed of draw K of a campaign with seed SEED (see the file comment). O(1).
[[nodiscard]] std::uint64_t drawSeed(std::uint64_t seed, std::uint64_t draw);

class CampaignRng {
 public:
  CampaignRng(std::uint64_t seed, std::uint64_t draw) : engine_(drawSeed(seed, draw)) {}

  /// u in [0, 1): the top 53 bits of one engine output times 2⁻⁵³ (exact in a double). O(1).
  [[nodiscard]] double unit();
  /// lo + (hi − lo)·unit(), in [lo, hi) for lo < hi. O(1).
  [[nodiscard]] double uniform(double lo, double hi);
  /// An index in [0, n): floor(unit()·n) (n ≥ 1; the bias is below 2⁻⁵⁰ for n ≤ 8). O(1).
  [[nodiscard]] int index(int n);
  /// A seed for the scenario's own PRNGs: one engine output with the top bit cleared ([0, 2⁶³ − 1], the
  /// range the scenario file accepts). O(1).
  [[nodiscard]] std::uint64_t seed();

 private:
  std::mt19937_64 engine_;
};

}  // namespace auv::sim::campaign
