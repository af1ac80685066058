// OfflineClosedLoopTest.cpp — the offline closed loop as a black box: the paper scenario's comparison
// (NN below PD in every DOF, bounded signals and weights), determinism (byte-identical CSV), a clean CAN path
// (no frame rejected), and bad scenarios rejected with file, key and reason before anything runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "tests/sim_host/offline/CsvTestSupport.hpp"

namespace auv::sim {
namespace {

const std::string kConfig = AUV_CONFIG_DIR;

using testing::loadOrDie;
using testing::slurp;
using testing::tempPath;

TEST(OfflineClosedLoopTest, PaperScenarioNnBeatsPdInEveryDofWithBoundedSignals) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper.toml");
  sc.duration_s = 100.0;  // covers every DOF's first edges; the full 200 s run is the committed table
  const OfflineRunResult nn = runOffline(sc, ControllerKind::kNn, "");
  const OfflineRunResult pd = runOffline(sc, ControllerKind::kPd, "");
  ASSERT_TRUE(nn.ok) << nn.error;
  ASSERT_TRUE(pd.ok) << pd.error;
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_LT(nn.metrics.rms[k], pd.metrics.rms[k]) << "DOF " << k;
    EXPECT_TRUE(std::isfinite(nn.metrics.rms[k]));
  }
  // Tracks: position errors below 1 mm, attitude below 0.01° RMS (the NavState quantum is 0.1 mm, 1e-7 rad).
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_LT(nn.metrics.rms[k], 1e-3) << "DOF " << k;
  for (std::size_t k = 3; k < 6; ++k)
    EXPECT_LT(nn.metrics.rms[k], 1.7e-4) << "DOF " << k;
  // Bounded: the weights do not grow from the first to the second half, commands stay within the thrusters.
  EXPECT_LE(nn.metrics.z_norm_max_second, 1.05 * nn.metrics.z_norm_max_first);
  EXPECT_LT(nn.metrics.max_abs_tau, 1e4);
  EXPECT_EQ(nn.metrics.fault_ticks, 0U);
  EXPECT_EQ(nn.nav_rejects, 0U);
  EXPECT_EQ(nn.cmd_rejects, 0U);
  // The firmware node ran supervised: armed once at the operator's tick, never faulted, every sample
  // answered.
  EXPECT_EQ(nn.first_step_tick, sc.armTick());
  EXPECT_EQ(nn.node_fault_ticks, 0U);
  EXPECT_EQ(nn.unanswered_ticks, 0U);
  EXPECT_EQ(nn.final_state, app::SupervisorState::kArmed);
}

TEST(OfflineClosedLoopTest, TenMinutesWithCurrentAndNoiseShowNoGrowthOfErrorOrWeights) {
  const Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper_current_noise.toml");
  ASSERT_GE(sc.duration_s, 600.0);
  ASSERT_TRUE(sc.current_enabled);
  ASSERT_GT(sc.noise.eta_sigma.maxCoeff(), 0.0);
  const OfflineRunResult nn = runOffline(sc, ControllerKind::kNn, "");
  const OfflineRunResult pd = runOffline(sc, ControllerKind::kPd, "");
  ASSERT_TRUE(nn.ok && pd.ok);
  EXPECT_LE(nn.metrics.z_norm_max_second, 1.01 * nn.metrics.z_norm_max_first);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_LE(nn.metrics.rms_second[k], nn.metrics.rms_first[k]) << "DOF " << k;
    EXPECT_LT(nn.metrics.rms_second[k], pd.metrics.rms_second[k]) << "DOF " << k;
  }
  EXPECT_EQ(nn.metrics.fault_ticks, 0U);
  EXPECT_EQ(nn.node_fault_ticks, 0U);
  EXPECT_EQ(nn.final_state, app::SupervisorState::kArmed);
}

TEST(OfflineClosedLoopTest, ComputedTorqueWithTheExactModelTracksTightly) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper.toml");
  sc.duration_s = 60.0;
  const OfflineRunResult ct = runOffline(sc, ControllerKind::kCt, "");
  ASSERT_TRUE(ct.ok) << ct.error;
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_LT(ct.metrics.rms[k], 1e-3) << "DOF " << k;
}

TEST(OfflineClosedLoopTest, TwoRunsGiveByteIdenticalCsv) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper_current_noise.toml");
  sc.duration_s = 15.0;
  sc.transient_s = 1.0;
  const std::string a = tempPath("a.csv");
  const std::string b = tempPath("b.csv");
  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, a).ok);
  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, b).ok);
  const std::string ca = slurp(a);
  const std::string cb = slurp(b);
  EXPECT_GT(ca.size(), 10000U);
  EXPECT_TRUE(ca == cb) << "CSV differs between two identical runs";
  // A different noise seed must change the file (the comparison can see a difference).
  sc.noise.seed += 1U;
  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, b).ok);
  EXPECT_FALSE(ca == slurp(b));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(OfflineClosedLoopTest, BlueRov2HeavyScenarioNnBeatsPd) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_square.toml");
  sc.duration_s = 60.0;
  const OfflineRunResult nn = runOffline(sc, ControllerKind::kNn, "");
  const OfflineRunResult pd = runOffline(sc, ControllerKind::kPd, "");
  ASSERT_TRUE(nn.ok && pd.ok);
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_LT(nn.metrics.rms[k], pd.metrics.rms[k]) << "DOF " << k;
}

