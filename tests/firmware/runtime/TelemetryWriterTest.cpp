// TelemetryWriterTest.cpp — the loop → writer hand-off of auv_fw: a producer thread pushing rows into the
// lock-free ring the way the loop does (never waiting; a full ring is a counted drop) and the writer thread
// draining it to the CSV. Every row pushed is written once, in order; finish() flushes what is left. Run it
// under the tsan preset too (the ring and the writer's stop flag are the only shared state).
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "runtime/TelemetryWriter.hpp"

namespace auv::runtime {
namespace {

TEST(TelemetryWriter, WritesEveryPushedRowOnceAndInOrder) {
  const std::string path = ::testing::TempDir() + "telemetry_writer_test.csv";
  auto ring = std::make_unique<TelemetryRing>();
  TelemetryWriter writer(*ring, path, 8, 0.001, 1, true);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE(writer.start());
  constexpr std::uint64_t kRows = 20'000U;  // five ring capacities: the writer must keep up, or drops show
  std::uint64_t pushed = 0U;
  std::uint64_t dropped = 0U;
  std::thread producer([&] {
    for (std::uint64_t k = 0; k < kRows; ++k) {
      telemetry::TelemetryRecord r;
      r.tick = k;
      r.eta_m[0] = static_cast<double>(k) * 0.5;
      if (ring->tryPush(r)) {
        ++pushed;
      } else {
        ++dropped;  // the loop's behaviour: count, never wait
      }
      if (k % 1000U == 0U)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  producer.join();
  ASSERT_TRUE(writer.finish());
  EXPECT_EQ(pushed + dropped, kRows);
  EXPECT_EQ(writer.rows(), pushed) << "every row that entered the ring reached the file";
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::int64_t last = -1;
  std::uint64_t lines = 0U;
  while (std::getline(in, line)) {
    const std::int64_t tick = std::stoll(line.substr(0, line.find(',')));
    ASSERT_GT(tick, last) << "rows in push order";
    last = tick;
    ++lines;
  }
  EXPECT_EQ(lines, pushed);
  std::remove(path.c_str());
}

TEST(TelemetryWriter, FinishWithoutStartWritesWhatIsInTheRing) {
  const std::string path = ::testing::TempDir() + "telemetry_writer_test2.csv";
  auto ring = std::make_unique<TelemetryRing>();
  TelemetryWriter writer(*ring, path, 8, 0.001, 1, true);
  telemetry::TelemetryRecord r;
  ASSERT_TRUE(ring->tryPush(r));
  ASSERT_TRUE(writer.finish());
  EXPECT_EQ(writer.rows(), 1U);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace auv::runtime
