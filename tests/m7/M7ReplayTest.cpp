// M7ReplayTest.cpp — the host half of the bare-metal M7 comparison (docs/m7-image.md). The image
// (firmware/targets/m7) replays auv::m7::runReplay with the committed ReplayParams.hpp and compares its rows
// with the committed tests/data/m7/replay_expected.inc. These tests keep both committed files honest:
//  - ReplayParams.hpp is what the TOML loader gives for config/firmware/npsauv_paper.toml today;
//  - the host, running the committed parameters, still produces the committed table byte for byte;
//  - the compiled-in parameters and the loaded ones give the same run (no field missed by the generator);
//  - the image's law (ReplayCoreLaw) behaves exactly as the firmware's app::CoreControlLaw (arming reset and
//    the ESC-fault reallocation included).
// Regenerate both files: build/<dir>/tests/m7/auv_m7_replay_gen <source dir> (docs/m7-image.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <string>

#include "app/ControlLaw.hpp"
#include "config/FirmwareConfig.hpp"
#include "firmware/targets/m7/replay/Replay.hpp"
#include "firmware/targets/m7/replay/ReplayParams.hpp"
#include "tests/m7/ReplayText.hpp"

namespace auv::m7 {
namespace {

const std::string kRoot = AUV_SOURCE_DIR;

config::FirmwareConfig loadReplayFirmware() {
  const auto loaded = config::loadFirmware(kRoot + "/" + kReplayFirmwareFile);
  EXPECT_TRUE(loaded.ok()) << config::formatErrors(loaded.errors);
  return loaded.ok() ? *loaded.value : config::FirmwareConfig{};
}

/// The replay with the compiled-in parameters and the image's law.
/// A fresh law for every run (a law keeps its faulted-thruster mask across init, as app::CoreControlLaw
/// does). Static storage: ~50 KB of core state.
ReplayResult runCompiledIn(ReplayTable& table) {
  static std::optional<ReplayCoreLaw> law;
  law.emplace(nullptr);
  EXPECT_TRUE(law->init(replayCoreParams(), replayInitialEta()));
  return runReplay(*law, replayCoreParams().thrusters, replayNodeConfig(), table);
}

TEST(M7ReplayTest, ParamsHeaderIsWhatTheLoaderGivesNow) {
  const config::FirmwareConfig fw = loadReplayFirmware();
  const std::string committed = readFile(kRoot + "/firmware/targets/m7/replay/ReplayParams.hpp");
  ASSERT_FALSE(committed.empty());
  EXPECT_EQ(paramsHeader(fw), committed) << "firmware/targets/m7/replay/ReplayParams.hpp is out of date: run "
                                            "auv_m7_replay_gen (docs/m7-image.md)";
}

TEST(M7ReplayTest, HostReproducesTheCommittedTable) {
  static ReplayTable table{};
  const ReplayResult res = runCompiledIn(table);
  ASSERT_TRUE(res.ok);
  const std::string committed = readFile(kRoot + "/tests/data/m7/replay_expected.inc");
  ASSERT_FALSE(committed.empty());
  EXPECT_EQ(tableText(table), committed)
      << "tests/data/m7/replay_expected.inc is out of date: run auv_m7_replay_gen (docs/m7-image.md)";
}

TEST(M7ReplayTest, TheRunArmsAndTheControllerWorks) {
  static ReplayTable table{};
  const ReplayResult res = runCompiledIn(table);
  ASSERT_TRUE(res.ok);
  // Boot needs boot_fresh_samples, the Arm edge comes at kReplayArmStep: armed from then to the end.
  EXPECT_EQ(res.armed_steps, static_cast<std::uint32_t>(kReplaySteps) - kReplayArmStep);
  EXPECT_GE(res.status_frames,
            static_cast<std::uint32_t>(kReplaySteps) / replayNodeConfig().status_every - 1U);
  const ReplayRow& last = table.back();
  EXPECT_EQ(last.state, static_cast<std::uint8_t>(app::SupervisorState::kArmed));
  EXPECT_EQ(last.readiness, static_cast<std::uint8_t>(protocol::ThrusterReadiness::kEngaged));
  double command_sum = 0.0;
  for (const double c : last.command) {
    command_sum += std::abs(c);
  }
  EXPECT_GT(command_sum, 1e-3);              // the thrusters are driven
  EXPECT_GT(std::abs(last.eta[0]), 1e-6);    // and the plant moved [m]
  EXPECT_GT(last.w_norm, table[10].w_norm);  // the output layer adapted
  // T1 failed at kReplayEscFaultStep and the EscFeedback said so: it is out of the allocation, the others
  // carry the wrench.
  EXPECT_EQ(last.command[0], 0.0);
  EXPECT_EQ(last.wire[0], 0);
  const ReplayRow& before = table[kReplayEscFaultStep / kReplayRecordEvery - 2U];
  EXPECT_NE(before.command[0], 0.0);
}

TEST(M7ReplayTest, CompiledInParametersGiveTheSameRunAsTheLoadedOnes) {
  const config::FirmwareConfig fw = loadReplayFirmware();
  static ReplayTable from_header{};
  static ReplayTable from_toml{};
  ASSERT_TRUE(runCompiledIn(from_header).ok);
  static std::optional<ReplayCoreLaw> law;
  law.emplace(nullptr);
  ASSERT_TRUE(law->init(fw.core, fw.initial_eta));
  ASSERT_TRUE(runReplay(*law, fw.core.thrusters, fw.nodeConfig(config::LoopTiming::kLockStep), from_toml).ok);
  EXPECT_EQ(tableText(from_toml), tableText(from_header));
}

TEST(M7ReplayTest, ReplayLawBehavesAsTheFirmwaresCoreControlLaw) {
  static ReplayTable with_replay_law{};
  static ReplayTable with_core_law{};
  ASSERT_TRUE(runCompiledIn(with_replay_law).ok);
  static std::optional<app::CoreControlLaw> law;
  law.emplace();
  ASSERT_TRUE(law->init(replayCoreParams(), replayInitialEta()));
  ASSERT_TRUE(runReplay(*law, replayCoreParams().thrusters, replayNodeConfig(), with_core_law).ok);
  EXPECT_EQ(tableText(with_core_law), tableText(with_replay_law));
}

}  // namespace
}  // namespace auv::m7
