// InProcessBusTest.cpp — the in-process bus behaves like a CAN bus with SocketCAN loopback: every other
// port gets each frame, the sender does not (unless asked), order is kept, a full receive ring makes
// the send would-block and counted without partial delivery, and protocol frames survive the trip.
#include <gtest/gtest.h>

#include <array>

#include "hal/inproc/InProcessBus.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/RxChannel.hpp"

namespace auv::hal {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t first_byte = 0U) {
  CanFrame f;
  f.id = id;
  f.len = 8U;
  f.data[0] = first_byte;
  return f;
}

TEST(InProcessBus, DeliversToEveryOtherPortNotToTheSender) {
  InProcessBus bus;
  InProcessPort a;
  InProcessPort b;
  InProcessPort c;
  ASSERT_TRUE(bus.attach(a));
  ASSERT_TRUE(bus.attach(b));
  ASSERT_TRUE(bus.attach(c));
  bus.setTimeNs(42U);
  ASSERT_EQ(a.send(frame(0x123U, 7U)), IoResult::kOk);
  CanFrame got;
  for (InProcessPort* p : {&b, &c}) {
    ASSERT_EQ(p->receive(got), IoResult::kOk);
    EXPECT_EQ(got.id, 0x123U);
    EXPECT_EQ(got.data[0], 7U);
    EXPECT_EQ(got.timestamp_ns, 42U);
    EXPECT_EQ(p->receive(got), IoResult::kWouldBlock);
  }
  EXPECT_EQ(a.receive(got), IoResult::kWouldBlock);  // CAN_RAW default: no own messages

  a.setReceiveOwn(true);
  ASSERT_EQ(a.send(frame(0x124U)), IoResult::kOk);
  ASSERT_EQ(a.receive(got), IoResult::kOk);
  EXPECT_EQ(got.id, 0x124U);
  EXPECT_TRUE(a.status().link_up);
}

TEST(InProcessBus, PreservesSendOrderAcrossSenders) {
  InProcessBus bus;
  InProcessPort a;
  InProcessPort b;
  InProcessPort rx;
  ASSERT_TRUE(bus.attach(a) && bus.attach(b) && bus.attach(rx));
  for (std::uint8_t i = 0; i < 20U; ++i) {
    InProcessPort& tx = (i % 3U == 0U) ? b : a;
    ASSERT_EQ(tx.send(frame(0x100U + i, i)), IoResult::kOk);
  }
  CanFrame got;
  for (std::uint8_t i = 0; i < 20U; ++i) {
    ASSERT_EQ(rx.receive(got), IoResult::kOk);
    EXPECT_EQ(got.data[0], i);
  }
}

TEST(InProcessBus, FullRingWouldBlockCountsAndDeliversToNobody) {
  InProcessBus bus;
  InProcessPort tx;
  InProcessPort slow;
  InProcessPort fast;
  ASSERT_TRUE(bus.attach(tx) && bus.attach(slow) && bus.attach(fast));
  CanFrame got;
  for (std::size_t i = 0; i < kInProcessRxDepth; ++i) {
    ASSERT_EQ(tx.send(frame(0x10U)), IoResult::kOk) << i;
    ASSERT_EQ(fast.receive(got), IoResult::kOk);  // fast keeps up, slow does not
  }
  EXPECT_EQ(slow.pending(), kInProcessRxDepth);
  EXPECT_EQ(tx.send(frame(0x11U)), IoResult::kWouldBlock);
  EXPECT_EQ(tx.send(frame(0x12U)), IoResult::kWouldBlock);
  EXPECT_EQ(tx.status().tx_dropped, 2U);
  EXPECT_EQ(fast.pending(), 0U);  // all-or-nothing
  ASSERT_EQ(slow.receive(got), IoResult::kOk);
  EXPECT_EQ(tx.send(frame(0x13U)), IoResult::kOk);
  ASSERT_EQ(fast.receive(got), IoResult::kOk);
  EXPECT_EQ(got.id, 0x13U);
  EXPECT_EQ(bus.framesSent(), kInProcessRxDepth + 1U);
}

