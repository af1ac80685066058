// ControlCoreTest.cpp — the whole core step: faults force exact zero commands at once, and the anti-windup
// hold (NnParams::adaptation_hold_shortfall) stops adaptation exactly while the thrusters cannot deliver the
// wrench.
#include <gtest/gtest.h>

#include <cmath>

#include "TestLayouts.hpp"
#include "core/ControlCore.hpp"

namespace auv::core {
namespace {

CoreParams paramsWithThrust(Scalar max_n, Scalar hold) {
  CoreParams p{};
  p.reference.mode = ReferenceMode::kHold;
  p.reference.hold_eta << 2.0, -1.0, 0.5, 0.0, 0.0, 0.3;  // far from the start: a large, sustained error
  p.controller.kv = Vector6::Constant(30.0);
  p.controller.adaptation_hold_shortfall = hold;
  p.thrusters = test::eightThrusterLayout(max_n, 0.8 * max_n, 0.0);
  return p;
}

TEST(ControlCoreTest, AntiWindupHoldsTheWeightsOnlyWhileTheThrustersFallShort) {
  // The reference starts at rest at the target while the vehicle sits at the origin: a large error from tick
  // 0 that 5 N thrusters cannot act on.
  const CoreParams held_params = paramsWithThrust(5.0, 0.2);
  const Vector6 target = held_params.reference.hold_eta;
  ControlCore held;
  ControlCore free;
  ASSERT_TRUE(held.init(held_params, target));
  ASSERT_TRUE(free.init(paramsWithThrust(5.0, 0.0), target));
  Measurement m;                                   // vehicle stays at the origin: the error persists
  EXPECT_FALSE(held.step(m, 0U).adaptation_held);  // tick 0 adapts: no shortfall seen yet
  static_cast<void>(free.step(m, 0U));
  const NnWMatrix w1 = held.controller().w();
  ASSERT_EQ(free.controller().w(), w1);
  int held_ticks = 0;
  for (std::uint64_t k = 1; k < 200U; ++k) {
    held_ticks += held.step(m, k).adaptation_held ? 1 : 0;
    static_cast<void>(free.step(m, k));
  }
  EXPECT_EQ(held_ticks, 199);  // every tick after the first shortfall
  EXPECT_EQ(held.controller().w(), w1);
  EXPECT_NE(free.controller().w(), w1);  // without the hold the same error winds the weights up
  const NnWMatrix w0 = NnWMatrix::Zero();

  // With thrust to spare the hold never engages and the NN adapts.
  ControlCore roomy;
  ASSERT_TRUE(roomy.init(paramsWithThrust(1e6, 0.2), Vector6::Zero()));
  for (std::uint64_t k = 0; k < 200U; ++k) {
    EXPECT_FALSE(roomy.step(m, k).adaptation_held);
  }
  EXPECT_NE(roomy.controller().w(), w0);
}

TEST(ControlCoreTest, NonFiniteMeasurementForcesExactZeroCommandsThatTick) {
  ControlCore core;
  CoreParams p = paramsWithThrust(40.0, 0.0);
  p.thrusters = test::eightThrusterLayout(40.0, 32.0, 100.0);  // a rate limit must not delay the stop
  ASSERT_TRUE(core.init(p, Vector6::Zero()));
  Measurement m;
  for (std::uint64_t k = 0; k < 50U; ++k) {
    static_cast<void>(core.step(m, k));
  }
  EXPECT_GT(core.last().allocation.command.cwiseAbs().maxCoeff(), 0.0);
  m.nu[2] = std::nan("");
  const CoreOutput& out = core.step(m, 50U);
  EXPECT_TRUE(out.safe_state);
  EXPECT_EQ(out.allocation.command, ThrusterVector::Zero());
  EXPECT_EQ(out.allocation.thrust_n, ThrusterVector::Zero());
  EXPECT_NE(out.faults & kFaultNonFiniteInput, 0U);
}

}  // namespace
}  // namespace auv::core
