// NavPlausibilityTest.cpp — the navigation plausibility gate on its own (app/NavPlausibility.hpp): each rule
// at its bound and just beyond it, the yaw wrap through ±π, the scaling with the samples since the
// reference, seeding (first sample, after reseed()), the frozen detector with N−1 and N identical
// samples, resends, and the configuration checks.
#include "app/NavPlausibility.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <numbers>

#include "core/Kinematics.hpp"

namespace auv::app {
namespace {

constexpr std::uint64_t kPeriodNs = 1'000'000U;  // 1 kHz
constexpr std::uint64_t kStaleNs = 20'000'000U;  // 20 ms: the shipped nav_timeout_s
constexpr double kDt = 1e-3;                     // [s]

/// A stream of samples at 1 kHz: tick k at k ms.
struct Stream {
  explicit Stream(const NavGateConfig& c) : gate(c, kPeriodNs, kStaleNs) {}
  NavVerdict send(const core::Vector6& eta, const core::Vector6& nu) {
    const NavVerdict v = gate.check(eta, nu, tick);
    ++tick;
    return v;
  }
  NavPlausibility gate;
  std::uint32_t tick = 0U;
};

core::Vector6 pose(double x, double yaw = 0.0) {
  core::Vector6 eta = core::Vector6::Zero();
  eta(0) = x;
  eta(5) = yaw;
  return eta;
}

/// A sample that differs from the one before in the last bit of z, so the frozen detector never fires.
core::Vector6 jitter(core::Vector6 eta, std::uint32_t k) {
  eta(2) = 1e-9 * static_cast<double>(k % 7U);
  return eta;
}

TEST(NavPlausibility, OffByDefaultAndValid) {
  const NavGateConfig c{};
  EXPECT_FALSE(c.enabled());
  EXPECT_TRUE(c.valid());
  NavGateConfig f{};
  f.frozen_samples = 5U;
  EXPECT_TRUE(f.enabled());
}

TEST(NavPlausibility, InvalidConfigurations) {
  NavGateConfig c{};
  c.max_position_step_m = 0.0;
  EXPECT_FALSE(c.valid());
  c = NavGateConfig{};
  c.max_velocity_step_m_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.valid());
  c = NavGateConfig{};
  c.frozen_samples = 1U;  // would reject every sample after the first
  EXPECT_FALSE(c.valid());
  // An invalid gate rejects everything (never a silent pass).
  c.max_position_step_m = 0.01;
  NavPlausibility gate(c, kPeriodNs, kStaleNs);
  EXPECT_EQ(gate.check(pose(0.0), core::Vector6::Zero(), 0U), NavVerdict::kRejectedConfig);
  EXPECT_EQ(gate.counters().config, 1U);
}

TEST(NavPlausibility, FirstSampleSeedsWhateverItIs) {
  NavGateConfig c{};
  c.max_position_step_m = 0.01;
  Stream s(c);
  EXPECT_EQ(s.send(pose(1234.5), core::Vector6::Zero()), NavVerdict::kSeeded);
  EXPECT_EQ(s.gate.counters().seeded, 1U);
  EXPECT_EQ(s.gate.counters().rejected(), 0U);
}

TEST(NavPlausibility, PositionJumpAtAndBeyondTheBound) {
  NavGateConfig c{};
  c.max_position_step_m = 0.01;  // [m] per sample
  Stream s(c);
  EXPECT_EQ(s.send(pose(0.0), core::Vector6::Zero()), NavVerdict::kSeeded);
  EXPECT_EQ(s.send(pose(0.0099), core::Vector6::Zero()), NavVerdict::kAccepted);
  EXPECT_EQ(s.send(pose(0.0099 + 0.0102), core::Vector6::Zero()), NavVerdict::kPositionJump);
  EXPECT_EQ(s.gate.counters().position_jump, 1U);
  // The reference stayed at 0.0099 (tick 1); two samples later 0.0099 + 0.0195 < 2 · 0.01 is accepted: the
  // bound scales with the samples since the reference.
  EXPECT_EQ(s.send(pose(0.0099 + 0.0195), core::Vector6::Zero()), NavVerdict::kAccepted);
  // A 1 m reset is rejected sample after sample (it never fits n · 1 cm within the 20 ms stale window).
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(s.send(pose(1.0), core::Vector6::Zero()), NavVerdict::kPositionJump) << i;
  }
}

