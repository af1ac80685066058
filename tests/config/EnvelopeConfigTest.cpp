// EnvelopeConfigTest.cpp — the firmware file's optional [envelope] table (FirmwareConfig.hpp, schema in
// docs/config-schema.md): absent table → envelope off (the node's supervisor configuration is the one without
// the table); absent key → that bound unchecked; a bad value names file, key and reason; the shipped vehicle
// images state bounds, the paper images do not.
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
  return test::paperFirmwareWith("envelope.toml", extra);
}

TEST(EnvelopeConfig, AbsentTableLeavesTheEnvelopeOff) {
  for (const char* f : {"firmware/npsauv_paper.toml", "firmware/npsauv_paper_literal.toml",
                        "firmware/npsauv_paper_dronecan.toml", "firmware/npsauv_paper_dronecan_fd.toml"}) {
    const Loaded<FirmwareConfig> l = loadFirmware(configPath(f));
    ASSERT_TRUE(l.ok()) << f << describe(l.errors);
    for (LoopTiming t : {LoopTiming::kFreeRunning, LoopTiming::kLockStep}) {
      const app::VehicleEnvelope& e = l.value->nodeConfig(t).supervisor.envelope;
      EXPECT_FALSE(e.enabled()) << f;
      EXPECT_EQ(e.max_roll_rad, app::VehicleEnvelope::kUnbounded);
      EXPECT_EQ(e.min_depth_m, -app::VehicleEnvelope::kUnbounded);
    }
  }
}

TEST(EnvelopeConfig, KeysReachTheSupervisorAndAnAbsentKeyIsNotChecked) {
  const Loaded<FirmwareConfig> l =
      loadFirmware(paperWith("[envelope]\nmax_roll_rad = 0.5\nmax_depth_m = 30\nmin_depth_m = -1.0\n"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const app::VehicleEnvelope& e = l.value->nodeConfig(LoopTiming::kLockStep).supervisor.envelope;
  EXPECT_TRUE(e.enabled());
  EXPECT_EQ(e.max_roll_rad, 0.5);
  EXPECT_EQ(e.max_depth_m, 30.0);
  EXPECT_EQ(e.min_depth_m, -1.0);
  EXPECT_EQ(e.max_pitch_rad, app::VehicleEnvelope::kUnbounded);
  EXPECT_EQ(e.max_speed_m_s, app::VehicleEnvelope::kUnbounded);
  EXPECT_TRUE(l.value->nodeConfig(LoopTiming::kFreeRunning).supervisor.valid());
}

struct BadValue {
  const char* body;
  const char* key;
  const char* reason;
};

TEST(EnvelopeConfig, BadValuesNameFileKeyAndReason) {
  const BadValue cases[] = {
      {"max_roll_rad = 0.0", "envelope.max_roll_rad", "must be in (0, 3.14159265], got 0"},
      {"max_roll_rad = 4.0", "envelope.max_roll_rad", "must be in (0, 3.14159265], got 4"},
      {"max_pitch_rad = -0.2", "envelope.max_pitch_rad", "must be in (0, 1.57079633], got -0.2"},
      {"max_pitch_rad = nan", "envelope.max_pitch_rad", "must be finite, got nan"},
      {"max_depth_m = inf", "envelope.max_depth_m", "must be finite, got inf"},
      {"max_depth_m = \"deep\"", "envelope.max_depth_m", "expected a number, got a string"},
      {"max_speed_m_s = 0", "envelope.max_speed_m_s", "must be in (0, 50], got 0"},
      {"max_speed_m_s = 75.0", "envelope.max_speed_m_s", "must be in (0, 50], got 75"},
      {"min_depth_m = 5.0\nmax_depth_m = 5.0", "envelope.min_depth_m", "must be less than max_depth_m = 5"},
      {"min_depth_m = 200000.0", "envelope.min_depth_m", "must be in [-100000, 100000]"},
      {"max_rol_rad = 0.5", "envelope.max_rol_rad", ""},  // unknown key
  };
  for (const BadValue& c : cases) {
    const std::string path = paperWith(std::string("[envelope]\n") + c.body + "\n");
    const Loaded<FirmwareConfig> l = loadFirmware(path);
    EXPECT_FALSE(l.ok()) << c.body;
    EXPECT_FALSE(l.value.has_value()) << c.body;
    EXPECT_TRUE(test::hasError(l.errors, path, c.key, c.reason)) << c.body << "\n" << describe(l.errors);
  }
}

TEST(EnvelopeConfig, ShippedVehicleImagesStateBounds) {
  for (const char* f : {"firmware/npsauv_vehicle.toml", "firmware/bluerov2_heavy.toml"}) {
    const Loaded<FirmwareConfig> l = loadFirmware(configPath(f));
    ASSERT_TRUE(l.ok()) << f << describe(l.errors);
    const app::VehicleEnvelope& e = l.value->envelope;
    EXPECT_TRUE(e.enabled()) << f;
    EXPECT_LT(e.max_roll_rad, 1.0) << f;
    EXPECT_LT(e.max_pitch_rad, 1.0) << f;
    EXPECT_LT(e.max_speed_m_s, 5.0) << f;
    EXPECT_LE(e.max_depth_m, 100.0) << f;
  }
}

}  // namespace
}  // namespace auv::config