TEST(InProcessBus, LinkDownMalformedAndCapacity) {
  InProcessBus bus;
  InProcessPort a;
  InProcessPort b;
  ASSERT_TRUE(bus.attach(a));
  ASSERT_TRUE(bus.attach(b));
  EXPECT_FALSE(bus.attach(a));  // already attached
  b.setLinkUp(false);
  EXPECT_FALSE(b.status().link_up);
  CanFrame got;
  EXPECT_EQ(b.send(frame(1U)), IoResult::kError);
  EXPECT_EQ(a.send(frame(1U)), IoResult::kOk);  // nobody listening is fine on CAN with loopback
  EXPECT_EQ(b.receive(got), IoResult::kError);
  b.setLinkUp(true);
  EXPECT_EQ(b.receive(got), IoResult::kWouldBlock);  // nothing was delivered while down

  CanFrame bad = frame(0x800U);  // 12 bits in a standard ID
  EXPECT_EQ(a.send(bad), IoResult::kError);
  bad = frame(0x1U);
  bad.len = 12U;  // > 8 without the FD flag
  EXPECT_EQ(a.send(bad), IoResult::kError);
  bad.fd = true;
  bad.len = 13U;  // no FD DLC for 13
  EXPECT_EQ(a.send(bad), IoResult::kError);

  InProcessPort unattached;
  EXPECT_EQ(unattached.send(frame(1U)), IoResult::kError);
  EXPECT_FALSE(unattached.status().link_up);

  {
    std::array<InProcessPort, kInProcessMaxPorts> more;
    std::size_t ok = 0;
    for (InProcessPort& p : more) {
      ok += bus.attach(p) ? 1U : 0U;
    }
    EXPECT_EQ(ok, kInProcessMaxPorts - 2U);
    EXPECT_EQ(bus.portCount(), kInProcessMaxPorts);
  }
  EXPECT_EQ(bus.portCount(), 2U);  // destroyed ports detached themselves
  EXPECT_EQ(a.send(frame(2U)), IoResult::kOk);
  EXPECT_EQ(b.receive(got), IoResult::kOk);
}

TEST(InProcessBus, PortOutlivingTheBusIsDetached) {
  InProcessPort a;
  {
    InProcessBus bus;
    ASSERT_TRUE(bus.attach(a));
    EXPECT_TRUE(a.attached());
  }
  EXPECT_FALSE(a.attached());
  EXPECT_EQ(a.send(frame(1U)), IoResult::kError);
}

TEST(InProcessBus, ProtocolFramesArriveBitIdentical) {
  InProcessBus bus;
  InProcessPort sim;
  InProcessPort fw;
  ASSERT_TRUE(bus.attach(sim) && bus.attach(fw));
  protocol::RxChannel<protocol::NavStateCodec> nav(5'000'000U);
  for (std::uint32_t k = 0; k < 40U; ++k) {
    protocol::NavStateMsg m;
    m.tick = k;
    m.eta(protocol::kWireZ) = 0.01 * k;
    m.nu(0) = 1.5;
    CanFrame out;
    ASSERT_EQ(protocol::NavStateCodec::encode(m, static_cast<std::uint8_t>(k), out),
              protocol::EncodeStatus::kOk);
    bus.setTimeNs(k * 1'000'000ULL);
    ASSERT_EQ(sim.send(out), IoResult::kOk);
    CanFrame in;
    ASSERT_EQ(fw.receive(in), IoResult::kOk);
    EXPECT_EQ(in.data, out.data);
    ASSERT_EQ(nav.onFrame(in, in.timestamp_ns), protocol::RxResult::kAccepted);
    protocol::NavStateMsg d;
    ASSERT_EQ(nav.latest(in.timestamp_ns, d), protocol::Freshness::kFresh);
    EXPECT_EQ(d.tick, k);
  }
  EXPECT_EQ(nav.counters().accepted, 40U);
}

}  // namespace
}  // namespace auv::hal
