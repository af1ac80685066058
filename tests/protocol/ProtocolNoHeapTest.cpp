// ProtocolNoHeapTest.cpp — "no heap after init" for the codec and the receive path (docs/architecture.md §5):
// a counting global operator new proves encode, decode, dispatch and latest() never allocate.
#include <gtest/gtest.h>

#include "../support/CountingAllocator.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/BusSchedule.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/RxDispatcher.hpp"

namespace auv::protocol {
namespace {

TEST(NoHeap, EncodeDecodeDispatchNeverAllocate) {
  RxChannel<NavStateCodec> nav(5'000'000U);
  RxChannel<ThrusterCmdCodec> cmd(5'000'000U);
  RxDispatcher<2> rx;
  ASSERT_TRUE(rx.attach(nav));
  ASSERT_TRUE(rx.attach(cmd));
  AliveCounter nav_counter;
  AliveCounter cmd_counter;
  const long before = auv::test::allocationCount();
  for (std::uint32_t k = 0; k < 1000U; ++k) {
    NavStateMsg n;
    n.tick = k;
    n.eta(kWireYaw) = 0.01 * k;
    hal::CanFrame f;
    ASSERT_EQ(NavStateCodec::encode(n, nav_counter.next(), f), EncodeStatus::kOk);
    ASSERT_EQ(rx.dispatch(f, k * 1'000'000ULL), RxResult::kAccepted);
    NavStateMsg got;
    ASSERT_EQ(nav.latest(k * 1'000'000ULL, got), Freshness::kFresh);
    ThrusterCmdMsg c;
    c.nav_tick = got.tick;
    ASSERT_EQ(ThrusterCmdCodec::encode(c, cmd_counter.next(), f), EncodeStatus::kOk);
    ASSERT_EQ(rx.dispatch(f, k * 1'000'000ULL), RxResult::kAccepted);
    static_cast<void>(rx.total());
  }
  EXPECT_EQ(auv::test::allocationCount() - before, 0);
}

}  // namespace
}  // namespace auv::protocol
