// OfflineFirmwareFlowTest.cpp — the offline runner as the firmware runs: the scenario names the firmware
// config, the simulated operator arms the supervised controller node (law steps start exactly at the arm
// tick, zero commands before), and the firmware telemetry (<c>_fw.csv) and plant (<c>_plant.csv) files —
// the references a lock-step HIL run is compared with byte for byte — are written and deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "tests/sim_host/offline/CsvTestSupport.hpp"

namespace auv::sim {
namespace {

using testing::Csv;
using testing::parseCsv;
using testing::slurp;
using testing::tempPath;

const std::string kConfig = AUV_CONFIG_DIR;

using testing::loadOrDie;

constexpr double kArmedState = 2.0;  // protocol::ControllerState::kArmed on the wire / in the CSV

TEST(OfflineFirmwareFlowTest, ShippedScenariosLoadTheirFirmwareConfigAndPlantThrusters) {
  for (const char* name : {"npsauv_paper", "npsauv_paper_current_noise", "npsauv_paper_literal",
                           "npsauv_paper_esc_fault", "bluerov2_heavy_square"}) {
    const Scenario sc = loadOrDie(kConfig + "/scenarios/" + name + ".toml");
    EXPECT_NE(sc.firmware_file.find("config/firmware/"), std::string::npos) << name;
    EXPECT_EQ(sc.core.controller.dt_s, sc.firmware.core.controller.dt_s) << name;
    EXPECT_EQ(sc.core.thrusters.count, sc.plant_thrusters.layout.count) << name;
    EXPECT_GT(sc.plant_thrusters.layout.count, 0) << name;
    EXPECT_TRUE(sc.operator_enabled) << name;
    EXPECT_EQ(sc.armTick(), 50U) << name;  // 0.05 s at 1 kHz
  }
  EXPECT_EQ(loadOrDie(kConfig + "/scenarios/npsauv_paper_literal.toml").firmware.name,
            "npsauv_paper_literal");
  EXPECT_EQ(loadOrDie(kConfig + "/scenarios/bluerov2_heavy_square.toml").firmware.name, "bluerov2_heavy");
}

TEST(OfflineFirmwareFlowTest, NnLawStepsFromTheArmTickWithZeroCommandsBefore) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper.toml");
  sc.duration_s = 2.0;
  sc.transient_s = 0.5;
  const std::string dir = tempPath("arm");
  std::filesystem::create_directories(dir);
  OfflineOutputs out{dir + "/nn.csv", dir + "/nn_fw.csv", dir + "/nn_plant.csv"};
  const OfflineRunResult r = runOffline(sc, ControllerKind::kNn, out);
  ASSERT_TRUE(r.ok) << r.error;
  const std::uint64_t arm = sc.armTick();
  ASSERT_EQ(arm, 50U);
  EXPECT_EQ(r.first_step_tick, arm);
  EXPECT_EQ(r.law_steps, r.ticks - arm);  // once armed, one step per tick
  EXPECT_EQ(r.max_abs_cmd_before_arm, 0.0);
  EXPECT_EQ(r.unanswered_ticks, 0U);
  EXPECT_EQ(r.node_fault_ticks, 0U);
  EXPECT_EQ(r.final_state, app::SupervisorState::kArmed);

  const Csv fw = parseCsv(slurp(out.fw_csv));
  const Csv plant = parseCsv(slurp(out.plant_csv));
  const std::uint64_t every = sc.firmware.telemetry_every;
  ASSERT_EQ(fw.rows.size(), (r.ticks + every - 1U) / every);
  ASSERT_EQ(plant.rows.size(), fw.rows.size());
  ASSERT_GE(fw.col("cmd_7"), 0);
  ASSERT_GE(plant.col("cmd_7"), 0);
  bool moved = false;
  for (std::size_t i = 0; i < fw.rows.size(); ++i) {
    const double tick = fw.at(i, "tick");
    ASSERT_EQ(tick, static_cast<double>(i * every));
    ASSERT_EQ(plant.at(i, "tick"), tick);
    double cmd = 0.0;
    double plant_cmd = 0.0;
    for (int k = 0; k < 8; ++k) {
      cmd = std::max(cmd, std::abs(fw.at(i, "cmd_" + std::to_string(k))));
      plant_cmd = std::max(plant_cmd, std::abs(plant.at(i, "cmd_" + std::to_string(k))));
    }
    if (tick < static_cast<double>(arm)) {
      EXPECT_NE(fw.at(i, "state"), kArmedState) << "tick " << tick;
      EXPECT_EQ(fw.at(i, "readiness"), 0.0) << "tick " << tick;
      EXPECT_EQ(cmd, 0.0) << "tick " << tick;
      EXPECT_EQ(plant_cmd, 0.0) << "tick " << tick;
      EXPECT_EQ(plant.at(i, "eta_x"), 0.0) << "tick " << tick;  // nothing pushed the vehicle yet
    } else {
      EXPECT_EQ(fw.at(i, "state"), kArmedState) << "tick " << tick;
      EXPECT_EQ(fw.at(i, "readiness"), 1.0) << "tick " << tick;
      moved = moved || cmd > 0.0;
      // What the plant applied is what the firmware sent, after the 16-bit quantisation of the frame.
      for (int k = 0; k < 8; ++k) {
        const std::string c = "cmd_" + std::to_string(k);
        EXPECT_NEAR(plant.at(i, c), fw.at(i, c), 0.5 / 32767.0 + 1e-12) << "tick " << tick << " " << c;
      }
    }
  }
  EXPECT_TRUE(moved) << "the armed controller never commanded anything";
  std::filesystem::remove_all(dir);
}

TEST(OfflineFirmwareFlowTest, ALaterArmTickDelaysTheFirstStepAndNoOperatorNeverArms) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper.toml");
  sc.duration_s = 1.0;
  sc.transient_s = 0.0;
  sc.arm_at_s = 0.3;
  const OfflineRunResult later = runOffline(sc, ControllerKind::kPd, OfflineOutputs{});
  ASSERT_TRUE(later.ok) << later.error;
  EXPECT_EQ(later.first_step_tick, 300U);
  EXPECT_EQ(later.law_steps, 700U);

