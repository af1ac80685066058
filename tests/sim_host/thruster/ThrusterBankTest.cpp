// ThrusterBankTest.cpp — the bank of thruster models turns allocator commands into the wrench the allocator
// intended (τ = B·T after the dynamics settle), handles per-thruster commands and fails safe as a whole.
#include "sim_host/thruster/ThrusterBank.hpp"

#include <gtest/gtest.h>

#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "sim_host/plant/BlueRov2HeavyLayout.hpp"

namespace auv::sim {
namespace {

constexpr Scalar kDt = 1e-3;  //!< [s]

TEST(ThrusterBank, SettledWrenchEqualsEffectivenessTimesRequestedThrust) {
  const core::ThrusterLayout layout = blueRov2HeavyLayout();
  const core::EffectivenessMatrix b = core::buildEffectiveness(layout);
  core::ThrusterVector requested;
  requested << 5.0, -3.0, 12.0, -20.0, 1.5, -0.5, 8.0, -8.0;
  core::ThrusterVector commands = core::ThrusterVector::Zero();
  for (int i = 0; i < layout.count; ++i) {
    commands[i] = core::thrustToCommand(layout.thrusters[static_cast<std::size_t>(i)], requested[i]);
  }
  for (const ThrusterDynamics d :
       {ThrusterDynamics::kStatic, ThrusterDynamics::kFirstOrder, ThrusterDynamics::kThirdOrderVonBenzon}) {
    ThrusterBank bank;
    bank.init(layout, d, 0.02, 0.1);
    EXPECT_EQ(bank.count(), 8);
    for (int k = 0; k < 3000; ++k) {
      const Scalar now = static_cast<Scalar>(k) * kDt;
      bank.setCommands(commands, now);
      bank.step(now, kDt);
    }
    EXPECT_LT((bank.thrusts() - requested).norm(), 1e-9);
    const core::Vector6 tau = bank.wrench(b);
    EXPECT_LT((tau - b * requested).norm(), 1e-9);
  }
}

TEST(ThrusterBank, PerThrusterCommandsAndTimeout) {
  const core::ThrusterLayout layout = blueRov2HeavyLayout();
  ThrusterBank bank;
  bank.init(layout, ThrusterDynamics::kStatic, 0.0, 0.05);
  bank.setCommand(2, 0.5, 0.0);
  bank.setCommand(-1, 0.5, 0.0);  // ignored
  bank.setCommand(8, 0.5, 0.0);   // ignored (count = 8)
  const core::ThrusterVector& t = bank.step(0.0, kDt);
  for (int i = 0; i < 8; ++i) {
    if (i == 2) {
      EXPECT_NEAR(t[i], core::commandToThrust(layout.thrusters[2], 0.5), 1e-12);
    } else {
      EXPECT_EQ(t[i], 0.0) << "thruster " << i;
    }
  }
  // No fresh command for longer than 50 ms: every thruster gives zero thrust.
  EXPECT_NE(bank.step(0.05, kDt)[2], 0.0);
  EXPECT_EQ(bank.step(0.051, kDt)[2], 0.0);
  EXPECT_EQ(bank.wrench(core::buildEffectiveness(layout)).norm(), 0.0);
}

TEST(ThrusterBank, ThrustersBeyondCountStayZero) {
  core::ThrusterLayout layout = blueRov2HeavyLayout();
  layout.count = 4;
  ThrusterBank bank;
  bank.init(layout, ThrusterDynamics::kStatic, 0.0, 1.0);
  bank.setCommands(core::ThrusterVector::Constant(0.8), 0.0);
  const core::ThrusterVector& t = bank.step(0.0, kDt);
  EXPECT_GT(t.head<4>().minCoeff(), 0.0);
  EXPECT_EQ(t.tail<4>().norm(), 0.0);
}

}  // namespace
}  // namespace auv::sim