TEST(NavPlausibility, YawThroughPlusMinusPiIsNotAJump) {
  NavGateConfig c{};
  c.max_attitude_step_rad = 0.01;  // [rad] per sample
  Stream s(c);
  constexpr double kPi = std::numbers::pi;
  EXPECT_EQ(s.send(pose(0.0, kPi - 0.002), core::Vector6::Zero()), NavVerdict::kSeeded);
  // +π − 0.002 → −π + 0.002 (the wire wraps yaw to (−π, π]): a step of 0.004 rad, not 2π − 0.004.
  EXPECT_EQ(s.send(jitter(pose(0.0, -kPi + 0.002), 1U), core::Vector6::Zero()), NavVerdict::kAccepted);
  EXPECT_EQ(s.send(jitter(pose(0.0, kPi - 0.001), 2U), core::Vector6::Zero()), NavVerdict::kAccepted);
  EXPECT_EQ(s.send(jitter(pose(0.0, kPi), 3U), core::Vector6::Zero()), NavVerdict::kAccepted);
  // A real attitude jump is still one: 0.02 rad in one sample, and a roll step too.
  EXPECT_EQ(s.send(jitter(pose(0.0, -kPi + 0.02), 4U), core::Vector6::Zero()), NavVerdict::kAttitudeJump);
  core::Vector6 rolled = pose(0.0, kPi);
  rolled(3) = 0.05;
  EXPECT_EQ(s.send(rolled, core::Vector6::Zero()), NavVerdict::kAttitudeJump);
  EXPECT_EQ(s.gate.counters().attitude_jump, 2U);
  EXPECT_LT(s.gate.worst().attitude_step_rad, 0.011);
}

TEST(NavPlausibility, VelocityChangeAtAndBeyondTheBound) {
  NavGateConfig c{};
  c.max_velocity_step_m_s = 0.05;  // [m/s] per sample
  Stream s(c);
  core::Vector6 nu = core::Vector6::Zero();
  EXPECT_EQ(s.send(pose(0.0), nu), NavVerdict::kSeeded);
  nu(0) = 0.049;
  EXPECT_EQ(s.send(pose(0.0), nu), NavVerdict::kAccepted);
  nu(0) = 0.049 + 0.03;
  nu(1) = 0.04;  // ‖(0.03, 0.04)‖ = 0.05: at the bound, inclusive
  EXPECT_EQ(s.send(pose(0.0), nu), NavVerdict::kAccepted);
  nu(2) = 0.051;
  EXPECT_EQ(s.send(pose(0.0), nu), NavVerdict::kVelocityJump);
  EXPECT_EQ(s.gate.counters().velocity_jump, 1U);
}

TEST(NavPlausibility, PositionChangeMustMatchTheVelocityInNed) {
  NavGateConfig c{};
  c.max_position_residual_m = 0.0005;  // [m] per sample
  Stream s(c);
  // Heading east (ψ = π/2) at 2 m/s surge: the position moves 2 mm per sample along +y, not +x.
  core::Vector6 nu = core::Vector6::Zero();
  nu(0) = 2.0;
  const double yaw = std::numbers::pi / 2.0;
  core::Vector6 eta = pose(0.0, yaw);
  EXPECT_EQ(s.send(eta, nu), NavVerdict::kSeeded);
  for (int i = 0; i < 5; ++i) {
    eta(1) += 2.0 * kDt;
    EXPECT_EQ(s.send(eta, nu), NavVerdict::kAccepted) << i;
  }
  // The same 2 mm along +x: residual ‖(0.002, −0.002)‖ = 2.8 mm > 0.5 mm.
  core::Vector6 wrong = eta;
  wrong(0) += 2.0 * kDt;
  EXPECT_EQ(s.send(wrong, nu), NavVerdict::kInconsistent);
  // A velocity that the position does not confirm: the vehicle stands still but reports 2 m/s.
  EXPECT_EQ(s.send(eta, nu), NavVerdict::kInconsistent);
  EXPECT_EQ(s.gate.counters().inconsistent, 2U);
}

