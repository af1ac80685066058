// GaussianRng.cpp — see GaussianRng.hpp.
#include "sim_host/env/GaussianRng.hpp"

#include <cmath>
#include <numbers>

namespace auv::sim {

namespace {
// SplitMix64 constants (Steele, Lea & Flood 2014; the golden-ratio increment and the MurmurHash3-style mix).
constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t kMix1 = 0xBF58476D1CE4E5B9ULL;
constexpr std::uint64_t kMix2 = 0x94D049BB133111EBULL;
constexpr int kMantissaBits = 53;                        //!< IEEE double significand
constexpr Scalar kInv2Pow53 = 1.0 / 9007199254740992.0;  //!< 2⁻⁵³
}  // namespace

void GaussianRng::reseed(std::uint64_t seed) {
  state_ = seed;
  cached_ = 0.0;
  has_cached_ = false;
}

std::uint64_t GaussianRng::nextU64() {
  state_ += kGoldenGamma;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30U)) * kMix1;
  z = (z ^ (z >> 27U)) * kMix2;
  return z ^ (z >> 31U);
}

Scalar GaussianRng::uniformOpenClosed() {
  const std::uint64_t k = nextU64() >> (64 - kMantissaBits);
  return (static_cast<Scalar>(k) + 1.0) * kInv2Pow53;
}

Scalar GaussianRng::gaussian() {
  if (has_cached_) {
    has_cached_ = false;
    return cached_;
  }
  const Scalar u1 = uniformOpenClosed();
  const Scalar u2 = uniformOpenClosed();
  const Scalar radius = std::sqrt(-2.0 * std::log(u1));
  const Scalar angle = 2.0 * std::numbers::pi_v<Scalar> * u2;
  cached_ = radius * std::sin(angle);
  has_cached_ = true;
  return radius * std::cos(angle);
}

}  // namespace auv::sim
