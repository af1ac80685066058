// SocketCanPortTest.cpp — SocketCanPort on a real kernel CAN stack (vcan0 on the host or inside the
// vcan-run UML guest): classic and FD frames between two ports, filters, timestamps, error frames as
// status, receive-queue overflow, link down → kError, reconnect after the interface returns.
#include "hal/linux/SocketCanPort.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/linux/MonotonicClock.hpp"
#include "tests/hal/linux/VcanTestSupport.hpp"

namespace auv::hal::linux_backend {
namespace {

using test::canInterface;
using test::defaultConfig;
using test::makeFrame;
using test::receiveWithin;

class SocketCanPortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ifname_ = canInterface();
    SocketCanOpenResult r = a_.open();
    ASSERT_TRUE(r.ok()) << ifname_ << ": " << toString(r.error) << " errno " << r.sys_errno;
    r = b_.open();
    ASSERT_TRUE(r.ok()) << toString(r.error);
  }
  void TearDown() override {
    // Leave the interface as we found it for the next test in this boot.
    static_cast<void>(test::shell("ip link set dev " + ifname_ + " up 2>/dev/null"));
  }

  std::string ifname_ = canInterface();
  SocketCanPort a_{defaultConfig(ifname_)};
  SocketCanPort b_{defaultConfig(ifname_)};
  MonotonicClock clock_;
};

void expectSameFrame(const CanFrame& sent, const CanFrame& got) {
  EXPECT_EQ(got.id, sent.id);
  EXPECT_EQ(got.len, sent.len);
  EXPECT_EQ(got.fd, sent.fd);
  EXPECT_EQ(got.extended, sent.extended);
  for (std::size_t i = 0U; i < sent.len; ++i) {
    EXPECT_EQ(got.data[i], sent.data[i]) << "byte " << i;
  }
}

TEST(SocketCanPortOpen, ReportsWhyItCannotOpen) {
  SocketCanPort missing(defaultConfig("nosuchcan7"));
  EXPECT_EQ(missing.open().error, SocketCanOpenError::kNoSuchInterface);
  EXPECT_FALSE(missing.status().link_up);
  EXPECT_EQ(missing.send(makeFrame(0x10U, 1U)), IoResult::kError);

  SocketCanPort too_long(defaultConfig("a-name-longer-than-15"));
  EXPECT_EQ(too_long.open().error, SocketCanOpenError::kInvalidName);

  SocketCanPort not_can(defaultConfig("lo"));
  EXPECT_EQ(not_can.open().error, SocketCanOpenError::kNotCanInterface);

  std::vector<CanIdFilter> many(kMaxCanFilters + 1U);
  SocketCanConfig config = defaultConfig(canInterface());
  config.filters = many;
  SocketCanPort overfull(config);
  EXPECT_EQ(overfull.open().error, SocketCanOpenError::kTooManyFilters);
}

TEST_F(SocketCanPortTest, ClassicFramesReachTheOtherSocketButNotTheSender) {
  ASSERT_TRUE(a_.status().link_up);
  const CanFrame standard = makeFrame(0x123U, 8U);
  const CanFrame extended = makeFrame(0x1ABCDE12U, 3U, false, true, 40U);
  const CanFrame empty = makeFrame(0x7FFU, 0U);
  for (const CanFrame& f : {standard, extended, empty}) {
    ASSERT_EQ(a_.send(f), IoResult::kOk);
    CanFrame got;
    ASSERT_EQ(receiveWithin(b_, got), IoResult::kOk);
    expectSameFrame(f, got);
  }
  CanFrame own;
  EXPECT_EQ(a_.receive(own), IoResult::kWouldBlock) << "own frames must not come back";
}

TEST_F(SocketCanPortTest, FdFramesTravelWhenTheInterfaceIsFdCapable) {
  ASSERT_TRUE(a_.diagnostics().fd_enabled) << "vcan has MTU 72 (CANFD_MTU)";
  for (const std::uint8_t len : {std::uint8_t{64U}, std::uint8_t{12U}, std::uint8_t{8U}}) {
    const CanFrame f = makeFrame(0x321U, len, true, false, len);
    ASSERT_EQ(a_.send(f), IoResult::kOk);
    CanFrame got;
    ASSERT_EQ(receiveWithin(b_, got), IoResult::kOk);
    expectSameFrame(f, got);
  }
}