TEST(NavPlausibility, FrozenAfterNIdenticalSamplesNotNMinusOne) {
  constexpr std::uint32_t kN = 5U;
  NavGateConfig c{};
  c.frozen_samples = kN;
  {
    Stream s(c);
    for (std::uint32_t i = 0; i + 1U < kN; ++i) {  // N − 1 identical samples: all pass
      EXPECT_TRUE(passes(s.send(pose(1.0), core::Vector6::Zero()))) << i;
    }
    EXPECT_TRUE(passes(s.send(pose(1.1), core::Vector6::Zero()))) << "a change restarts the run";
    EXPECT_EQ(s.gate.counters().frozen, 0U);
  }
  Stream s(c);
  for (std::uint32_t i = 0; i + 1U < kN; ++i) {
    EXPECT_TRUE(passes(s.send(pose(1.0), core::Vector6::Zero()))) << i;
  }
  EXPECT_EQ(s.send(pose(1.0), core::Vector6::Zero()), NavVerdict::kFrozen) << "the N-th identical sample";
  EXPECT_EQ(s.send(pose(1.0), core::Vector6::Zero()), NavVerdict::kFrozen) << "and every one after it";
  EXPECT_EQ(s.gate.counters().frozen, 2U);
  EXPECT_EQ(s.gate.worst().identical_run, kN + 1U);
  // A frozen source stays rejected after a re-seed (the detector runs on every sample, seeds or not).
  s.gate.reseed();
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(s.send(pose(1.0), core::Vector6::Zero()), NavVerdict::kFrozen) << i;
  }
  EXPECT_TRUE(passes(s.send(pose(1.0001), core::Vector6::Zero()))) << "live again";
}

TEST(NavPlausibility, AResendOfOneTickIsNotFrozen) {
  NavGateConfig c{};
  c.frozen_samples = 3U;
  NavPlausibility gate(c, kPeriodNs, kStaleNs);
  EXPECT_TRUE(passes(gate.check(pose(1.0), core::Vector6::Zero(), 7U)));
  for (int i = 0; i < 10; ++i) {  // the lock-step republish: the same tick, the same bytes
    EXPECT_TRUE(passes(gate.check(pose(1.0), core::Vector6::Zero(), 7U))) << i;
  }
  EXPECT_EQ(gate.counters().frozen, 0U);
}

TEST(NavPlausibility, ARejectedResetStaysRejectedUntilReseeded) {
  NavGateConfig c{};
  c.max_position_step_m = 0.01;
  NavPlausibility gate(c, kPeriodNs, kStaleNs);
  EXPECT_EQ(gate.check(pose(0.0), core::Vector6::Zero(), 0U), NavVerdict::kSeeded);
  // A reset to 5 m that persists: rejected sample after sample (the gate has no clock of its own) ...
  std::uint32_t k = 1U;
  for (; k <= 40U; ++k) {
    EXPECT_EQ(gate.check(jitter(pose(5.0), k), core::Vector6::Zero(), k), NavVerdict::kPositionJump) << k;
  }
  // ... until navigation is stale and the node re-seeds it: the next sample is the new reference.
  gate.reseed();
  EXPECT_EQ(gate.check(jitter(pose(5.0), k), core::Vector6::Zero(), k), NavVerdict::kSeeded);
  ++k;
  EXPECT_EQ(gate.check(jitter(pose(5.001), k), core::Vector6::Zero(), k), NavVerdict::kAccepted);
  EXPECT_EQ(gate.counters().seeded, 2U);
  EXPECT_EQ(gate.counters().position_jump, 40U);
}

TEST(NavPlausibility, ATickGapWidensTheBoundsOnlyUpToTheStaleWindow) {
  NavGateConfig c{};
  c.max_position_step_m = 0.01;
  NavPlausibility gate(c, kPeriodNs, kStaleNs);
  EXPECT_EQ(gate.check(pose(0.0), core::Vector6::Zero(), 0U), NavVerdict::kSeeded);
  // Five samples lost: 4.5 cm after 5 ms is 9 mm per sample.
  EXPECT_EQ(gate.check(pose(0.045), core::Vector6::Zero(), 5U), NavVerdict::kAccepted);
  // A tick that leaps by 10⁶ (a restarted sender) within 1 ms: n is clamped to 21, so 1 m is a jump.
  EXPECT_EQ(gate.check(pose(1.045), core::Vector6::Zero(), 1'000'005U), NavVerdict::kPositionJump);
}

TEST(NavPlausibility, NaNIsRejected) {
  NavGateConfig c{};
  c.max_velocity_step_m_s = 1.0;
  Stream s(c);
  EXPECT_EQ(s.send(pose(0.0), core::Vector6::Zero()), NavVerdict::kSeeded);
  core::Vector6 nu = core::Vector6::Zero();
  nu(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(passes(s.send(pose(0.0), nu)));
}

}  // namespace
}  // namespace auv::app
