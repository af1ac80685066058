// TelemetryCsvTest.cpp — the telemetry CSV is the file HIL and offline runs are compared on: the selection
// rule, the header, exact round-trip numbers, and that the ring's record carries the same values as the node.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "telemetry/TelemetryCsv.hpp"

namespace auv::telemetry {
namespace {

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');)
    out.push_back(f);
  return out;
}

app::NodeTelemetry answered(std::uint32_t tick) {
  app::NodeTelemetry t;
  t.iteration = tick + 7U;  // iterations differ from ticks in HIL lock-step: must not matter
  t.nav_tick = tick;
  t.answered = true;
  t.stepped = true;
  t.state = app::SupervisorState::kArmed;
  t.readiness = protocol::ThrusterReadiness::kEngaged;
  t.measurement.eta << 0.1, 0.2, 0.3, 0.01, 0.02, 1.0 / 3.0;
  t.output.reference.eta_d << 1.0, 2.0, 3.0, 0.0, 0.0, 0.5;
  t.output.control.w_norm = 12.375;
  t.output.allocation.saturated = true;
  t.command = core::ThrusterVector::Constant(-0.125);
  return t;
}

TEST(TelemetryCsv, LockStepKeepsAnsweredSamplesOnTheTickGridOnly) {
  app::NodeTelemetry t = answered(40);
  EXPECT_TRUE(TelemetryRecord::selects(t, 20, true));
  t.nav_tick = 41;
  EXPECT_FALSE(TelemetryRecord::selects(t, 20, true));
  t.nav_tick = 60;
  t.answered = false;
  EXPECT_FALSE(TelemetryRecord::selects(t, 20, true)) << "iterations that answered nothing are not rows";
  app::NodeTelemetry f;
  f.iteration = 21;
  EXPECT_TRUE(TelemetryRecord::selects(f, 20, false));
  f.iteration = 22;
  EXPECT_FALSE(TelemetryRecord::selects(f, 20, false));
}

TEST(TelemetryCsv, RowsRoundTripExactlyAndSkipWallClockFields) {
  const std::string path = ::testing::TempDir() + "telemetry_test.csv";
  {
    TelemetryCsv csv(path, 8, 0.001, 20, true);
    ASSERT_TRUE(csv.ok());
    EXPECT_TRUE(csv.add(answered(20)));
    EXPECT_FALSE(csv.add(answered(21)));
    ASSERT_TRUE(csv.close());
    EXPECT_EQ(csv.rows(), 1U);
  }
  const std::vector<std::string> lines = readLines(path);
  ASSERT_EQ(lines.size(), 2U);
  const std::vector<std::string> head = split(lines[0]);
  const std::vector<std::string> row = split(lines[1]);
  ASSERT_EQ(head.size(), row.size());
  ASSERT_EQ(head.size(), 5U + 6 * 5 + 8 + 3);
  EXPECT_EQ(head[0], "tick");
  EXPECT_EQ(row[0], "20") << "lock-step rows are keyed by NavState.Tick, not by the iteration";
  EXPECT_EQ(row[1], "0.02");
  EXPECT_EQ(row[2], "2") << "armed";
  // η̃_ψ = 1/3 must come back bit for bit.
  double psi = 0.0;
  const std::string& f = row[5 + 5];
  std::from_chars(f.data(), f.data() + f.size(), psi);
  EXPECT_EQ(psi, 1.0 / 3.0);
  EXPECT_EQ(head.back(), "saturated");
  EXPECT_EQ(row.back(), "1");
  EXPECT_EQ(row[head.size() - 3], "12.375");
  std::remove(path.c_str());
}

TEST(TelemetryCsv, ALawThatDidNotRunWritesZeroControllerColumns) {
  app::NodeTelemetry t = answered(0);
  t.stepped = false;
  const TelemetryRecord r = TelemetryRecord::fromNode(t, true);
  EXPECT_EQ(r.eta_d[0], 0.0);
  EXPECT_EQ(r.w_norm, 0.0);
  EXPECT_EQ(r.saturated, 0U);
  EXPECT_EQ(r.eta_m[0], 0.1) << "the measurement is still reported";
}

}  // namespace
}  // namespace auv::telemetry
