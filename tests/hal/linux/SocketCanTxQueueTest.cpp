// SocketCanTxQueueTest.cpp — what SocketCanPort::send() does when frames cannot leave: it must never
// block or retry, must count every dropped frame, and must not mistake a full queue for a dead link.
//
// Finding (kernel 6.1, vcan): vcan has no transmit queue to fill. It is an IFF_NO_QUEUE device (qdisc
// "noqueue") whose xmit hands each frame on synchronously inside send(), so `txqueuelen 1` changes
// nothing and even a pfifo of one packet drains at once: a burst is never refused. A real controller
// refuses when its mailboxes and the qdisc are full (ENOBUFS). To exercise that path for real we give
// vcan a token-bucket qdisc (tc tbf: a bus with a bit rate) so frames wait in a bounded queue:
//   - qdisc full            → dev_queue_xmit() drops → send() fails with ENOBUFS
//   - socket SO_SNDBUF full → frames waiting in the qdisc hold our send-buffer memory → EAGAIN
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "hal/linux/SocketCanPort.hpp"
#include "tests/hal/linux/VcanTestSupport.hpp"

namespace auv::hal::linux_backend {
namespace {

using test::canInterface;
using test::defaultConfig;
using test::makeFrame;
using test::receiveWithin;

struct BurstResult {
  std::uint32_t ok = 0U;
  std::uint32_t would_block = 0U;
  std::uint32_t error = 0U;
};

BurstResult burst(SocketCanPort& port, std::uint32_t count, bool fd = false) {
  BurstResult r;
  for (std::uint32_t i = 0U; i < count; ++i) {
    switch (port.send(makeFrame(0x200U, fd ? 64U : 8U, fd, false, static_cast<std::uint8_t>(i)))) {
      case IoResult::kOk:
        ++r.ok;
        break;
      case IoResult::kWouldBlock:
        ++r.would_block;
        break;
      case IoResult::kError:
        ++r.error;
        break;
    }
  }
  return r;
}

/// Drain `port`; returns frames received (stops after 300 ms of silence).
std::uint32_t drain(SocketCanPort& port) {
  std::uint32_t n = 0U;
  CanFrame f;
  while (n < 100000U && receiveWithin(port, f, std::chrono::milliseconds(300)) == IoResult::kOk) {
    ++n;
  }
  return n;
}

std::string readSysfs(const std::string& path) {
  std::ifstream in(path);
  std::string value;
  std::getline(in, value);
  return value;
}

class SocketCanTxQueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    original_txqueuelen_ = readSysfs("/sys/class/net/" + ifname_ + "/tx_queue_len");
    ASSERT_TRUE(sender_.open().ok());
    SocketCanConfig config = defaultConfig(ifname_);
    config.rx_buffer_bytes = 1U << 20U;  // capped by net.core.rmem_max; drops are counted anyway
    receiver_ = std::make_unique<SocketCanPort>(config);
    ASSERT_TRUE(receiver_->open().ok());
  }
  void TearDown() override {
    static_cast<void>(test::shell("tc qdisc del dev " + ifname_ + " root 2>/dev/null"));
    if (!original_txqueuelen_.empty()) {
      static_cast<void>(test::shell("ip link set dev " + ifname_ + " txqueuelen " + original_txqueuelen_));
    }
  }

  /// Frames the receiver saw, delivered or dropped by its own full receive queue.
  std::uint32_t receivedOrCounted() {
    const std::uint32_t drops_before = receiver_->diagnostics().rx_socket_drops;
    std::uint32_t got = drain(*receiver_);
    // The kernel reports receive-queue drops with the next queued frame: one marker from a fresh port.
    SocketCanPort marker(defaultConfig(ifname_));
    bool sent = false;
    // The marker may meet a still-full qdisc: retry here (a test helper, not the port) for up to 10 s.
    const bool opened = marker.open().ok();
    for (int i = 0; i < 200 && opened && !sent; ++i) {
      sent = marker.send(makeFrame(0x7FFU, 0U)) == IoResult::kOk;
      if (!sent) {
        static_cast<void>(receiver_->waitReadable(50'000'000U));
      }
    }
    if (sent) {
      CanFrame f;
      if (receiveWithin(*receiver_, f) == IoResult::kOk) {
        got += drain(*receiver_);  // the marker itself is not counted, frames after it are
      }
    }
    return got + (receiver_->diagnostics().rx_socket_drops - drops_before);
  }

  std::string ifname_ = canInterface();
  std::string original_txqueuelen_;
  SocketCanPort sender_{defaultConfig(ifname_)};
  std::unique_ptr<SocketCanPort> receiver_;
};

