// SplitMix64Test.cpp — the weight-initialisation PRNG gives the published SplitMix64 sequence (so the
// seeded weights are the same on every target) and its uniform helpers stay in range.
#include "core/nn/SplitMix64.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace auv::core {
namespace {

TEST(SplitMix64Test, MatchesReferenceSequence) {
  // Seed 1234567: first outputs of the public-domain reference splitmix64.c (Vigna); also reproduced
  // with an independent Python transcription of the algorithm.
  SplitMix64 rng(1234567U);
  EXPECT_EQ(rng.next(), 6457827717110365317ULL);
  EXPECT_EQ(rng.next(), 3203168211198807973ULL);
  EXPECT_EQ(rng.next(), 9817491932198370423ULL);
  SplitMix64 zero(0U);
  EXPECT_EQ(zero.next(), 16294208416658607535ULL);
  EXPECT_EQ(zero.next(), 7960286522194355700ULL);
}

TEST(SplitMix64Test, UniformHelpersStayInRangeAndAreCentred) {
  SplitMix64 rng(42U);
  constexpr int kSamples = 20000;
  constexpr Scalar kRange = 0.5;
  Scalar sum = 0.0;
  Scalar lo = 1.0;
  Scalar hi = -1.0;
  for (int i = 0; i < kSamples; ++i) {
    const Scalar u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const Scalar s = rng.uniformSymmetric(kRange);
    ASSERT_GE(s, -kRange);
    ASSERT_LT(s, kRange);
    sum += s;
    lo = s < lo ? s : lo;
    hi = s > hi ? s : hi;
  }
  EXPECT_NEAR(sum / kSamples, 0.0, 0.01);  // σ of the mean ≈ 0.29/√20000 ≈ 0.002
  EXPECT_LT(lo, -0.99 * kRange);           // fills the interval
  EXPECT_GT(hi, 0.99 * kRange);
}

TEST(SplitMix64Test, IsConstexprAndSeedDependent) {
  constexpr std::uint64_t kFirst = [] {
    SplitMix64 rng(7U);
    return rng.next();
  }();
  SplitMix64 a(7U);
  SplitMix64 b(8U);
  EXPECT_EQ(a.next(), kFirst);
  EXPECT_NE(b.next(), kFirst);
}

}  // namespace
}  // namespace auv::core
