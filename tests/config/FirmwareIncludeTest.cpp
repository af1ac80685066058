// FirmwareIncludeTest.cpp — the loop rate is stated once ([loop] rate_hz of the firmware file) and every
// dt_s is derived from it, bit for bit the double the files used to state; a firmware file may include
// another one (keys of the including file win, nesting bounded, cycles refused), and errors name the file
// and line where a value was written (docs/configuration.md).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "ConfigTestSupport.hpp"
#include "config/ControllerConfig.hpp"
#include "config/FirmwareConfig.hpp"
#include "config/Schema.hpp"

namespace auv::config {
namespace {

using test::configPath;
using test::describe;
using test::hasError;

std::string hexOf(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

/// Writes `text` as `name` in a folder of its own under the test's temp dir; returns the path.
std::string writeIn(const std::string& folder, const std::string& name, const std::string& text) {
  std::filesystem::create_directories(test::tempDir() / folder);
  return test::writeTemp(folder + "/" + name, text);
}

/// A firmware file naming the shipped controller, thrusters and trajectory (absolute paths).
std::string firmwareText(const std::string& extra_loop = "") {
  return "[firmware]\nname = \"t\"\ncontroller = \"" + configPath("controller/npsauv_paper.toml") +
         "\"\nthrusters = \"" + configPath("vehicles/npsauv_thrusters.toml") + "\"\ntrajectory = \"" +
         configPath("trajectories/hold.toml") + "\"\n[loop]\nrate_hz = 1000\n" + extra_loop;
}

TEST(LoopRate, EveryShippedFirmwareFileDerivesTheSameDoubleTheFilesUsedToState) {
  // Until the loop rate was stated once, the controller, trajectory and thruster files each held
  // dt_s = 0.001; 1.0 / 1000 is that double (IEEE division is correctly rounded).
  const double stated = 0.001;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(periodOfRate(1000)), std::bit_cast<std::uint64_t>(stated));
  EXPECT_EQ(hexOf(periodOfRate(1000)), "0x1.0624dd2f1a9fcp-10");
  for (const char* f :
       {"firmware/npsauv_paper.toml", "firmware/npsauv_paper_literal.toml", "firmware/bluerov2_heavy.toml"}) {
    const Loaded<FirmwareConfig> l = loadFirmware(configPath(f));
    ASSERT_TRUE(l.ok()) << f << "\n" << describe(l.errors);
    EXPECT_EQ(l.value->rate_hz, 1000) << f;
    EXPECT_EQ(hexOf(l.value->core.controller.dt_s), hexOf(stated)) << f;
    EXPECT_EQ(hexOf(l.value->core.reference.dt_s), hexOf(stated)) << f;
    EXPECT_EQ(hexOf(l.value->core.allocation.dt_s), hexOf(stated)) << f;
  }
}

TEST(LoopRate, OtherRatesReachEveryStep) {
  std::string text = firmwareText();
  text = test::replaceOnce(text, "rate_hz = 1000", "rate_hz = 250");
  text = test::replaceOnce(text, "[loop]", "[safety]\nnav_timeout_s = 0.05\nstall_timeout_s = 0.01\n[loop]");
  const Loaded<FirmwareConfig> l = loadFirmware(writeIn("rate", "fw.toml", text));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->periodS(), 0.004);
  EXPECT_EQ(l.value->core.reference.dt_s, 0.004);
  EXPECT_EQ(l.value->core.allocation.dt_s, 0.004);
}

TEST(LoopRate, IsRequiredAndRangeChecked) {
  {
    const std::string path =
        writeIn("rate", "missing.toml", test::replaceOnce(firmwareText(), "rate_hz = 1000", ""));
    const Loaded<FirmwareConfig> l = loadFirmware(path);
    EXPECT_FALSE(l.value.has_value());
    EXPECT_TRUE(hasError(l.errors, path, "loop.rate_hz", "missing required key in [loop]"))
        << describe(l.errors);
  }
  {
    const std::string path =
        writeIn("rate", "fast.toml", test::replaceOnce(firmwareText(), "rate_hz = 1000", "rate_hz = 100000"));
    const Loaded<FirmwareConfig> l = loadFirmware(path);
    EXPECT_TRUE(hasError(l.errors, path, "loop.rate_hz", "must be in [10, 10000], got 100000 (line"))
        << describe(l.errors);
  }
}

TEST(LoopRate, ANamedFileStatingAnotherStepIsRejectedWithItsKeyAndLine) {
  const std::string good = test::readText(configPath("controller/npsauv_paper.toml"));
  const std::string same = writeIn("rate", "same_controller.toml",
                                   test::replaceOnce(good, "mode = \"nn\"", "mode = \"nn\"\ndt_s = 0.001"));
  const std::string other = writeIn("rate", "other_controller.toml",
                                    test::replaceOnce(good, "mode = \"nn\"", "mode = \"nn\"\ndt_s = 0.002"));
  const std::string fw_text = firmwareText();
  const std::string anchor = configPath("controller/npsauv_paper.toml");
  const Loaded<FirmwareConfig> ok =
      loadFirmware(writeIn("rate", "same.toml", test::replaceOnce(fw_text, anchor, same)));
  EXPECT_TRUE(ok.ok()) << "a step equal to 1/rate_hz is accepted\n" << describe(ok.errors);

  const std::string fw = writeIn("rate", "other.toml", test::replaceOnce(fw_text, anchor, other));
  const Loaded<FirmwareConfig> bad = loadFirmware(fw);
  EXPECT_FALSE(bad.value.has_value());
  EXPECT_TRUE(hasError(bad.errors, other, "dt_s",
                       "must equal the loop period 1/rate_hz = 0.001 s (loop.rate_hz = 1000 in " + fw))
      << describe(bad.errors);
  EXPECT_TRUE(hasError(bad.errors, other, "dt_s", "got 0.002 (line 9)")) << describe(bad.errors);
  EXPECT_TRUE(hasError(bad.errors, fw, "firmware.controller", "rejected (see its errors)"));
  // On its own (no firmware file) the controller file keeps its own step.
  const Loaded<core::NnControllerParams> alone = loadController(other);
  ASSERT_TRUE(alone.ok()) << describe(alone.errors);
  EXPECT_EQ(alone.value->dt_s, 0.002);
}

TEST(Include, ShippedFilesStateOnlyWhatDiffersAndLoadTheSameSettings) {
  const Loaded<FirmwareConfig> base = loadFirmware(configPath("firmware/npsauv_paper.toml"));
  const Loaded<FirmwareConfig> rov = loadFirmware(configPath("firmware/bluerov2_heavy.toml"));
  const Loaded<FirmwareConfig> literal = loadFirmware(configPath("firmware/npsauv_paper_literal.toml"));
  ASSERT_TRUE(base.ok() && rov.ok() && literal.ok()) << describe(rov.errors) << describe(literal.errors);
  for (const FirmwareConfig* f : {&*rov.value, &*literal.value}) {
    EXPECT_EQ(f->can_interface, "vcan0");
    EXPECT_EQ(f->timing, LoopTiming::kFreeRunning);
    EXPECT_EQ(f->fifo_priority, 80);
    EXPECT_EQ(f->cpu, 1);
    EXPECT_EQ(f->lock_step_poll_s, 0.001);
    EXPECT_EQ(f->nav_timeout_s, 0.02);
    EXPECT_EQ(f->stall_timeout_s, 0.005);
    EXPECT_EQ(f->boot_fresh_samples, 10U);
    EXPECT_EQ(f->lock_step_nav_timeout_s, 0.5);
    EXPECT_EQ(f->lock_step_stall_timeout_s, 0.5);
    EXPECT_EQ(f->telemetry_every, 20U);
    EXPECT_EQ(f->status_every, 10U);
    EXPECT_EQ(f->initial_eta, core::Vector6::Zero());
  }
  EXPECT_EQ(rov.value->name, "bluerov2_heavy");
  EXPECT_EQ(rov.value->controller_file, configPath("controller/bluerov2_heavy.toml"));
  EXPECT_EQ(rov.value->thrusters_file, configPath("vehicles/bluerov2_heavy_thrusters.toml"));
  EXPECT_EQ(rov.value->trajectory_file, configPath("trajectories/bluerov2_square.toml"));
  EXPECT_EQ(literal.value->name, "npsauv_paper_literal");
  EXPECT_EQ(literal.value->controller_file, configPath("controller/npsauv_paper.toml"));
  EXPECT_EQ(literal.value->thrusters_file, base.value->thrusters_file);
  EXPECT_EQ(literal.value->trajectory_file, base.value->trajectory_file);
}

TEST(Include, KeysOfTheIncludingFileWinAndTablesMerge) {
  writeIn("merge", "base.toml", firmwareText("cpu = 3\nfifo_priority = 40\n") + "[telemetry]\nevery = 5\n");
  const std::string top =
      writeIn("merge", "top.toml", "include = \"base.toml\"\n[firmware]\nname = \"top\"\n[loop]\ncpu = 2\n");
  const Loaded<FirmwareConfig> l = loadFirmware(top);
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->name, "top");
  EXPECT_EQ(l.value->cpu, 2);             // overridden
  EXPECT_EQ(l.value->fifo_priority, 40);  // same table, kept from the included file
  EXPECT_EQ(l.value->telemetry_every, 5U);
  EXPECT_EQ(l.value->rate_hz, 1000);
}

