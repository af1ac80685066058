// RunRecorderTest.cpp — the run metrics that tell a vehicle-ready configuration from one that chatters:
// time at a thrust limit and at a rate limit counted apart, the RMS thrust rate, and the error against the
// navigation solution next to the error against the true state.
#include "sim_host/offline/RunRecorder.hpp"

#include <gtest/gtest.h>

namespace auv::sim {
namespace {

constexpr double kDt = 0.001;  // [s]

core::ThrusterLayout twoThrusters() {
  core::ThrusterLayout l;
  l.count = 2;
  for (int i = 0; i < 2; ++i) {
    core::ThrusterParams& t = l.thrusters[static_cast<std::size_t>(i)];
    t.max_forward_thrust_n = 100.0;
    t.max_reverse_thrust_n = 80.0;
    t.rate_limit_n_per_s = 10000.0;  // 10 N per 1 ms tick
  }
  return l;
}

core::CoreOutput withThrust(double f0, double f1) {
  core::CoreOutput o;
  o.allocation.thrust_n[0] = f0;
  o.allocation.thrust_n[1] = f1;
  return o;
}

TEST(RunRecorderTest, ThrustAndRateLimitsAreCountedApartAndTheThrustRateIsItsRms) {
  RunRecorder rec("", twoThrusters(), kDt, 0.0, 0.007, 1.0);
  const core::Vector6 z = core::Vector6::Zero();
  const core::ThrusterVector f = core::ThrusterVector::Zero();
  rec.add(0, withThrust(0.0, 0.0), z, z, f, z);     // start
  rec.add(1, withThrust(5.0, 0.0), z, z, f, z);     // inside both: +5 N in a tick
  rec.add(2, withThrust(15.0, 0.0), z, z, f, z);    // +10 N = the whole rate window
  rec.add(3, withThrust(15.0, 0.0), z, z, f, z);    // still
  rec.add(4, withThrust(15.0, -80.0), z, z, f, z);  // reverse limit reached by a jump: both limits
  rec.add(5, withThrust(15.0, -80.0), z, z, f, z);  // held at the reverse limit: thrust limit only
  rec.add(6, withThrust(15.0, -80.0), z, z, f, z);  // still held: thrust limit only
  const RunMetrics m = rec.finish();
  ASSERT_EQ(m.samples, 7U);
  EXPECT_DOUBLE_EQ(m.thrust_limit_fraction, 3.0 / 7.0);  // ticks 4, 5, 6
  EXPECT_DOUBLE_EQ(m.rate_limit_fraction, 2.0 / 7.0);    // ticks 2, 4
  // (f_k − f_{k−1})/dt over 7 ticks × 2 thrusters: 5e3, 1e4 and 8e4 N/s once each.
  const double expected = std::sqrt((5e3 * 5e3 + 1e4 * 1e4 + 8e4 * 8e4) / 14.0);
  EXPECT_NEAR(m.thrust_rate_rms_n_per_s, expected, 1e-9 * expected);
}

TEST(RunRecorderTest, TheErrorAgainstNavigationLeavesTheNavigationErrorOut) {
  RunRecorder rec("", twoThrusters(), kDt, 0.0, 0.004, 1.0);
  const core::ThrusterVector f = core::ThrusterVector::Zero();
  core::Vector6 truth = core::Vector6::Zero();
  truth[0] = 0.03;  // the vehicle is 3 cm off the reference (ηd = 0) ...
  core::Vector6 nav = core::Vector6::Zero();
  nav[0] = 0.01;  // ... and the navigation solution says 1 cm
  for (std::uint64_t k = 0; k < 4; ++k) {
    rec.add(k, core::CoreOutput{}, truth, core::Vector6::Zero(), f, nav);
  }
  const RunMetrics m = rec.finish();
  EXPECT_NEAR(m.rms[0], 0.03, 1e-15);
  EXPECT_NEAR(m.rms_nav[0], 0.01, 1e-15);
  EXPECT_NEAR(m.rms_nav_first[0], 0.01, 1e-15);
  EXPECT_NEAR(m.rms_nav_second[0], 0.01, 1e-15);
}

TEST(RunRecorderTest, WindowsSplitTheRunAfterTheTransientWithTheirOwnRms) {
  // 10 ticks, transient 2 ticks, windows of 3 ticks: [2, 5), [5, 8), [8, 10).
  RunRecorder rec("", twoThrusters(), kDt, 0.002, 0.010, 1.0);
  rec.setWindow(0.003, 0.010);
  const core::ThrusterVector f = core::ThrusterVector::Zero();
  for (std::uint64_t k = 0; k < 10; ++k) {
    core::Vector6 truth = core::Vector6::Zero();
    truth[1] = 0.001 * static_cast<double>(k);  // error grows with the tick
    core::CoreOutput o;
    o.control.w_norm = static_cast<double>(k);
    rec.add(k, o, truth, core::Vector6::Zero(), f, truth);
  }
  const RunMetrics m = rec.finish();
  ASSERT_EQ(m.windows.size(), 3U);
  EXPECT_EQ(m.windows[0].samples, 3U);
  EXPECT_EQ(m.windows[1].samples, 3U);
  EXPECT_EQ(m.windows[2].samples, 2U);
  EXPECT_NEAR(m.windows[0].t_start_s, 0.002, 1e-15);
  EXPECT_NEAR(m.windows[2].t_start_s, 0.008, 1e-15);
  EXPECT_NEAR(m.windows[1].rms[1], std::sqrt((25e-6 + 36e-6 + 49e-6) / 3.0), 1e-15);  // ticks 5, 6, 7
  EXPECT_NEAR(m.windows[2].rms_nav[1], std::sqrt((64e-6 + 81e-6) / 2.0), 1e-15);
  EXPECT_DOUBLE_EQ(m.windows[0].z_norm_max, 4.0);  // ticks 2–4
  EXPECT_DOUBLE_EQ(m.windows[2].z_norm_max, 9.0);
  EXPECT_EQ(m.windows[1].nonfinite, 0U);
  EXPECT_GT(m.windows[2].rss_kib, 0);  // /proc/self/statm on the Linux hosts the simulator runs on
}

}  // namespace
}  // namespace auv::sim
