// FrameCodecTest.cpp — behaviour of the CRC, the E2E header and the five codecs that the DBC test cannot see:
// the published CRC check value, exact byte order, quantisation bounds, saturation and NaN refusal,
// angle wrapping, determinism, and that the Data ID (CAN ID) enters the CRC.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "protocol/AliveCounter.hpp"
#include "protocol/BusSchedule.hpp"
#include "protocol/Crc8J1850.hpp"
#include "protocol/E2eProtection.hpp"
#include "protocol/Quantize.hpp"
#include "protocol/RxRejectSummary.hpp"

namespace auv::protocol {
namespace {

constexpr std::array<std::uint8_t, 9> kCheckInput{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
static_assert(crc8J1850(kCheckInput) == 0x4BU, "CRC-8/SAE-J1850 check value (reveng catalogue)");

TEST(Crc8J1850, PublishedCheckValue) {
  EXPECT_EQ(crc8J1850(kCheckInput), 0x4BU);
  // Incremental use gives the same result as one pass.
  std::uint8_t reg = crc8J1850Init();
  for (std::uint8_t b : kCheckInput) {
    reg = crc8J1850Update(reg, b);
  }
  EXPECT_EQ(crc8J1850Finish(reg), 0x4BU);
  EXPECT_EQ(crc8J1850(std::span<const std::uint8_t>{}), 0x00U);  // init ^ xor-out
}

TEST(Crc8J1850, TableUpdateEqualsTheBitwiseDefinitionForEveryRegisterAndByte) {
  for (unsigned reg = 0; reg < 256U; ++reg) {
    for (unsigned byte = 0; byte < 256U; ++byte) {
      const auto r = static_cast<std::uint8_t>(reg);
      const auto b = static_cast<std::uint8_t>(byte);
      ASSERT_EQ(crc8J1850Update(r, b), crc8J1850UpdateBitwise(r, b)) << reg << " " << byte;
    }
  }
}

TEST(Crc8J1850, FourBytesAtOnceEqualTheByteUpdatesForEveryRegisterAndLength) {
  std::mt19937 gen(11U);
  std::uniform_int_distribution<int> byte(0, 255);
  for (unsigned reg = 0; reg < 256U; ++reg) {
    std::array<std::uint8_t, 4> b{};
    for (std::uint8_t& x : b) {
      x = static_cast<std::uint8_t>(byte(gen));
    }
    std::uint8_t expected = static_cast<std::uint8_t>(reg);
    for (const std::uint8_t x : b) {
      expected = crc8J1850UpdateBitwise(expected, x);
    }
    ASSERT_EQ(crc8J1850Update4(static_cast<std::uint8_t>(reg), b[0], b[1], b[2], b[3]), expected) << reg;
  }
  std::array<std::uint8_t, hal::kCanFdMaxData> data{};
  for (std::uint8_t& x : data) {
    x = static_cast<std::uint8_t>(byte(gen));
  }
  for (std::size_t len = 0; len <= data.size(); ++len) {
    std::uint8_t expected = 0x5AU;
    for (std::size_t i = 0; i < len; ++i) {
      expected = crc8J1850UpdateBitwise(expected, data[i]);
    }
    ASSERT_EQ(crc8J1850Update(0x5AU, std::span<const std::uint8_t>(data.data(), len)), expected) << len;
  }
}

TEST(Quantize, RoundHalfAwayIsLlroundBitForBit) {
  std::vector<double> xs{0.0,
                         -0.0,
                         0.5,
                         -0.5,
                         1.5,
                         -1.5,
                         2.5,
                         -2.5,
                         0.49999999999999994,
                         -0.49999999999999994,
                         std::nextafter(0.5, 1.0),
                         4503599627370495.5,
                         -4503599627370495.5,
                         2147483647.5,
                         -2147483648.5,
                         1e-300};
  std::mt19937_64 gen(3U);
  std::uniform_real_distribution<double> wide(-3e9, 3e9);
  std::uniform_int_distribution<std::int64_t> halves(-1'000'000, 1'000'000);
  for (int i = 0; i < 100000; ++i) {
    xs.push_back(wide(gen));
    xs.push_back(static_cast<double>(halves(gen)) + 0.5);
  }
  for (const double x : xs) {
    ASSERT_EQ(roundHalfAway(x), std::llround(x)) << x;
  }
}

TEST(E2e, CrcCoversDataIdAndEveryByteButTheCrc) {
  ThrusterCmdMsg m;
  m.command(2) = 0.5;
  hal::CanFrame f;
  ASSERT_EQ(ThrusterCmdCodec::encode(m, 3U, f), EncodeStatus::kOk);
  ASSERT_TRUE(e2eCrcValid(f));
  hal::CanFrame other_id = f;
  other_id.id = NavStateCodec::kId;  // same bytes under another identifier
  EXPECT_FALSE(e2eCrcValid(other_id));
  for (std::size_t byte = 1; byte < f.len; ++byte) {
    hal::CanFrame g = f;
    g.data[byte] ^= 0x01U;
    EXPECT_FALSE(e2eCrcValid(g)) << "byte " << byte;
  }
  hal::CanFrame beyond = f;
  beyond.data[f.len] = 0xAAU;  // bytes after len are not part of the frame
  EXPECT_TRUE(e2eCrcValid(beyond));
  EXPECT_EQ(e2eCounter(f), 3U);
}

TEST(NavStateCodec, LittleEndianByteLayout) {
  NavStateMsg m;
  m.tick = 0x12345678U;
  m.eta(kWireX) = 1.0;    // 10000 raw = 0x00002710
  m.eta(kWireY) = -1e-4;  // −1 raw
  m.nu(5) = 0.5;          // r: 500000 raw = 0x0007A120, last value, bytes 52..55
  hal::CanFrame f;
  ASSERT_EQ(NavStateCodec::encode(m, 0U, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x110U);
  EXPECT_EQ(f.len, 64U);
  EXPECT_TRUE(f.fd);
  const std::array<std::uint8_t, 4> tick{0x78, 0x56, 0x34, 0x12};
  const std::array<std::uint8_t, 4> x{0x10, 0x27, 0x00, 0x00};
  const std::array<std::uint8_t, 4> y{0xFF, 0xFF, 0xFF, 0xFF};
  const std::array<std::uint8_t, 4> r{0x20, 0xA1, 0x07, 0x00};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(f.data[4 + i], tick[i]);
    EXPECT_EQ(f.data[8 + i], x[i]);
    EXPECT_EQ(f.data[12 + i], y[i]);
    EXPECT_EQ(f.data[52 + i], r[i]);
  }
}

TEST(ThrusterCmdCodec, RoundTripWithinHalfAnLsbAndSaturates) {
  std::mt19937 rng(7U);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    ThrusterCmdMsg m;
    for (int i = 0; i < 8; ++i) {
      m.command(i) = u(rng);
    }
    m.nav_tick = static_cast<std::uint32_t>(n);
    m.readiness = ThrusterReadiness::kEngaged;
    hal::CanFrame f;
    ASSERT_EQ(ThrusterCmdCodec::encode(m, static_cast<std::uint8_t>(n), f), EncodeStatus::kOk);
    ThrusterCmdMsg d;
    ASSERT_EQ(ThrusterCmdCodec::decode(f, d), DecodeStatus::kOk);
    EXPECT_EQ(d.nav_tick, m.nav_tick);
    EXPECT_EQ(d.readiness, m.readiness);
    for (int i = 0; i < 8; ++i) {
      EXPECT_LE(std::abs(d.command(i) - m.command(i)), 0.5 / 32767.0 + 1e-15);
    }
  }
  ThrusterCmdMsg big;
  big.command(0) = 1.5;
  big.command(1) = -7.0;
  big.command(2) = 1.0;
  hal::CanFrame f;
  ASSERT_EQ(ThrusterCmdCodec::encode(big, 0U, f), EncodeStatus::kSaturated);
  ThrusterCmdMsg d;
  ASSERT_EQ(ThrusterCmdCodec::decode(f, d), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(d.command(0), 1.0);
  EXPECT_DOUBLE_EQ(d.command(1), -1.0);
  EXPECT_DOUBLE_EQ(d.command(2), 1.0);
}

TEST(Codecs, NonFiniteIsRefusedAndTheFrameLeftAlone) {
  hal::CanFrame f;
  f.id = 0x7FFU;
  f.data[0] = 0x5AU;
  const hal::CanFrame before = f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  NavStateMsg n;
  n.nu(4) = nan;
  EXPECT_EQ(NavStateCodec::encode(n, 0U, f), EncodeStatus::kNonFinite);
  ThrusterCmdMsg t;
  t.command(7) = -inf;
  EXPECT_EQ(ThrusterCmdCodec::encode(t, 0U, f), EncodeStatus::kNonFinite);
  EscFeedbackMsg e;
  e.thrust_N(0) = nan;
  EXPECT_EQ(EscFeedbackCodec::encode(e, 0U, f), EncodeStatus::kNonFinite);
  EXPECT_EQ(f.id, before.id);
  EXPECT_EQ(f.data, before.data);
}

TEST(NavStateCodec, QuantisationBoundsWrapAndDeterminism) {
  std::mt19937 rng(11U);
  std::uniform_real_distribution<double> pos(-1e5, 1e5);
  std::uniform_real_distribution<double> ang(-30.0, 30.0);
  std::uniform_real_distribution<double> pitch(-1.5707963, 1.5707963);
  std::uniform_real_distribution<double> vel(-50.0, 50.0);
  std::uniform_real_distribution<double> rate(-20.0, 20.0);
  for (int n = 0; n < 2000; ++n) {
    NavStateMsg m;
    for (int i = 0; i < 3; ++i) {
      m.eta(i) = pos(rng);
      m.nu(i) = vel(rng);
      m.nu(3 + i) = rate(rng);
    }
    m.eta(3) = ang(rng);
    m.eta(4) = pitch(rng);
    m.eta(5) = ang(rng);
    hal::CanFrame f;
    hal::CanFrame again;
    ASSERT_EQ(NavStateCodec::encode(m, 5U, f), EncodeStatus::kOk);
    ASSERT_EQ(NavStateCodec::encode(m, 5U, again), EncodeStatus::kOk);
    ASSERT_EQ(f.data, again.data);  // pure: same input, same bits
    NavStateMsg d;
    ASSERT_EQ(NavStateCodec::decode(f, d), DecodeStatus::kOk);
    for (int i = 0; i < 6; ++i) {
      double err_eta = d.eta(i) - m.eta(i);
      if (i == kWireRoll || i == kWireYaw) {
        EXPECT_GT(d.eta(i), -std::numbers::pi - 1e-7);
        EXPECT_LE(d.eta(i), std::numbers::pi + 1e-7);
        err_eta = std::remainder(err_eta, 2.0 * std::numbers::pi);
      }
      EXPECT_LE(std::abs(err_eta),
                0.5 * NavStateCodec::format(i).factor * (1 + 1e-9) + 1e-9 * std::abs(m.eta(i)));
      EXPECT_LE(std::abs(d.nu(i) - m.nu(i)), 0.5 * NavStateCodec::format(6 + i).factor * (1 + 1e-9));
    }
    // Decoding twice and re-encoding the decoded value is a fixed point (bit-identical HIL replays).
    hal::CanFrame re;
    ASSERT_EQ(NavStateCodec::encode(d, 5U, re), EncodeStatus::kOk);
    ASSERT_EQ(re.data, f.data);
  }
}

TEST(NavStateCodec, SaturatesOutsideTheEnvelopeButStaysDecodable) {
  NavStateMsg m;
  m.eta(kWireX) = 3e5;
  m.eta(kWirePitch) = 2.0;
  m.nu(0) = -80.0;
  hal::CanFrame f;
  ASSERT_EQ(NavStateCodec::encode(m, 0U, f), EncodeStatus::kSaturated);
  NavStateMsg d;
  ASSERT_EQ(NavStateCodec::decode(f, d), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(d.eta(kWireX), 1e5);
  EXPECT_NEAR(d.eta(kWirePitch), 1.5707964, 1e-12);
  EXPECT_DOUBLE_EQ(d.nu(0), -50.0);
}

TEST(StatusAndEStop, RoundTripAndEnumRanges) {
  ControllerStatusMsg s;
  s.state = ControllerState::kFault;
  s.fault_flags = 0x80000001U;
  s.overrun_count = 4'000'000'000U;
  s.worst_step_us = 987U;
  s.tick = 0xDEADBEEFU;
  s.rx = summarize(RxCounters{1U, 2U, 3U, 4U, 70'000U, 6U, 7U});
  EXPECT_EQ(s.rx.stale, 65535U);  // saturated
  hal::CanFrame f;
  ASSERT_EQ(ControllerStatusCodec::encode(s, 9U, f), EncodeStatus::kOk);
  ControllerStatusMsg d;
  ASSERT_EQ(ControllerStatusCodec::decode(f, d), DecodeStatus::kOk);
  EXPECT_EQ(d.state, s.state);
  EXPECT_EQ(d.fault_flags, s.fault_flags);
  EXPECT_EQ(d.overrun_count, s.overrun_count);
  EXPECT_EQ(d.worst_step_us, s.worst_step_us);
  EXPECT_EQ(d.tick, s.tick);
  EXPECT_EQ(d.rx.bad_length, 2U);
  EXPECT_EQ(d.rx.unknown_id, 7U);

  EStopArmMsg e;
  e.command = OperatorCommand::kEStop;
  ASSERT_EQ(EStopArmCodec::encode(e, 15U, f), EncodeStatus::kOk);
  EXPECT_FALSE(f.fd);
  EXPECT_EQ(f.len, 3U);
  EStopArmMsg de;
  ASSERT_EQ(EStopArmCodec::decode(f, de), DecodeStatus::kOk);
  EXPECT_EQ(de.command, OperatorCommand::kEStop);
  e.command = static_cast<OperatorCommand>(3);
  EXPECT_EQ(EStopArmCodec::encode(e, 0U, f), EncodeStatus::kNonFinite);
}

TEST(Codecs, WrongIdentifierOrExtendedFrameIsNotDecoded) {
  hal::CanFrame f;
  ASSERT_EQ(EscFeedbackCodec::encode(EscFeedbackMsg{}, 0U, f), EncodeStatus::kOk);
  EscFeedbackMsg d;
  hal::CanFrame ext = f;
  ext.extended = true;
  EXPECT_EQ(EscFeedbackCodec::decode(ext, d), DecodeStatus::kWrongId);
  NavStateMsg n;
  EXPECT_EQ(NavStateCodec::decode(f, n), DecodeStatus::kWrongId);
}

TEST(AliveCounter, CountsModulo16) {
  AliveCounter c;
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(c.next(), static_cast<std::uint8_t>(i % 16));
  }
}

}  // namespace
}  // namespace auv::protocol
