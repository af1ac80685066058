// BusLoadTest.cpp — the schedule fits the bus (docs/protocol.md §6: < 50 %). Frame bit counts are checked
// against the literature's closed form, the load is recomputed here from the DBC (lengths, GenMsgCycleTime,
// VFrameFormat, bit rates) with the test's own arithmetic, and the classic-CAN comparison shows why
// the vehicle bus is CAN FD. Figures are printed for config/can/README.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "DbcParser.hpp"
#include "protocol/BusSchedule.hpp"

namespace auv::protocol {
namespace {

TEST(BusLoad, ClassicWorstCaseMatchesDavisEtAl) {
  // Davis, Burns, Bril, Lukkien 2007: worst-case 11-bit frame incl. 3-bit intermission = 55 + 10n bits.
  for (std::uint32_t n = 0; n <= 8U; ++n) {
    EXPECT_EQ(classicFrameBitsWorstCase(n), 55U + 10U * n) << n;
  }
  EXPECT_EQ(classicFrameBitsNoStuffing(8U), 111U);
}

TEST(BusLoad, CanFdBitCountsByHand) {
  // 64 bytes: nominal 17 + 4 stuff + 12 = 33; data 5 + 512 + ⌈517/4⌉ = 647, CRC-21 field 4+21+7+1 = 33.
  EXPECT_EQ(fdFrameBitsWorstCase(64U).nominal, 33U);
  EXPECT_EQ(fdFrameBitsWorstCase(64U).data, 680U);
  // 16 bytes still CRC-17 (field 4+17+6+1 = 28): 5 + 128 + 34 + 28 = 195. 20 bytes: CRC-21.
  EXPECT_EQ(fdFrameBitsWorstCase(16U).data, 195U);
  EXPECT_EQ(fdFrameBitsWorstCase(20U).data, 5U + 160U + 42U + 33U);
  // 64 bytes at 1/5 Mbit/s: 33 µs + 136 µs.
  EXPECT_DOUBLE_EQ(frameTimeNs(64U, true, 1'000'000U, 5'000'000U), 169'000.0);
}

/// Worst-case duration [µs] recomputed independently from the DBC description of one frame.
double dbcFrameTimeUs(const test::DbcMessage& m, int nominal_bps, int data_bps) {
  const int n = m.length;
  if (m.frame_format != 14) {
    return (55.0 + 10.0 * n) * 1e6 / nominal_bps;
  }
  const int crc = n > 16 ? 21 : 17;
  const int fixed_stuff = crc == 21 ? 7 : 6;
  const int dyn = 5 + 8 * n;
  const int data_bits = dyn + (dyn + 3) / 4 + 4 + crc + fixed_stuff + 1;
  const int nominal_bits = 17 + 4 + 12;
  return nominal_bits * 1e6 / nominal_bps + data_bits * 1e6 / data_bps;
}

TEST(BusLoad, ScheduleFromTheDbcStaysUnderHalfTheBus) {
  std::string err;
  const auto dbc = test::Dbc::load(std::string(AUV_CONFIG_DIR) + "/can/auv.dbc", err);
  ASSERT_TRUE(dbc.has_value()) << err;
  double load = 0.0;
  std::printf("%-18s %6s %4s %3s %9s %10s %8s\n", "frame", "id", "len", "fd", "period_ms", "worst_us",
              "load_%");
  for (const test::DbcMessage& m : dbc->messages) {
    ASSERT_GT(m.cycle_time_ms, 0) << m.name;
    const double t_us = dbcFrameTimeUs(m, dbc->baudrate, dbc->baudrate_fd);
    const double share = t_us / (1000.0 * m.cycle_time_ms);
    std::printf("%-18s 0x%03X %4d %3s %9d %10.1f %8.2f\n", m.name.c_str(), m.id, m.length,
                m.frame_format == 14 ? "yes" : "no", m.cycle_time_ms, t_us, 100.0 * share);
    load += share;
  }
  std::printf("total worst-case load at %d/%d bit/s: %.2f %%\n", dbc->baudrate, dbc->baudrate_fd,
              100.0 * load);
  const double production = busLoad(kBusSchedule, kNominalBitrate_bps, kDataBitrate_bps);
  EXPECT_NEAR(production, load, 1e-12);
  EXPECT_LE(production, kMaxBusLoad);
  EXPECT_NEAR(production, 0.27745, 1e-5);  // 27.7 %, the figure in config/can/README.md
}

TEST(BusLoad, ClassicCanCannotCarryTheSchedule) {
  // Lower bound, signals only (no E2E bytes, no tick): η, ν = 12 × 4 B = 6 full frames, 8 × int16
  // commands = 2 full frames, every millisecond, on 1 Mbit/s classic CAN.
  constexpr double kFramesPerMs = 6.0 + 2.0;
  const double worst = kFramesPerMs * classicFrameBitsWorstCase(8U) / 1000.0;  // 1 bit = 1 µs
  const double best = kFramesPerMs * classicFrameBitsNoStuffing(8U) / 1000.0;
  std::printf("classic CAN lower bound: %.1f %% worst case, %.1f %% without stuffing\n", 100 * worst,
              100 * best);
  EXPECT_GT(best, kMaxBusLoad);
  EXPECT_GT(worst, 1.0);
}

}  // namespace
}  // namespace auv::protocol