  sc.operator_enabled = false;
  const OfflineRunResult none = runOffline(sc, ControllerKind::kNn, OfflineOutputs{});
  ASSERT_TRUE(none.ok) << none.error;
  EXPECT_EQ(none.law_steps, 0U);
  EXPECT_EQ(none.first_step_tick, OfflineRunResult::kNever);
  EXPECT_EQ(none.max_abs_cmd_before_arm, 0.0);
  EXPECT_EQ(none.final_state, app::SupervisorState::kDisarmed);
  EXPECT_EQ(none.unanswered_ticks, 0U);  // Standby answers, one per sample
}

TEST(OfflineFirmwareFlowTest, FwAndPlantCsvAreByteIdenticalOverTwoRuns) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/npsauv_paper_current_noise.toml");
  sc.duration_s = 4.0;
  sc.transient_s = 1.0;
  const std::string dir = tempPath("det");
  std::filesystem::create_directories(dir);
  const OfflineOutputs a{"", dir + "/a_fw.csv", dir + "/a_plant.csv"};
  const OfflineOutputs b{"", dir + "/b_fw.csv", dir + "/b_plant.csv"};
  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, a).ok);
  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, b).ok);
  const std::string fw_a = slurp(a.fw_csv);
  const std::string plant_a = slurp(a.plant_csv);
  EXPECT_GT(fw_a.size(), 20000U);
  EXPECT_GT(plant_a.size(), 20000U);
  EXPECT_TRUE(fw_a == slurp(b.fw_csv)) << "firmware telemetry differs between two identical runs";
  EXPECT_TRUE(plant_a == slurp(b.plant_csv)) << "plant CSV differs between two identical runs";
  // The comparison can see a difference: another noise seed changes both files.
  sc.noise.seed += 1U;
  ASSERT_TRUE(runOffline(sc, ControllerKind::kNn, b).ok);
  EXPECT_FALSE(fw_a == slurp(b.fw_csv));
  EXPECT_FALSE(plant_a == slurp(b.plant_csv));
  std::filesystem::remove_all(dir);
}

TEST(OfflineFirmwareFlowTest, PlantWithAnotherThrusterCountThanTheFirmwareIsRejected) {
  const std::string dir = tempPath("count");
  std::filesystem::create_directories(dir);
  // Seven of the NPS AUV's eight thrusters (still rank 6): a valid file, but not the firmware's layout.
  std::string text = slurp(kConfig + "/vehicles/npsauv_thrusters.toml");
  text = text.substr(0, text.rfind("[[thruster]]"));
  const std::string w8 = "weights = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]";
  ASSERT_NE(text.find(w8), std::string::npos);
  text.replace(text.find(w8), w8.size(), "weights = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]");
  std::ofstream(dir + "/seven.toml") << text;
  const std::string path = dir + "/scenario.toml";
  std::ofstream(path) << "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\nfirmware = \""
                      << kConfig << "/firmware/npsauv_paper.toml\"\nthrusters = \"seven.toml\"\n";
  const config::Loaded<Scenario> l = loadScenario(path);
  EXPECT_FALSE(l.ok());
  bool found = false;
  std::string all;
  for (const config::ConfigError& e : l.errors) {
    found = found || (e.file == path && e.key == "scenario.thrusters" &&
                      e.reason.find("7 thrusters") != std::string::npos);
    all += e.message() + "\n";
  }
  EXPECT_TRUE(found) << all;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace auv::sim
