// CampaignRng.cpp — see CampaignRng.hpp.
#include "sim_host/campaign/CampaignRng.hpp"

#include <algorithm>

namespace auv::sim::campaign {

namespace {
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;  // 2⁶⁴/φ, splitmix64's increment
constexpr std::uint64_t kMix1 = 0xBF58476D1CE4E5B9ULL;    // splitmix64.c (Vigna 2015)
constexpr std::uint64_t kMix2 = 0x94D049BB133111EBULL;
constexpr int kMantissaBits = 53;                            // a double's significand
constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;  // 2⁻⁵³
}  // namespace

std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x;
  z = (z ^ (z >> 30U)) * kMix1;
  z = (z ^ (z >> 27U)) * kMix2;
  return z ^ (z >> 31U);
}

std::uint64_t drawSeed(std::uint64_t seed, std::uint64_t draw) {
  return splitmix64(seed + kGolden * (draw + 1U));
}

double CampaignRng::unit() {
  return static_cast<double>(engine_() >> static_cast<unsigned>(64 - kMantissaBits)) * kTwoPowMinus53;
}

double CampaignRng::uniform(double lo, double hi) {
  return lo + (hi - lo) * unit();
}

int CampaignRng::index(int n) {
  const auto i = static_cast<int>(unit() * static_cast<double>(n));
  return std::clamp(i, 0, n - 1);
}

std::uint64_t CampaignRng::seed() {
  return engine_() >> 1U;
}

}  // namespace auv::sim::campaign
