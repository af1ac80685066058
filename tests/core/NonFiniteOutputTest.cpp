// NonFiniteOutputTest.cpp — ControlCore's safe state on the law's own non-finite-output fault
// (kFaultNonFiniteOutput: finite inputs, a τ that overflows), not only on a non-finite measurement
// (ControlCoreTest): the commands are exactly zero on the fault tick itself, whatever the allocator's rate
// limit would have done from the previous command, and the rate limit restarts from rest after it, with and
// without the anti-windup hold.
#include <gtest/gtest.h>

#include <cstdint>

#include "TestLayouts.hpp"
#include "core/ControlCore.hpp"

namespace auv::core {
namespace {

constexpr Scalar kRateLimitNPerS = 100.0;  // [N/s] per thruster (0.1 N per 1 ms step)

/// A held reference far from the vehicle (large, sustained commands); thrusters of max_n [N] whose rate
/// limit (kRateLimitNPerS) would take many ticks to bring a command down to zero.
CoreParams farTarget(Scalar max_n, Scalar hold) {
  CoreParams p{};
  p.reference.mode = ReferenceMode::kHold;
  p.reference.hold_eta << 2.0, -1.0, 0.5, 0.0, 0.0, 0.3;  // [m, rad]
  p.controller.kv = Vector6::Constant(30.0);
  p.controller.adaptation_hold_shortfall = hold;
  p.thrusters = test::eightThrusterLayout(max_n, 0.8 * max_n, kRateLimitNPerS);
  return p;
}

/// 50 clean steps at the origin, then one with a finite position so large that τ = Kv·r overflows, then a
/// clean one again.
void expectZeroOnTheOverflowTick(ControlCore& core, bool held) {
  Measurement m;
  for (std::uint64_t k = 0; k < 50U; ++k) {
    ASSERT_FALSE(core.step(m, k).safe_state);
  }
  ASSERT_EQ(core.last().adaptation_held, held) << "the anti-windup hold before the overflow";
  ASSERT_GT(core.last().allocation.command.cwiseAbs().maxCoeff(), 0.0) << "the thrusters were working";
  m.eta[kX] = -1e308;  // [m], finite: e = ηd − η ≈ 1e308, Kv·r = +inf
  const CoreOutput& out = core.step(m, 50U);
  EXPECT_NE(out.faults & kFaultNonFiniteOutput, 0U);
  EXPECT_EQ(out.faults & kFaultNonFiniteInput, 0U) << "the inputs were finite: the law's own fault";
  EXPECT_TRUE(out.safe_state);
  EXPECT_EQ(out.allocation.command, ThrusterVector::Zero()) << "exact zero on the fault tick";
  EXPECT_EQ(out.allocation.thrust_n, ThrusterVector::Zero());
  EXPECT_TRUE(out.control.tau_body.allFinite());

  // The thrusters were told zero: the rate limit starts again from rest, not from the pre-fault thrust
  // (which would be a jump of several newtons in one step, what the limit exists to prevent).
  m.eta[kX] = 0.0;
  const CoreOutput& next = core.step(m, 51U);
  ASSERT_FALSE(next.safe_state);
  EXPECT_LE(next.allocation.thrust_n.cwiseAbs().maxCoeff(),
            kRateLimitNPerS * core.params().controller.dt_s + 1e-12)
      << "one rate-limited step from zero [N]";
}

TEST(NonFiniteOutput, TheLawsOverflowForcesExactZeroCommandsThatTick) {
  ControlCore core;
  const CoreParams p = farTarget(40.0, 0.0);
  ASSERT_TRUE(core.init(p, p.reference.hold_eta));  // the reference rests at the target from tick 0
  expectZeroOnTheOverflowTick(core, false);
}

TEST(NonFiniteOutput, TheSameWhileTheAntiWindupHoldIsOn) {
  ControlCore core;
  const CoreParams p = farTarget(5.0, 0.2);  // 5 N thrusters fall short of the wrench: hold on
  ASSERT_TRUE(core.init(p, p.reference.hold_eta));
  expectZeroOnTheOverflowTick(core, true);
}

}  // namespace
}  // namespace auv::core
