// VehicleConfigTest.cpp — the configurations that would fly (config/firmware/npsauv_vehicle.toml and
// bluerov2_heavy.toml) under what a real vehicle meets: thruster lag, current and navigation error. On a
// shortened run each asserts what a vehicle needs: the NN better than PD-only in every DOF and in the second
// half alone, the thrusters rarely at their thrust limit (< 2 % of the time) or rate limit (< 5 %), the
// weights bounded (no growth between the halves), no fault. The full one-hour figures are in
// config/scenarios/RESULTS.md.
#include <gtest/gtest.h>

#include <string>

#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "tests/sim_host/offline/CsvTestSupport.hpp"

namespace auv::sim {
namespace {

const std::string kConfig = AUV_CONFIG_DIR;
using testing::loadOrDie;

/// What a vehicle-ready run must show. `against_truth`: also compare the error against the true state
/// (with navigation error, that part is the same for both controllers and can hide the NN's gain).
void expectVehicleReady(const Scenario& sc, bool against_truth) {
  const OfflineRunResult nn = runOffline(sc, ControllerKind::kNn, "");
  const OfflineRunResult pd = runOffline(sc, ControllerKind::kPd, "");
  ASSERT_TRUE(nn.ok) << nn.error;
  ASSERT_TRUE(pd.ok) << pd.error;
  ASSERT_FALSE(nn.divergence.diverged());
  ASSERT_FALSE(pd.divergence.diverged());
  const RunMetrics& n = nn.metrics;
  const RunMetrics& p = pd.metrics;
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_LT(n.rms_nav[k], p.rms_nav[k]) << sc.name << " DOF " << k;
    EXPECT_LT(n.rms_nav_second[k], p.rms_nav_second[k]) << sc.name << " DOF " << k << ", 2nd half";
    if (against_truth) {
      EXPECT_LT(n.rms[k], p.rms[k]) << sc.name << " DOF " << k << " (true state)";
    }
  }
  for (const RunMetrics* m : {&n, &p}) {
    EXPECT_LT(m->thrust_limit_fraction, 0.02) << sc.name;
    EXPECT_LT(m->rate_limit_fraction, 0.05) << sc.name;
    EXPECT_EQ(m->fault_ticks, 0U) << sc.name;
  }
  EXPECT_LE(n.z_norm_max_second, 1.01 * n.z_norm_max_first) << sc.name;
  EXPECT_EQ(nn.node_fault_ticks, 0U);
  EXPECT_EQ(nn.final_state, app::SupervisorState::kArmed);
}

TEST(VehicleConfigTest, NpsAuvVehicleFliesThroughCurrentAndNavigationError) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_vehicle_current_noise.toml");
  ASSERT_EQ(sc.thruster_dynamics, ThrusterDynamics::kFirstOrder);
  ASSERT_DOUBLE_EQ(sc.thruster_time_constant_s, 0.1);
  ASSERT_TRUE(sc.current_enabled);
  ASSERT_GT(sc.noise.eta_drift_sigma.maxCoeff(), 0.0);
  sc.duration_s = 300.0;  // both sway edges at ω = 0.3 rad/s, the roll-critical manoeuvre in the current
  expectVehicleReady(sc, true);
}

TEST(VehicleConfigTest, BlueRov2HeavyFliesThroughCurrentAndNavigationError) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_current_noise.toml");
  ASSERT_EQ(sc.thruster_dynamics, ThrusterDynamics::kThirdOrderVonBenzon);
  ASSERT_TRUE(sc.current_enabled);
  sc.duration_s = 150.0;
  expectVehicleReady(sc, true);
}

class VehicleLagTest : public ::testing::TestWithParam<double> {};

// The table: with the paper's gains the NN sat at a limit 95–99.9 % of the time for these lags.
TEST_P(VehicleLagTest, NpsAuvVehicleGainsBeatPdWithinTheLimitsAtThisThrusterLag) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_vehicle_lag.toml");
  sc.thruster_time_constant_s = GetParam();
  sc.duration_s = 200.0;
  expectVehicleReady(sc, true);
}

INSTANTIATE_TEST_SUITE_P(Lags, VehicleLagTest, ::testing::Values(0.02, 0.05, 0.1));

}  // namespace
}  // namespace auv::sim
