// TrajectoryConfigTest.cpp — the shipped trajectories load, the paper square wave equals
// paperSquareWaveDefaults() (core/reference/ReferenceParams.hpp), and mode-dependent sections behave.
#include "config/TrajectoryConfig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "ConfigTestSupport.hpp"

namespace auv::config {
namespace {

using test::configPath;
using test::describe;
using test::hasError;

TEST(TrajectoryConfig, PaperSquareFileEqualsPaperSquareWaveDefaults) {
  const Loaded<core::ReferenceParams> l = loadTrajectory(configPath("trajectories/npsauv_paper_square.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::ReferenceParams& p = *l.value;
  const core::ReferenceParams d = core::paperSquareWaveDefaults();
  EXPECT_EQ(p.mode, core::ReferenceMode::kSquareWave);
  EXPECT_EQ(p.mode, d.mode);
  for (int i = 0; i < core::kDof; ++i) {
    EXPECT_DOUBLE_EQ(p.square.amplitude(i), d.square.amplitude(i)) << i;
    EXPECT_EQ(p.square.period_s(i), d.square.period_s(i)) << i;
    EXPECT_EQ(p.square.phase_s(i), d.square.phase_s(i)) << i;
    EXPECT_EQ(p.square.offset(i), d.square.offset(i)) << i;
    EXPECT_EQ(p.filter.bandwidth_rad_s(i), d.filter.bandwidth_rad_s(i)) << i;
  }
  EXPECT_EQ(p.dt_s, d.dt_s);
  // The values the thruster sizing (config/vehicles/npsauv_thrusters.toml) was derived from.
  EXPECT_EQ(p.square.amplitude(core::kX), 2.0);
  EXPECT_DOUBLE_EQ(p.square.amplitude(core::kYaw), 10.0 * std::numbers::pi / 180.0);
}

TEST(TrajectoryConfig, HoldFileLoads) {
  const Loaded<core::ReferenceParams> l = loadTrajectory(configPath("trajectories/hold.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->mode, core::ReferenceMode::kHold);
  EXPECT_EQ(l.value->hold_eta, core::Vector6::Zero());
}

TEST(TrajectoryConfig, WaypointBoxLoadsAllPointsInOrder) {
  const Loaded<core::ReferenceParams> l = loadTrajectory(configPath("trajectories/waypoints_box.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::WaypointListParams& w = l.value->waypoints;
  EXPECT_EQ(l.value->mode, core::ReferenceMode::kWaypoints);
  ASSERT_EQ(w.count, 6);
  EXPECT_TRUE(w.loop);
  EXPECT_EQ(w.points[1].eta(core::kX), 4.0);
  EXPECT_EQ(w.points[3].eta(core::kY), 4.0);
  EXPECT_DOUBLE_EQ(w.points[2].eta(core::kYaw), std::numbers::pi / 2.0);
  for (int i = 0; i < w.count; ++i) {
    EXPECT_EQ(w.points[static_cast<std::size_t>(i)].dwell_s, 30.0);
    EXPECT_EQ(w.points[static_cast<std::size_t>(i)].eta(core::kZ), 2.0);
  }
}

TEST(TrajectoryConfig, BlueRovSquareLoadsWithSmallerAmplitudes) {
  const Loaded<core::ReferenceParams> l = loadTrajectory(configPath("trajectories/bluerov2_square.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->square.amplitude(core::kX), 0.5);
  EXPECT_DOUBLE_EQ(l.value->square.amplitude(core::kYaw), 15.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(l.value->filter.bandwidth_rad_s, core::Vector6::Constant(1.0));
}

TEST(TrajectoryConfig, OtherModesSectionsAreOptionalButValidated) {
  // hold mode with a square_wave section present: fine; with a broken one: an error.
  const std::string base =
      "mode = \"hold\"\n[filter]\nbandwidth_rad_s = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n[hold]\n"
      "eta = [1.0, 2.0, 3.0, 0.0, 0.1, 0.2]\n";
  const std::string ok_text = base +
                              "[square_wave]\namplitude = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]\n"
                              "period_s = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]\n";
  const Loaded<core::ReferenceParams> ok = loadTrajectory(test::writeTemp("hold_with_square.toml", ok_text));
  ASSERT_TRUE(ok.ok()) << describe(ok.errors);
  EXPECT_EQ(ok.value->hold_eta(core::kZ), 3.0);
  EXPECT_EQ(ok.value->square.phase_s, core::Vector6::Zero());  // optional, default

  const std::string bad_path = test::writeTemp("hold_with_bad_square.toml", base + "[square_wave]\n");
  const Loaded<core::ReferenceParams> bad = loadTrajectory(bad_path);
  EXPECT_FALSE(bad.value.has_value());
  EXPECT_TRUE(hasError(bad.errors, bad_path, "square_wave.amplitude", "missing required key"))
      << describe(bad.errors);
  EXPECT_TRUE(hasError(bad.errors, bad_path, "square_wave.period_s", "missing required key"));
}

TEST(TrajectoryConfig, MisspeltModeDoesNotAlsoDemandAModeSection) {
  const std::string path = test::writeTemp(
      "bad_mode.toml", "mode = \"hover\"\n[filter]\nbandwidth_rad_s = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n");
  const Loaded<core::ReferenceParams> l = loadTrajectory(path);
  ASSERT_EQ(l.errors.size(), 1U) << describe(l.errors);
  EXPECT_TRUE(hasError(l.errors, path, "mode", "unknown value \"hover\""));
}

TEST(TrajectoryConfig, HoldPitchAtNinetyDegreesIsRefused) {
  const std::string path =
      test::writeTemp("hold_pitch.toml",
                      "mode = \"hold\"\n[filter]\nbandwidth_rad_s = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n[hold]\n"
                      "eta = [0.0, 0.0, 0.0, 0.0, 1.5707963267948966, 0.0]\n");
  const Loaded<core::ReferenceParams> l = loadTrajectory(path);
  EXPECT_FALSE(l.value.has_value());
  EXPECT_TRUE(hasError(l.errors, path, "hold.eta", "pitch (element 4) must stay inside (-pi/2, pi/2)"))
      << describe(l.errors);
}

}  // namespace
}  // namespace auv::config
