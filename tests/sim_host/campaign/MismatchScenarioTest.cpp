// MismatchScenarioTest.cpp — the optional scenario table [mismatch] (sim_host/offline/Scenario.hpp,
// docs/campaign.md §2): validated like every other table (an unknown key, a value out of range, a thrust_gain
// of the wrong length are refused with file, key and reason); the identity runs exactly the nominal closed
// loop; a real mismatch reaches the simulated plant while the controllers keep the nominal model.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"

namespace auv::sim {
namespace {

/// The paper scenario (10 s, nn only) with `mismatch` as its [mismatch] table body ("" for none).
std::string writeScenario(const std::string& name, const std::string& mismatch) {
  const std::string dir = std::string(AUV_CONFIG_DIR) + "/scenarios/";
  const std::string path = testing::TempDir() + name + ".toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  EXPECT_NE(f, nullptr);
  std::fprintf(f,
               "[scenario]\nname = \"x\"\nvehicle = \"npsauv\"\nduration_s = 10.0\ntransient_s = 2.0\n"
               "controllers = [\"nn\"]\nfirmware = \"%s../firmware/npsauv_paper.toml\"\n"
               "thrusters = \"%s../vehicles/npsauv_thrusters.toml\"\n"
               "[plant]\nvariant = \"corrected\"\n[thruster_model]\ndynamics = \"first_order\"\n%s",
               dir.c_str(), dir.c_str(), mismatch.empty() ? "" : ("[mismatch]\n" + mismatch).c_str());
  std::fclose(f);
  return path;
}

std::string allErrors(const config::Loaded<Scenario>& l) {
  std::string s;
  for (const config::ConfigError& e : l.errors) {
    s += e.message() + "\n";
  }
  return s;
}

TEST(MismatchTable, AnUnknownKeyIsRefusedWithFileAndKey) {
  const std::string path = writeScenario("mismatch_unknown", "mass_scale = 1.1\nmas_scale = 1.2\n");
  const config::Loaded<Scenario> l = loadScenario(path);
  ASSERT_FALSE(l.ok());
  const std::string e = allErrors(l);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("mismatch.mas_scale"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(MismatchTable, AValueOutOfRangeIsRefusedWithItsReason) {
  const config::Loaded<Scenario> l = loadScenario(writeScenario("mismatch_range", "damping_scale = 25.0\n"));
  ASSERT_FALSE(l.ok());
  const std::string e = allErrors(l);
  EXPECT_NE(e.find("mismatch.damping_scale"), std::string::npos) << e;
  EXPECT_NE(e.find("25"), std::string::npos) << e;
}

TEST(MismatchTable, ThrustGainNeedsOneEntryPerPlantThruster) {
  const config::Loaded<Scenario> l =
      loadScenario(writeScenario("mismatch_gain", "thrust_gain = [1.0, 0.9]\n"));
  ASSERT_FALSE(l.ok());
  const std::string e = allErrors(l);
  EXPECT_NE(e.find("mismatch.thrust_gain"), std::string::npos) << e;
}

TEST(MismatchTable, TheIdentityRunsTheNominalLoopExactly) {
  const config::Loaded<Scenario> nominal = loadScenario(writeScenario("mismatch_none", ""));
  const config::Loaded<Scenario> identity = loadScenario(writeScenario(
      "mismatch_identity",
      "mass_scale = 1.0\ninertia_scale = [1.0, 1.0, 1.0]\nadded_mass_scale = 1.0\ndamping_scale = 1.0\n"
      "xg_offset_m = 0.0\nyg_offset_m = 0.0\nzg_scale = 1.0\nthrust_gain = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, "
      "1.0, 1.0]\n"));
  ASSERT_TRUE(nominal.ok()) << allErrors(nominal);
  ASSERT_TRUE(identity.ok()) << allErrors(identity);
  const OfflineRunResult a = runOffline(*nominal.value, ControllerKind::kNn, OfflineOutputs{});
  const OfflineRunResult b = runOffline(*identity.value, ControllerKind::kNn, OfflineOutputs{});
  ASSERT_TRUE(a.ok && b.ok);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(a.metrics.rms[static_cast<std::size_t>(i)], b.metrics.rms[static_cast<std::size_t>(i)]) << i;
  }
  EXPECT_EQ(a.metrics.effort_rms_n, b.metrics.effort_rms_n);
  EXPECT_EQ(a.metrics.w_norm_end, b.metrics.w_norm_end);
}

TEST(MismatchTable, AMismatchReachesThePlantAndOnlyThePlant) {
  const config::Loaded<Scenario> nominal = loadScenario(writeScenario("mismatch_none2", ""));
  const config::Loaded<Scenario> heavy =
      loadScenario(writeScenario("mismatch_heavy", "mass_scale = 1.25\ndamping_scale = 0.8\n"));
  ASSERT_TRUE(nominal.ok() && heavy.ok()) << allErrors(heavy);
  EXPECT_EQ(heavy.value->mismatch.mass_scale, 1.25);
  // The controller's own view (firmware file) is the same in both.
  EXPECT_EQ(heavy.value->core.controller.dt_s, nominal.value->core.controller.dt_s);
  const OfflineRunResult a = runOffline(*nominal.value, ControllerKind::kPd, OfflineOutputs{});
  const OfflineRunResult b = runOffline(*heavy.value, ControllerKind::kPd, OfflineOutputs{});
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NE(a.metrics.rms[0], b.metrics.rms[0]) << "the heavier plant must track differently";
}

}  // namespace
}  // namespace auv::sim
