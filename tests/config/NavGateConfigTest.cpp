// NavGateConfigTest.cpp — the firmware file's optional [navigation] table (FirmwareConfig.hpp, schema in
// docs/config-schema.md): absent table → gate off (the node's configuration is the one without the table);
// absent key → that rule unchecked; a bad value names file, key and reason; the shipped vehicle images state
// bounds, the paper images do not.
#include <gtest/gtest.h>

#include <string>

#include "ConfigTestSupport.hpp"
#include "config/FirmwareConfig.hpp"

namespace auv::config {
namespace {
using test::configPath;
using test::describe;

/// npsauv_paper.toml plus `extra` (ConfigTestSupport.hpp).
std::string paperWith(const std::string& extra) {
  return test::paperFirmwareWith("navigation.toml", extra);
}

TEST(NavGateConfig, AbsentTableLeavesTheGateOff) {
  for (const char* f : {"firmware/npsauv_paper.toml", "firmware/npsauv_paper_literal.toml",
                        "firmware/npsauv_paper_dronecan.toml", "firmware/npsauv_paper_dronecan_fd.toml"}) {
    const Loaded<FirmwareConfig> l = loadFirmware(configPath(f));
    ASSERT_TRUE(l.ok()) << f << describe(l.errors);
    for (LoopTiming t : {LoopTiming::kFreeRunning, LoopTiming::kLockStep}) {
      const app::NavGateConfig& g = l.value->nodeConfig(t).nav_gate;
      EXPECT_FALSE(g.enabled()) << f;
      EXPECT_EQ(g.max_position_step_m, app::NavGateConfig::kUnbounded);
      EXPECT_EQ(g.frozen_samples, 0U);
    }
  }
}

TEST(NavGateConfig, KeysReachTheNodeAndAnAbsentKeyIsNotChecked) {
  const Loaded<FirmwareConfig> l =
      loadFirmware(paperWith("[navigation]\nmax_position_step_m = 0.02\nfrozen_samples = 250\n"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const app::NavGateConfig& g = l.value->nodeConfig(LoopTiming::kLockStep).nav_gate;
  EXPECT_TRUE(g.enabled());
  EXPECT_TRUE(g.valid());
  EXPECT_EQ(g.max_position_step_m, 0.02);
  EXPECT_EQ(g.frozen_samples, 250U);
  EXPECT_EQ(g.max_attitude_step_rad, app::NavGateConfig::kUnbounded);
  EXPECT_EQ(g.max_velocity_step_m_s, app::NavGateConfig::kUnbounded);
  EXPECT_EQ(g.max_position_residual_m, app::NavGateConfig::kUnbounded);
}

struct BadValue {
  const char* body;
  const char* key;
  const char* reason;
};

TEST(NavGateConfig, BadValuesNameFileKeyAndReason) {
  const BadValue cases[] = {
      {"max_position_step_m = 0.0", "navigation.max_position_step_m", "must be in (0, 100000], got 0"},
      {"max_position_step_m = -0.01", "navigation.max_position_step_m", "must be in (0, 100000], got -0.01"},
      {"max_attitude_step_rad = 4.0", "navigation.max_attitude_step_rad",
       "must be in (0, 3.14159265], got 4"},
      {"max_velocity_step_m_s = nan", "navigation.max_velocity_step_m_s", "must be finite, got nan"},
      {"max_velocity_step_m_s = 60", "navigation.max_velocity_step_m_s", "must be in (0, 50], got 60"},
      {"max_position_residual_m = inf", "navigation.max_position_residual_m", "must be finite, got inf"},
      {"max_position_residual_m = \"1 cm\"", "navigation.max_position_residual_m",
       "expected a number, got a string"},
      {"frozen_samples = 1", "navigation.frozen_samples", "must be in [2, 1000000], got 1"},
      {"frozen_samples = 2.5", "navigation.frozen_samples", ""},
      {"max_jump_m = 0.5", "navigation.max_jump_m", ""},  // unknown key
  };
  for (const BadValue& c : cases) {
    const std::string path = paperWith(std::string("[navigation]\n") + c.body + "\n");
    const Loaded<FirmwareConfig> l = loadFirmware(path);
    EXPECT_FALSE(l.ok()) << c.body;
    EXPECT_FALSE(l.value.has_value()) << c.body;
    EXPECT_TRUE(test::hasError(l.errors, path, c.key, c.reason)) << c.body << "\n" << describe(l.errors);
  }
}

TEST(NavGateConfig, ShippedVehicleImagesStateEveryRule) {
  for (const char* f : {"firmware/npsauv_vehicle.toml", "firmware/bluerov2_heavy.toml"}) {
    const Loaded<FirmwareConfig> l = loadFirmware(configPath(f));
    ASSERT_TRUE(l.ok()) << f << describe(l.errors);
    const app::NavGateConfig& g = l.value->nav_gate;
    EXPECT_TRUE(g.valid()) << f;
    EXPECT_LT(g.max_position_step_m, 0.1) << f;
    EXPECT_LT(g.max_attitude_step_rad, 0.1) << f;
    EXPECT_LE(g.max_velocity_step_m_s, 0.1) << f;
    EXPECT_LT(g.max_position_residual_m, 0.1) << f;
    EXPECT_GE(g.frozen_samples, 2U) << f;
    EXPECT_LE(g.frozen_samples, 1000U) << f;
  }
}

}  // namespace
}  // namespace auv::config
