// ProtocolNoHeapTest.cpp — "no heap after init" for the codec and the receive path (docs/architecture.md §5):
// a counting global operator new proves encode, decode, dispatch and latest() never allocate.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "protocol/AliveCounter.hpp"
#include "protocol/BusSchedule.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/RxDispatcher.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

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
  const long before = g_allocations.load();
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
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace auv::protocol
