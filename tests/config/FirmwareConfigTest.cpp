// FirmwareConfigTest.cpp — auv_fw's start-up file: the shipped ones load and give the node the configured
// bounds for each timing mode; a bad one names file, key and reason and yields nothing.
#include <gtest/gtest.h>

#include "ConfigTestSupport.hpp"
#include "config/FirmwareConfig.hpp"

namespace auv::config {
namespace {
using test::configPath;
using test::readText;
using test::writeTemp;

bool hasError(const Loaded<FirmwareConfig>& l, const std::string& key, const std::string& reason_part) {
  for (const ConfigError& e : l.errors) {
    if (e.key == key && e.message().find(reason_part) != std::string::npos)
      return true;
  }
  return false;
}

TEST(FirmwareConfig, ShippedFilesLoad) {
  for (const char* f :
       {"firmware/npsauv_paper.toml", "firmware/npsauv_paper_literal.toml", "firmware/bluerov2_heavy.toml"}) {
    const Loaded<FirmwareConfig> l = loadFirmware(configPath(f));
    ASSERT_TRUE(l.ok()) << f << ": " << (l.errors.empty() ? "" : l.errors[0].message());
    EXPECT_EQ(l.value->periodS(), 0.001) << f;
    EXPECT_EQ(l.value->core.thrusters.count, 8) << f;
  }
}

TEST(FirmwareConfig, NodeConfigUsesTheBoundsOfTheTimingMode) {
  const Loaded<FirmwareConfig> l = loadFirmware(configPath("firmware/npsauv_paper.toml"));
  ASSERT_TRUE(l.ok());
  const app::ControllerNodeConfig free = l.value->nodeConfig(LoopTiming::kFreeRunning);
  const app::ControllerNodeConfig lock = l.value->nodeConfig(LoopTiming::kLockStep);
  EXPECT_FALSE(free.lock_step);
  EXPECT_TRUE(lock.lock_step);
  EXPECT_EQ(free.supervisor.nav_timeout_ns, 20'000'000U);
  EXPECT_EQ(free.supervisor.stall_timeout_ns, 5'000'000U);
  EXPECT_EQ(lock.supervisor.nav_timeout_ns, 500'000'000U);
  EXPECT_EQ(lock.supervisor.boot_fresh_samples, 10U);
  EXPECT_EQ(lock.status_every, 10U);
}

TEST(FirmwareConfig, BadValuesNameFileKeyAndReasonAndYieldNothing) {
  std::string text = readText(configPath("firmware/npsauv_paper.toml"));
  // Keep the relative paths valid from the temp copy.
  for (const char* sub : {"controller", "vehicles", "trajectories"}) {
    const std::string from = std::string("\"../") + sub + "/";
    const std::string to = "\"" + std::string(AUV_CONFIG_DIR) + "/" + sub + "/";
    for (std::size_t p = text.find(from); p != std::string::npos; p = text.find(from))
      text.replace(p, from.size(), to);
  }
  auto mutate = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t p = t.find(from);
    EXPECT_NE(p, std::string::npos) << "anchor '" << from << "' not in the shipped file";
    if (p != std::string::npos)
      t.replace(p, from.size(), to);
    return loadFirmware(writeTemp("fw_mut.toml", t));
  };
  {
    const Loaded<FirmwareConfig> l = mutate("timing = \"free_running\"", "timing = \"fast\"");
    EXPECT_FALSE(l.ok());
    EXPECT_FALSE(l.value.has_value());
    EXPECT_TRUE(hasError(l, "loop.timing", "unknown value")) << l.errors.size();
  }
  EXPECT_TRUE(hasError(mutate("stall_timeout_s = 0.005", "stall_timeout_s = 0.0005"),
                       "safety.stall_timeout_s", "longer than the loop period"));
  EXPECT_TRUE(hasError(mutate("fifo_priority = 80", "fifo_priority = 120"), "loop.fifo_priority", ""));
  EXPECT_TRUE(hasError(mutate("interface = \"vcan0\"", "interface = \"a_very_long_can_name0\""),
                       "can.interface", "IFNAMSIZ"));
  EXPECT_TRUE(hasError(mutate("every = 20", "every = 0"), "telemetry.every", ""));
  EXPECT_TRUE(hasError(mutate("[safety]", "[safety]\nnav_timeout = 1.0"), "safety.nav_timeout", ""));
  const Loaded<FirmwareConfig> missing =
      mutate("trajectories/npsauv_paper_square.toml", "trajectories/nope.toml");
  EXPECT_TRUE(hasError(missing, "firmware.trajectory", "cannot read"))
      << "the naming file and key are reported";
  EXPECT_FALSE(missing.value.has_value());
}

}  // namespace
}  // namespace auv::config
