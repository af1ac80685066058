// SocketCanInteropTest.cpp — SocketCanPort against independent peers: can-utils' cansend and candump
// (run as separate processes on the same interface), and a measured (not asserted) frame round trip
// between two threads, the figure docs/realtime-and-can.md §6 quotes for UML (≈ 165 µs).
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/linux/MonotonicClock.hpp"
#include "hal/linux/SocketCanPort.hpp"
#include "tests/hal/linux/VcanTestSupport.hpp"

namespace auv::hal::linux_backend {
namespace {

using test::canInterface;
using test::defaultConfig;
using test::makeFrame;
using test::receiveWithin;

std::string tempPath(const char* stem) {
  return std::string(::testing::TempDir()) + stem + "." + std::to_string(::getpid());
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hex(const CanFrame& f) {
  std::string out;
  char byte[3];
  for (std::size_t i = 0U; i < f.len; ++i) {
    std::snprintf(byte, sizeof(byte), "%02X", f.data[i]);
    out += byte;
  }
  return out;
}

class SocketCanInteropTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::shell("command -v cansend >/dev/null && command -v candump >/dev/null")) {
      if (test::insideUml()) {
        FAIL() << "can-utils missing";
      }
      GTEST_SKIP() << "can-utils not installed";
    }
    ASSERT_TRUE(port_.open().ok());
  }
  std::string ifname_ = canInterface();
  SocketCanPort port_{defaultConfig(ifname_)};
};

TEST_F(SocketCanInteropTest, FramesFromCansendAreReceived) {
  struct Case {
    std::string text;
    CanFrame expected;
  };
  CanFrame classic = makeFrame(0x123U, 4U);
  classic.data = {0xDEU, 0xADU, 0xBEU, 0xEFU};
  CanFrame extended = makeFrame(0x18FF0010U, 1U, false, true);
  extended.data[0] = 0x01U;
  CanFrame fd = makeFrame(0x1A5U, 12U, true);
  for (std::uint8_t i = 0U; i < 12U; ++i) {
    fd.data[i] = static_cast<std::uint8_t>(0x11U * i);
  }
  const std::vector<Case> cases{
      {"123#DEADBEEF", classic},
      {"18FF0010#01", extended},
      {"1A5##1" + hex(fd), fd},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(test::shell("cansend " + ifname_ + " " + c.text)) << c.text;
    CanFrame got;
    ASSERT_EQ(receiveWithin(port_, got), IoResult::kOk) << c.text;
    EXPECT_EQ(got.id, c.expected.id) << c.text;
    EXPECT_EQ(got.extended, c.expected.extended) << c.text;
    EXPECT_EQ(got.fd, c.expected.fd) << c.text;
    EXPECT_EQ(hex(got), hex(c.expected)) << c.text;
    EXPECT_NE(got.timestamp_ns, 0U);
  }
}

