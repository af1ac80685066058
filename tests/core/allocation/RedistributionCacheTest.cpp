// RedistributionCacheTest.cpp — RedistributionCache against the functions it stands in for: freeSolve equals
// weightedFreeSolve and redistribute equals redistribute(), bit for bit, on every free set of the BlueROV2
// Heavy and of random layouts (well- and ill-conditioned ones, the SVD fallback included), with random
// weights, boxes and wrenches, with the cache warm (hits) and cold (misses), and after clear().
#include "core/allocation/RedistributionCache.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../../support/SameBits.hpp"
#include "AllocationTestLayouts.hpp"
#include "core/allocation/Redistribution.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"

namespace auv::core {
namespace {

using auv::test::sameBits;

ThrusterLayout randomLayout(std::mt19937_64& rng) {
  return test::randomGeometry(test::blueRov2Heavy(ThrustCurveKind::kQuadratic), rng);
}

TEST(RedistributionCache, FreeSolveIsWeightedFreeSolveOnEveryFreeSet) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int layout_case = 0; layout_case < 6; ++layout_case) {
    const ThrusterLayout l = layout_case == 0 ? test::blueRov2Heavy() : randomLayout(rng);
    const EffectivenessMatrix b = buildEffectiveness(l);
    ThrusterVector isw = ThrusterVector::Ones();
    for (int i = 0; i < 8 && layout_case > 1; ++i) {
      isw(i) = 0.6 + 0.5 * (u(rng) + 1.0);
    }
    RedistributionCache cache;
    for (unsigned m = 1U; m < 256U; ++m) {
      const auto free = static_cast<ThrusterMask>(m);
      for (int pass = 0; pass < 2; ++pass) {  // a miss (factorise), then a hit (the cached factor)
        Vector6 r;
        r << 100.0 * u(rng), 100.0 * u(rng), 100.0 * u(rng), 10.0 * u(rng), 10.0 * u(rng), 10.0 * u(rng);
        const ThrusterVector ref = weightedFreeSolve(b, isw, free, r);
        const ThrusterVector got = cache.freeSolve(b, isw, free, r);
        ASSERT_TRUE(sameBits(got, ref))
            << "layout " << layout_case << " free " << m << " pass " << pass << "\n"
            << got.transpose() << "\n"
            << ref.transpose();
      }
    }
    EXPECT_EQ(cache.hits(), 255);
    EXPECT_EQ(cache.misses(), 255);
  }
}

TEST(RedistributionCache, RedistributeIsRedistributeBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0;
  for (int layout_case = 0; layout_case < 12; ++layout_case) {
    const ThrusterLayout l = layout_case % 3 == 0   ? test::blueRov2Heavy()
                             : layout_case % 3 == 1 ? test::quadraticHeavy()
                                                    : randomLayout(rng);
    const EffectivenessMatrix b = buildEffectiveness(l);
    ThrusterVector isw = ThrusterVector::Ones();
    if (layout_case >= 6) {
      for (int i = 0; i < 8; ++i) {
        isw(i) = 0.5 + u(rng);
      }
    }
    ThrusterMask enabled = firstThrustersMask(8);
    if (layout_case % 4 == 3) {
      enabled &= ~(ThrusterMask{1U} << static_cast<unsigned>(layout_case % 8));
    }
    PseudoInverse p;
    static_cast<void>(weightedPseudoInverse(b, isw, enabled, p));
    RedistributionCache cache;
    Vector6 a;
    Vector6 c;
    for (int i = 0; i < 6; ++i) {
      a(i) = (i < 3 ? 300.0 : 30.0) * (u(rng) - 0.5);
      c(i) = (i < 3 ? 300.0 : 30.0) * (u(rng) - 0.5);
    }
    ThrusterVector prev = ThrusterVector::Zero();
    for (int k = 0; k < 2000; ++k) {
      // Slowly turning wrench (cache hits), every 50th a random one (misses), rate windows half the time.
      Vector6 tau = std::cos(0.003 * k) * a + std::sin(0.003 * k) * c;
      if (k % 50 == 0) {
        for (int i = 0; i < 6; ++i) {
          tau(i) = (i < 3 ? 600.0 : 60.0) * (u(rng) - 0.5);
        }
      }
      if (k == 1000) {
        cache.clear();
      }
      ThrusterVector lo = ThrusterVector::Constant(-39.9);
      ThrusterVector hi = ThrusterVector::Constant(51.5);
      if (layout_case % 2 == 1) {
        lo = lo.cwiseMax(prev - ThrusterVector::Constant(4.0));
        hi = hi.cwiseMin(prev + ThrusterVector::Constant(4.0));
      }
      for (int i = 0; i < 8; ++i) {
        if (!inMask(enabled, i)) {
          lo(i) = 0.0;
          hi(i) = 0.0;
        }
      }
      const Vector6 tau_r = b * (p * tau);
      const ThrusterVector f_u = p * tau;
      const int iterations = 1 + k % 8;
      const ThrusterVector ref = redistribute(b, isw, enabled, iterations, tau_r, f_u, lo, hi);
      const ThrusterVector got = cache.redistribute(b, isw, enabled, iterations, tau_r, f_u, lo, hi);
      ASSERT_TRUE(sameBits(got, ref)) << "layout " << layout_case << " k " << k << "\n"
                                      << got.transpose() << "\n"
                                      << ref.transpose();
      prev = ref;
      ++cases;
    }
    EXPECT_GT(cache.hits(), cache.misses()) << layout_case;
  }
  EXPECT_GE(cases, 20000);
}

}  // namespace
}  // namespace auv::core