TEST(Include, ErrorsNameTheFileAndLineWhereTheValueWasWritten) {
  const std::string base =
      writeIn("where", "base.toml", firmwareText("fifo_priority = 400\n") + "[telemetry]\nevry = 5\n");
  const std::string top =
      writeIn("where", "top.toml", "include = \"base.toml\"\n[loop]\ncpu = 5000\n[firmware]\nname = \"\"\n");
  const Loaded<FirmwareConfig> l = loadFirmware(top);
  EXPECT_FALSE(l.value.has_value());
  EXPECT_TRUE(hasError(l.errors, base, "loop.fifo_priority", "must be in [0, 99], got 400 (line 8)"))
      << describe(l.errors);
  EXPECT_TRUE(hasError(l.errors, base, "telemetry.evry", "unknown key"));
  EXPECT_TRUE(hasError(l.errors, top, "loop.cpu", "got 5000 (line 3)"));
  EXPECT_TRUE(hasError(l.errors, top, "firmware.name", "must not be empty (line 5)"));
}

TEST(Include, MissingCyclicDeepAndMalformedIncludesAreRefused) {
  {
    const std::string top = writeIn("inc_missing", "top.toml", "include = \"nope.toml\"\n" + firmwareText());
    const Loaded<FirmwareConfig> l = loadFirmware(top);
    EXPECT_FALSE(l.value.has_value());
    EXPECT_TRUE(hasError(l.errors, top, "include", "cannot read")) << describe(l.errors);
  }
  {
    const std::string a = writeIn("inc_cycle", "a.toml", "include = \"b.toml\"\n" + firmwareText());
    writeIn("inc_cycle", "b.toml", "include = \"a.toml\"\n");
    const Loaded<FirmwareConfig> l = loadFirmware(a);
    EXPECT_FALSE(l.value.has_value());
    EXPECT_TRUE(hasError(l.errors, (test::tempDir() / "inc_cycle/b.toml").string(), "include",
                         "include cycle: a.toml -> b.toml -> a.toml (line 1)"))
        << describe(l.errors);
    EXPECT_TRUE(hasError(l.errors, a, "include", "rejected (see its errors)"));
  }
  {
    const std::string self = writeIn("inc_self", "self.toml", "include = \"self.toml\"\n" + firmwareText());
    EXPECT_TRUE(
        hasError(loadFirmware(self).errors, self, "include", "include cycle: self.toml -> self.toml"));
  }
  {
    writeIn("inc_deep", "f4.toml", firmwareText());
    writeIn("inc_deep", "f3.toml", "include = \"f4.toml\"\n");
    writeIn("inc_deep", "f2.toml", "include = \"f3.toml\"\n");
    const std::string f1 = writeIn("inc_deep", "f1.toml", "include = \"f2.toml\"\n");
    EXPECT_TRUE(loadFirmware(f1).ok()) << "four files nest";
    const std::string f0 = writeIn("inc_deep", "f0.toml", "include = \"f1.toml\"\n");
    const Loaded<FirmwareConfig> l = loadFirmware(f0);
    EXPECT_FALSE(l.value.has_value());
    EXPECT_TRUE(hasError(l.errors, (test::tempDir() / "inc_deep/f3.toml").string(), "include",
                         "includes nest deeper than 4 files"))
        << describe(l.errors);
  }
  {
    const std::string top = writeIn("inc_type", "top.toml", "include = 3\n" + firmwareText());
    EXPECT_TRUE(hasError(loadFirmware(top).errors, top, "include", "expected the path of the included file"));
  }
}

TEST(Schema, NamesEverySectionWithUnitsAndDefaults) {
  std::ostringstream out;
  printSchemaMarkdown(out);
  const std::string s = out.str();
  for (const char* part :
       {"`[loop]` (required)", "| `rate_hz` | integer | Hz | [10, 10000] | required |",
        "`[gains]` (required)", "| `kv` | array of 6 numbers |", "`[[thruster]]`",
        "| `direction_sign` | number | - | +1 or -1 |", "`[[waypoints.point]]`",
        "| `stall_timeout_s` | number | s | in (0, 10], > 1/rate_hz | `0.005` |",
        "| `timing` | string |  | one of \"free_running\", \"lock_step\" | `\"free_running\"` |"}) {
    EXPECT_NE(s.find(part), std::string::npos) << part;
  }
}

}  // namespace
}  // namespace auv::config