TEST_F(SocketCanTxQueueTest, VcanWithTxQueueLenOneNeverRefusesABurst) {
  AUV_REQUIRE_SHELL("ip link set dev " + ifname_ + " txqueuelen 1");
  constexpr std::uint32_t kBurst = 2000U;
  const BurstResult plain = burst(sender_, kBurst);
  const std::uint32_t seen_plain = receivedOrCounted();

  AUV_REQUIRE_SHELL("tc qdisc replace dev " + ifname_ + " root pfifo limit 1");
  const BurstResult pfifo = burst(sender_, kBurst);
  const std::uint32_t seen_pfifo = receivedOrCounted();

  std::printf("vcan txqueuelen 1, qdisc noqueue: %u ok, %u dropped (ENOBUFS/EAGAIN), %u errors\n", plain.ok,
              plain.would_block, plain.error);
  std::printf("vcan txqueuelen 1, pfifo limit 1: %u ok, %u dropped, %u errors\n", pfifo.ok, pfifo.would_block,
              pfifo.error);
  for (const BurstResult& r : {plain, pfifo}) {
    EXPECT_EQ(r.error, 0U);
    EXPECT_EQ(r.ok + r.would_block, kBurst);
  }
  EXPECT_EQ(sender_.status().tx_dropped, plain.would_block + pfifo.would_block);
  EXPECT_EQ(seen_plain, plain.ok) << "every accepted frame reached the other socket";
  EXPECT_EQ(seen_pfifo, pfifo.ok);
  EXPECT_TRUE(sender_.status().link_up);
}

TEST_F(SocketCanTxQueueTest, FullQdiscDropsWithEnobufsAndCounts) {
  // 8 kbit/s = 62 classic frames/s; 1600-byte bucket and queue = 100 frames each (skb->len is 16).
  AUV_REQUIRE_SHELL("tc qdisc replace dev " + ifname_ + " root tbf rate 8kbit burst 1600 limit 1600");
  constexpr std::uint32_t kBurst = 400U;
  const BurstResult r = burst(sender_, kBurst);
  std::printf("tbf queue of 100 frames, burst of %u: %u ok, %u dropped, last errno %d (%s)\n", kBurst, r.ok,
              r.would_block, sender_.diagnostics().last_errno,
              std::strerror(sender_.diagnostics().last_errno));
  EXPECT_EQ(r.error, 0U) << "a full queue is not an error";
  EXPECT_GT(r.would_block, 0U);
  EXPECT_GT(r.ok, 0U);
  EXPECT_EQ(r.ok + r.would_block, kBurst);
  EXPECT_EQ(sender_.status().tx_dropped, r.would_block) << "every refused frame is counted once";
  EXPECT_EQ(sender_.diagnostics().last_errno, ENOBUFS);
  EXPECT_TRUE(sender_.status().link_up) << "a full queue must not look like a dead link";
  // Local sockets get the loopback copy of each accepted frame at once (can_send), the bus later.
  EXPECT_EQ(receivedOrCounted(), r.ok);

  // Once the queue has drained, frames are accepted again (the port needs no reset).
  bool accepted = false;
  for (int i = 0; i < 200 && !accepted; ++i) {
    accepted = sender_.send(makeFrame(0x201U, 1U)) == IoResult::kOk;
    if (!accepted) {
      static_cast<void>(receiver_->waitReadable(50'000'000U));
    }
  }
  EXPECT_TRUE(accepted);
}

TEST_F(SocketCanTxQueueTest, FullSendBufferDropsWithEagainAndCounts) {
  // A long queue but the smallest socket send buffer: waiting frames hold our buffer memory.
  AUV_REQUIRE_SHELL("tc qdisc replace dev " + ifname_ + " root tbf rate 8kbit burst 160 limit 100000");
  SocketCanConfig config = defaultConfig(ifname_);
  config.tx_buffer_bytes = 1U;  // raised by the kernel to its minimum (SOCK_MIN_SNDBUF, ~4.6 kB)
  SocketCanPort tight(config);
  ASSERT_TRUE(tight.open().ok());
  constexpr std::uint32_t kBurst = 200U;
  const BurstResult r = burst(tight, kBurst);
  std::printf("minimum SO_SNDBUF behind a slow qdisc, burst of %u: %u ok, %u dropped, last errno %d (%s)\n",
              kBurst, r.ok, r.would_block, tight.diagnostics().last_errno,
              std::strerror(tight.diagnostics().last_errno));
  EXPECT_EQ(r.error, 0U);
  EXPECT_GT(r.would_block, 0U);
  EXPECT_EQ(tight.status().tx_dropped, r.would_block);
  EXPECT_EQ(tight.diagnostics().last_errno, EAGAIN);
  EXPECT_TRUE(tight.status().link_up);
}

}  // namespace
}  // namespace auv::hal::linux_backend