struct BadScenario {
  const char* name;
  const char* text;
  const char* key;     // expected in the error's key
  const char* reason;  // expected substring of the reason
};

class BadScenarioTest : public ::testing::TestWithParam<BadScenario> {};

TEST_P(BadScenarioTest, IsRejectedWithFileKeyAndReason) {
  const BadScenario& c = GetParam();
  const std::string dir = tempPath(std::string("bad_") + c.name);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/scenario.toml";
  {
    std::ofstream f(path);
    f << c.text;
  }
  const config::Loaded<Scenario> l = loadScenario(path);
  EXPECT_FALSE(l.ok());
  bool found = false;
  for (const config::ConfigError& e : l.errors) {
    if (e.file == path && e.key.find(c.key) != std::string::npos &&
        e.reason.find(c.reason) != std::string::npos) {
      found = true;
    }
  }
  std::string all;
  for (const config::ConfigError& e : l.errors)
    all += e.message() + "\n";
  EXPECT_TRUE(found) << "expected " << c.key << " / " << c.reason << " in:\n" << all;
  std::filesystem::remove_all(dir);
}

// Paths inside point at the shipped configs so that only the scenario itself is wrong.
#define AUV_GOOD_FILES              \
  "firmware = \"" AUV_CONFIG_DIR    \
  "/firmware/npsauv_paper.toml\"\n" \
  "thrusters = \"" AUV_CONFIG_DIR "/vehicles/npsauv_thrusters.toml\"\n"
#define AUV_GOOD_HEAD "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\n" AUV_GOOD_FILES

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenarioTest,
    ::testing::Values(
        BadScenario{"missing_vehicle", "[scenario]\nname = \"x\"\nduration_s = 10.0\n" AUV_GOOD_FILES,
                    "vehicle", "missing"},
        BadScenario{"unknown_vehicle",
                    "[scenario]\nname = \"x\"\nvehicle = \"submarine\"\nduration_s = 10.0\n" AUV_GOOD_FILES,
                    "vehicle", "npsauv"},
        BadScenario{"negative_duration",
                    "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = -1.0\n" AUV_GOOD_FILES,
                    "duration_s", ""},
        BadScenario{
            "unknown_key",
            "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\nduraton = 3\n" AUV_GOOD_FILES,
            "duraton", "unknown key"},
        BadScenario{
            "bad_controller_name",
            "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\ncontrollers = [\"nn\", "
            "\"lqr\"]\n" AUV_GOOD_FILES,
            "controllers[1]", "unknown controller"},
        BadScenario{
            "missing_file",
            "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\nfirmware = \"nope.toml\"\n"
            "thrusters = \"nope2.toml\"\n",
            "scenario.firmware", "cannot read"},
        BadScenario{
            "missing_plant_thrusters",
            "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\nfirmware = \"" AUV_CONFIG_DIR
            "/firmware/npsauv_paper.toml\"\nthrusters = \"nope2.toml\"\n",
            "scenario.thrusters", "cannot read"},
        BadScenario{
            "missing_firmware",
            "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\nthrusters = \"" AUV_CONFIG_DIR
            "/vehicles/npsauv_thrusters.toml\"\n",
            "scenario.firmware", "missing"},
        BadScenario{
            "firmware_not_a_firmware_file",
            "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\nfirmware = \"" AUV_CONFIG_DIR
            "/controller/npsauv_paper.toml\"\nthrusters = \"" AUV_CONFIG_DIR
            "/vehicles/npsauv_thrusters.toml\"\n",
            "scenario.firmware", "rejected"},
        BadScenario{"old_controller_key", AUV_GOOD_HEAD "controller = \"../controller/npsauv_paper.toml\"\n",
                    "scenario.controller", "unknown key"},
        BadScenario{"old_nav_timeout_key", AUV_GOOD_HEAD "[output]\nnav_timeout_s = 0.02\n",
                    "output.nav_timeout_s", "unknown key"},
        BadScenario{"arm_during_boot", AUV_GOOD_HEAD "[operator]\narm_at_s = 0.005\n", "operator.arm_at_s",
                    "boot"},
        BadScenario{"arm_after_the_end", AUV_GOOD_HEAD "[operator]\narm_at_s = 12.0\n", "operator.arm_at_s",
                    "duration_s"},
        BadScenario{"operator_enabled_not_bool", AUV_GOOD_HEAD "[operator]\nenabled = 1\n",
                    "operator.enabled", ""},
        BadScenario{"operator_unknown_key", AUV_GOOD_HEAD "[operator]\narm_at = 0.1\n", "operator.arm_at",
                    "unknown key"},
        BadScenario{"nan_noise",
                    "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\n" AUV_GOOD_FILES
                    "[noise]\neta_sigma = [0.0, nan, 0.0, 0.0, 0.0, 0.0]\n",
                    "noise.eta_sigma", ""},
        BadScenario{"short_vector",
                    "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\n" AUV_GOOD_FILES
                    "[plant]\ninitial_eta = [0.0, 0.0]\n",
                    "plant.initial_eta", ""}),
    [](const ::testing::TestParamInfo<BadScenario>& param_info) {
      return std::string(param_info.param.name);
    });

}  // namespace
}  // namespace auv::sim