TEST_F(SocketCanPortTest, ClassicOnlyPortRefusesFdAndDoesNotSeeFdFrames) {
  SocketCanConfig config = defaultConfig(ifname_);
  config.enable_fd = false;
  SocketCanPort classic(config);
  ASSERT_TRUE(classic.open().ok());
  EXPECT_FALSE(classic.diagnostics().fd_enabled);

  EXPECT_EQ(classic.send(makeFrame(0x55U, 16U, true)), IoResult::kError);
  EXPECT_EQ(classic.diagnostics().tx_invalid, 1U);
  EXPECT_TRUE(classic.status().link_up) << "a refused frame is not a link fault";

  ASSERT_EQ(a_.send(makeFrame(0x56U, 16U, true)), IoResult::kOk);
  ASSERT_EQ(a_.send(makeFrame(0x57U, 4U)), IoResult::kOk);
  CanFrame got;
  ASSERT_EQ(receiveWithin(classic, got), IoResult::kOk);
  EXPECT_EQ(got.id, 0x57U) << "the FD frame must have been filtered by the kernel";
  EXPECT_FALSE(got.fd);
}

TEST_F(SocketCanPortTest, InvalidFramesAreRefusedBeforeTheKernel) {
  EXPECT_EQ(a_.send(makeFrame(0x800U, 1U)), IoResult::kError);                    // > 11 bits, not extended
  EXPECT_EQ(a_.send(makeFrame(0x20000000U, 1U, false, true)), IoResult::kError);  // > 29 bits
  EXPECT_EQ(a_.send(makeFrame(0x10U, 9U)), IoResult::kError);                     // classic > 8 bytes
  EXPECT_EQ(a_.send(makeFrame(0x10U, 13U, true)), IoResult::kError);              // not an FD length
  EXPECT_EQ(a_.diagnostics().tx_invalid, 4U);
  EXPECT_TRUE(a_.status().link_up);
  CanFrame got;
  EXPECT_EQ(b_.receive(got), IoResult::kWouldBlock) << "nothing may have reached the bus";
}

TEST_F(SocketCanPortTest, FiltersPassOnlyOurIds) {
  const std::vector<CanIdFilter> filters{
      {0x100U, 0x7F0U, false},           // 0x100…0x10F, standard only
      {0x18FF0010U, 0x1FFFFFFFU, true},  // one extended id
      {0x7E0U, 0x7FFU, false},           // end marker
  };
  SocketCanConfig config = defaultConfig(ifname_);
  config.filters = filters;
  SocketCanPort filtered(config);
  ASSERT_TRUE(filtered.open().ok());

  test::RawPeer peer(ifname_);
  ASSERT_TRUE(peer.ok());
  ASSERT_EQ(a_.send(makeFrame(0x105U, 2U)), IoResult::kOk);                    // pass
  ASSERT_EQ(a_.send(makeFrame(0x205U, 2U)), IoResult::kOk);                    // other id
  ASSERT_EQ(a_.send(makeFrame(0x105U, 2U, false, true)), IoResult::kOk);       // same number, 29-bit
  ASSERT_EQ(a_.send(makeFrame(0x18FF0010U, 5U, false, true)), IoResult::kOk);  // pass
  ASSERT_EQ(a_.send(makeFrame(0x18FF0011U, 5U, false, true)), IoResult::kOk);  // other extended
  ASSERT_EQ(a_.send(makeFrame(0x10FU, 64U, true)), IoResult::kOk);             // pass (FD)
  ASSERT_TRUE(peer.sendRaw(0x101U | CAN_RTR_FLAG, {}, 0U));                    // RTR never matches
  ASSERT_EQ(a_.send(makeFrame(0x7E0U, 1U)), IoResult::kOk);                    // marker

  std::vector<std::uint32_t> ids;
  for (int i = 0; i < 10; ++i) {
    CanFrame got;
    ASSERT_EQ(receiveWithin(filtered, got), IoResult::kOk) << "after " << ids.size() << " frames";
    ids.push_back(got.id);
    if (got.id == 0x7E0U) {
      break;
    }
  }
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x105U, 0x18FF0010U, 0x10FU, 0x7E0U}));
  EXPECT_EQ(filtered.diagnostics().rx_ignored, 0U) << "the kernel filtered, not us";
}

