// ControlAllocatorEquivalenceTest.cpp — ControlAllocator::allocate against the allocator as it was before the
// dual-simplex scaling and the redistribution cache (ReferenceAllocator.hpp): every field of every result
// the same, bit for bit, tick after tick — smooth, stepped and random wrenches from inside the attainable set
// to far beyond it, axis-aligned full commands on the symmetric layout, rate limits (narrow and wide),
// thrusters failing and coming back, reset(), non-finite input; BlueROV2 Heavy (T200 curves), its quadratic
// variant with reversed thrusters, and random 8-thruster geometries with random weights.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "../../support/SameBits.hpp"
#include "AllocationTestLayouts.hpp"
#include "ReferenceAllocator.hpp"
#include "core/allocation/ControlAllocator.hpp"

namespace auv::core {
namespace {

using auv::test::sameBits;

void expectSameResult(const AllocationResult& got, const AllocationResult& ref, int scenario, int tick) {
  ASSERT_TRUE(sameBits(got.thrust_n, ref.thrust_n)) << "scenario " << scenario << " tick " << tick << "\n"
                                                    << got.thrust_n.transpose() << "\n"
                                                    << ref.thrust_n.transpose();
  ASSERT_TRUE(sameBits(got.command, ref.command)) << scenario << " " << tick;
  ASSERT_TRUE(sameBits(got.achieved, ref.achieved)) << scenario << " " << tick;
  ASSERT_EQ(got.saturated, ref.saturated) << scenario << " " << tick;
  ASSERT_EQ(got.faults, ref.faults) << scenario << " " << tick;
  ASSERT_EQ(got.method, ref.method) << scenario << " " << tick;
  ASSERT_EQ(std::memcmp(&got.direction_error_rad, &ref.direction_error_rad, sizeof(Scalar)), 0)
      << scenario << " " << tick;
}

ThrusterLayout randomLayout(std::mt19937_64& rng) {
  return test::randomGeometry(test::quadraticHeavy(), rng);
}

TEST(ControlAllocatorEquivalence, EveryResultIsTheFormerAllocatorsBitForBit) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ticks = 0;
  int scaled = 0;
  for (int scenario = 0; scenario < 12; ++scenario) {
    ThrusterLayout l = scenario % 3 == 0   ? test::blueRov2Heavy()
                       : scenario % 3 == 1 ? test::quadraticHeavy()
                                           : randomLayout(rng);
    // Rate limits: none, 600 N/s (0.6 N per 1 ms tick, the BlueROV2 configuration) or 20 kN/s.
    const double rate = scenario % 4 == 0 ? 0.0 : (scenario % 4 == 1 ? 600.0 : 20000.0);
    for (int i = 0; i < 8; ++i) {
      l.thrusters[static_cast<std::size_t>(i)].rate_limit_n_per_s = rate;
    }
    AllocationParams params;
    if (scenario >= 6) {
      for (int i = 0; i < 8; ++i) {
        params.weights(i) = 0.5 + 0.5 * (u(rng) + 1.0);
      }
    }
    params.max_redistribution_iterations = scenario == 7 ? 3 : kMaxThrusters;
    ControlAllocator fast;
    test::ReferenceAllocator ref;
    const bool ok_fast = fast.init(l, params);
    ASSERT_EQ(ok_fast, ref.init(l, params)) << scenario;
    if (!ok_fast) {
      continue;
    }
    Vector6 a;
    Vector6 c;
    a << 150.0 * u(rng), 150.0 * u(rng), 150.0 * u(rng), 15.0 * u(rng), 15.0 * u(rng), 15.0 * u(rng);
    c << 150.0 * u(rng), 150.0 * u(rng), 150.0 * u(rng), 15.0 * u(rng), 15.0 * u(rng), 15.0 * u(rng);
    Vector6 step = Vector6::Zero();
    for (int k = 0; k < 3000; ++k) {
      // Faults: one thruster out from tick 700 to 1400, two from 1400 to 1600, all back after.
      if (k == 700 || k == 1400 || k == 1600) {
        const ThrusterMask out = k == 700 ? ThrusterMask{1U << 2U} : (k == 1400 ? ThrusterMask{0x11U} : 0U);
        fast.setDisabledThrusters(out);
        ref.setDisabledThrusters(out);
      }
      if (k == 2200) {
        fast.reset();
        ref.reset();
      }
      Vector6 tau = std::cos(0.002 * k) * a + std::sin(0.0031 * k) * c;  // smooth, in and out of saturation
      if (k % 400 == 0) {
        step.setZero();
        step(k / 400 % 6) = (k / 400 % 2 == 0 ? 1.0 : -1.0) * (k / 400 % 6 < 3 ? 400.0 : 40.0);
      }
      if (k % 400 < 150) {
        tau = step;  // axis-aligned full command, held (degenerate optima on the symmetric layout)
      } else if (k % 97 == 0) {
        tau << 400.0 * u(rng), 400.0 * u(rng), 400.0 * u(rng), 40.0 * u(rng), 40.0 * u(rng), 40.0 * u(rng);
      }
      if (k % 501 == 0) {
        tau(k % 6) = std::numeric_limits<double>::quiet_NaN();
      }
      const AllocationResult r_fast = fast.allocate(tau);
      const AllocationResult r_ref = ref.allocate(tau);
      expectSameResult(r_fast, r_ref, scenario, k);
      if (HasFatalFailure()) {
        return;
      }
      scaled += r_ref.method == AllocationMethod::kScaled ? 1 : 0;
      ++ticks;
    }
  }
  EXPECT_GE(ticks, 30000);
  EXPECT_GT(scaled, 3000);  // the scaling stage decided many of them
}

}  // namespace
}  // namespace auv::core