TEST_F(SocketCanInteropTest, OurFramesAppearInCandumpLog) {
  const std::string log = tempPath("candump");
  const std::string pid = log + ".pid";
  // candump runs as an independent process; it only sees our frames through the kernel's loopback.
  ASSERT_TRUE(test::shell("timeout 60 candump -L " + ifname_ + ",0AB:7FF,0AC:7FF > " + log +
                          " 2>&1 & echo $! > " + pid));
  const CanFrame classic = makeFrame(0x0ABU, 5U);
  const CanFrame fd = makeFrame(0x0ACU, 16U, true, false, 9U);
  // candump needs a moment to bind: repeat the classic frame until it shows up (bounded), then send FD.
  bool ready = false;
  for (int i = 0; i < 500 && !ready; ++i) {
    ASSERT_EQ(port_.send(classic), IoResult::kOk);
    static_cast<void>(port_.waitReadable(20'000'000U));
    ready = readAll(log).find("0AB#") != std::string::npos;
  }
  ASSERT_TRUE(ready) << "candump never logged our frame: " << readAll(log);
  ASSERT_EQ(port_.send(fd), IoResult::kOk);
  bool fd_seen = false;
  for (int i = 0; i < 500 && !fd_seen; ++i) {
    static_cast<void>(port_.waitReadable(20'000'000U));
    fd_seen = readAll(log).find("0AC##") != std::string::npos;
  }
  static_cast<void>(test::shell("kill $(cat " + pid + ") 2>/dev/null"));
  const std::string text = readAll(log);
  std::printf("candump -L:\n%s", text.substr(0, 400).c_str());
  EXPECT_NE(text.find(ifname_ + " 0AB#" + hex(classic)), std::string::npos) << text;
  // FD lines are "id##<flags nibble><data>"; kernels ≥ 6.0 add CANFD_FDF (4) to our CANFD_BRS (1).
  const std::size_t fd_at = text.find(ifname_ + " 0AC##");
  ASSERT_NE(fd_at, std::string::npos) << text;
  const std::string fd_field = text.substr(fd_at + ifname_.size() + 6U);
  const unsigned flags = static_cast<unsigned>(std::stoul(fd_field.substr(0U, 1U), nullptr, 16));
  EXPECT_EQ(flags & 1U, 1U) << "bit-rate switch must be set: " << text;
  EXPECT_EQ(fd_field.substr(1U, 2U * fd.len), hex(fd)) << text;
  // Log lines are "(seconds.micros) iface id#data".
  EXPECT_EQ(text.rfind('(', 0), 0U) << text;
  std::remove(log.c_str());
  std::remove(pid.c_str());
}

TEST_F(SocketCanInteropTest, MeasureRoundTripBetweenTwoThreads) {
  SocketCanConfig echo_config = defaultConfig(ifname_);
  const std::vector<CanIdFilter> ping{{0x100U, 0x7FFU, false}};
  echo_config.filters = ping;
  SocketCanPort echo_port(echo_config);
  ASSERT_TRUE(echo_port.open().ok());
  SocketCanConfig main_config = defaultConfig(ifname_);
  const std::vector<CanIdFilter> pong{{0x101U, 0x7FFU, false}};
  main_config.filters = pong;
  SocketCanPort main_port(main_config);
  ASSERT_TRUE(main_port.open().ok());

  constexpr int kRounds = 300;
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    CanFrame f;
    while (!stop.load()) {
      if (receiveWithin(echo_port, f, std::chrono::milliseconds(100)) == IoResult::kOk) {
        f.id = 0x101U;
        static_cast<void>(echo_port.send(f));
      }
    }
  });
  MonotonicClock clock;
  std::vector<double> rtt_us;
  rtt_us.reserve(kRounds);
  int lost = 0;
  for (int i = 0; i < kRounds; ++i) {
    const std::uint64_t t0 = clock.nowNs();
    ASSERT_EQ(main_port.send(makeFrame(0x100U, 8U, false, false, static_cast<std::uint8_t>(i))),
              IoResult::kOk);
    CanFrame reply;
    if (receiveWithin(main_port, reply, std::chrono::milliseconds(1000)) != IoResult::kOk) {
      ++lost;
      continue;
    }
    rtt_us.push_back(static_cast<double>(clock.nowNs() - t0) / 1000.0);
    EXPECT_EQ(reply.data[0], static_cast<std::uint8_t>(i)) << "reply to another ping";
  }
  stop.store(true);
  echo.join();
  ASSERT_FALSE(rtt_us.empty());
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto at = [&](double q) {
    return rtt_us[static_cast<std::size_t>(q * static_cast<double>(rtt_us.size() - 1U))];
  };
  std::printf(
      "round trip over %s (%s), %zu rounds: min %.0f us, median %.0f us, p99 %.0f us, max %.0f us, "
      "lost %d\n",
      ifname_.c_str(), test::insideUml() ? "UML guest" : "host", rtt_us.size(), rtt_us.front(), at(0.5),
      at(0.99), rtt_us.back(), lost);
  RecordProperty("rtt_median_us", static_cast<int>(at(0.5)));
  RecordProperty("rtt_p99_us", static_cast<int>(at(0.99)));
  EXPECT_EQ(lost, 0) << "every ping must come back (no timing asserted)";
}

}  // namespace
}  // namespace auv::hal::linux_backend