TEST_F(SocketCanPortTest, ReceiveTimestampsAreMonotonicClockTimes) {
  const std::uint64_t before_ns = clock_.nowNs();
  constexpr int kFrames = 20;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(a_.send(makeFrame(0x200U + static_cast<std::uint32_t>(i), 1U)), IoResult::kOk);
  }
  std::uint64_t previous_ns = 0U;
  for (int i = 0; i < kFrames; ++i) {
    CanFrame got;
    ASSERT_EQ(receiveWithin(b_, got), IoResult::kOk);
    const std::uint64_t after_ns = clock_.nowNs();
    ASSERT_NE(got.timestamp_ns, 0U) << "frame " << i << " has no timestamp";
    EXPECT_GE(got.timestamp_ns, before_ns) << "stamped before it was sent: wrong clock?";
    EXPECT_LE(got.timestamp_ns, after_ns) << "stamped in the future: wrong clock?";
    EXPECT_GE(got.timestamp_ns, previous_ns) << "timestamps went backwards at frame " << i;
    previous_ns = got.timestamp_ns;
  }
}

TEST_F(SocketCanPortTest, ErrorFramesBecomeStatusNotData) {
  test::RawPeer peer(ifname_);
  ASSERT_TRUE(peer.ok());
  // A peer may inject error frames on vcan; the kernel delivers them through the error filter only.
  std::array<std::uint8_t, 8> detail{};
  ASSERT_TRUE(peer.sendRaw(CAN_ERR_FLAG | CAN_ERR_BUSOFF, detail));
  detail[1] = CAN_ERR_CRTL_TX_PASSIVE;
  ASSERT_TRUE(peer.sendRaw(CAN_ERR_FLAG | CAN_ERR_CRTL, detail));
  detail[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  ASSERT_TRUE(peer.sendRaw(CAN_ERR_FLAG | CAN_ERR_CRTL, detail));
  ASSERT_EQ(a_.send(makeFrame(0x42U, 1U)), IoResult::kOk);

  CanFrame got;
  ASSERT_EQ(receiveWithin(b_, got), IoResult::kOk);
  EXPECT_EQ(got.id, 0x42U) << "error frames must be consumed, not returned as data";
  CanPortStatus s = b_.status();
  EXPECT_EQ(s.error_frames, 3U);
  EXPECT_TRUE(s.bus_off);
  EXPECT_TRUE(s.error_passive);
  EXPECT_EQ(s.rx_overflows, 1U);

  detail[1] = 0U;
  ASSERT_TRUE(peer.sendRaw(CAN_ERR_FLAG | CAN_ERR_RESTARTED, detail));
  EXPECT_EQ(receiveWithin(b_, got, std::chrono::milliseconds(200)), IoResult::kWouldBlock);
  s = b_.status();
  EXPECT_EQ(s.error_frames, 4U);
  EXPECT_FALSE(s.bus_off) << "controller restart clears bus-off";
  EXPECT_FALSE(s.error_passive);

  SocketCanConfig quiet = defaultConfig(ifname_);
  quiet.receive_error_frames = false;
  SocketCanPort deaf(quiet);
  ASSERT_TRUE(deaf.open().ok());
  ASSERT_TRUE(peer.sendRaw(CAN_ERR_FLAG | CAN_ERR_BUSOFF, detail));
  EXPECT_EQ(deaf.receive(got), IoResult::kWouldBlock);
  EXPECT_EQ(deaf.status().error_frames, 0U);
  EXPECT_FALSE(deaf.status().bus_off);
}

TEST_F(SocketCanPortTest, FullReceiveQueueIsCountedAsOverflow) {
  SocketCanConfig config = defaultConfig(ifname_);
  config.rx_buffer_bytes = 1U;  // the kernel raises it to its minimum (a handful of frames)
  SocketCanPort slow(config);
  ASSERT_TRUE(slow.open().ok());
  constexpr std::uint32_t kBurst = 300U;
  for (std::uint32_t i = 0U; i < kBurst; ++i) {
    ASSERT_EQ(a_.send(makeFrame(0x300U, 8U)), IoResult::kOk);
  }
  std::uint32_t received = 0U;
  CanFrame got;
  while (received < kBurst && receiveWithin(slow, got, std::chrono::milliseconds(300)) == IoResult::kOk) {
    ++received;
  }
  // The kernel reports its drop counter with the next frame it manages to queue: send one more.
  ASSERT_EQ(a_.send(makeFrame(0x301U, 1U)), IoResult::kOk);
  ASSERT_EQ(receiveWithin(slow, got), IoResult::kOk);
  EXPECT_EQ(got.id, 0x301U);
  const std::uint32_t drops = slow.diagnostics().rx_socket_drops;
  std::printf("receive queue at minimum SO_RCVBUF: %u of %u frames delivered, %u dropped by the kernel\n",
              received, kBurst, drops);
  EXPECT_GT(drops, 0U) << "a minimum receive buffer must overflow under a 300-frame burst";
  EXPECT_EQ(slow.status().rx_overflows, drops);
  EXPECT_EQ(received + drops, kBurst) << "every frame is either delivered or counted";
}

TEST_F(SocketCanPortTest, LinkDownIsAnErrorAndReconnectRestoresTraffic) {
  AUV_REQUIRE_SHELL("ip link set dev " + ifname_ + " down");
  EXPECT_EQ(a_.send(makeFrame(0x10U, 1U)), IoResult::kError);
  EXPECT_FALSE(a_.status().link_up);
  EXPECT_EQ(a_.diagnostics().last_errno, ENETDOWN);
  CanFrame got;
  EXPECT_EQ(b_.receive(got), IoResult::kError) << "the kernel reports ENETDOWN to bound sockets";
  EXPECT_FALSE(b_.status().link_up);
  EXPECT_EQ(a_.send(makeFrame(0x10U, 1U)), IoResult::kError) << "stays down without a syscall";

  const std::uint64_t t0 = 1'000'000'000U;
  EXPECT_FALSE(a_.service(t0));
  EXPECT_EQ(a_.diagnostics().reconnect_attempts, 1U);
  EXPECT_EQ(a_.lastOpenResult().error, SocketCanOpenError::kInterfaceDown);
  EXPECT_FALSE(a_.service(t0 + 1'000'000U));
  EXPECT_EQ(a_.diagnostics().reconnect_attempts, 1U) << "attempts are rate-limited";

  AUV_REQUIRE_SHELL("ip link set dev " + ifname_ + " up");
  EXPECT_TRUE(a_.service(t0 + kDefaultReconnectIntervalNs));
  EXPECT_TRUE(b_.service(t0 + kDefaultReconnectIntervalNs));
  EXPECT_EQ(a_.status().reconnects, 1U);
  EXPECT_EQ(b_.status().reconnects, 1U);
  const CanFrame f = makeFrame(0x11U, 8U);
  ASSERT_EQ(a_.send(f), IoResult::kOk);
  ASSERT_EQ(receiveWithin(b_, got), IoResult::kOk);
  expectSameFrame(f, got);
}

TEST_F(SocketCanPortTest, SupervisionNoticesARecreatedInterfaceWithoutTraffic) {
  // An unplugged USB adapter comes back as a new device (new ifindex): the old socket is dead.
  const std::uint64_t t0 = 5'000'000'000U;
  EXPECT_TRUE(a_.service(t0));
  AUV_REQUIRE_SHELL("ip link del dev " + ifname_);
  AUV_REQUIRE_SHELL("ip link add dev " + ifname_ + " type vcan && ip link set up dev " + ifname_);
  const std::uint64_t t1 = t0 + kDefaultReconnectIntervalNs;
  EXPECT_TRUE(a_.service(t1)) << "service() must find the new device and re-open on it";
  EXPECT_EQ(a_.status().reconnects, 1U);
  EXPECT_TRUE(b_.service(t1));
  const CanFrame f = makeFrame(0x12U, 2U);
  ASSERT_EQ(a_.send(f), IoResult::kOk);
  CanFrame got;
  ASSERT_EQ(receiveWithin(b_, got), IoResult::kOk);
  expectSameFrame(f, got);
}

TEST_F(SocketCanPortTest, WaitReadableWakesForAFrameAndTimesOutWithout) {
  EXPECT_EQ(b_.waitReadable(20'000'000U), hal::WaitResult::kTimeout) << "nothing pending";
  ASSERT_EQ(a_.send(makeFrame(0x13U, 1U)), IoResult::kOk);
  EXPECT_EQ(b_.waitReadable(2'000'000'000U), hal::WaitResult::kReadable);
  CanFrame got;
  EXPECT_EQ(b_.receive(got), IoResult::kOk);
  EXPECT_EQ(b_.receive(got), IoResult::kWouldBlock) << "receive() itself never waits";
}

TEST_F(SocketCanPortTest, ClosedPortStaysClosed) {
  a_.close();
  EXPECT_FALSE(a_.service(10'000'000'000U));
  EXPECT_EQ(a_.diagnostics().reconnect_attempts, 0U);
  EXPECT_EQ(a_.send(makeFrame(0x10U, 1U)), IoResult::kError);
}

}  // namespace
}  // namespace auv::hal::linux_backend
