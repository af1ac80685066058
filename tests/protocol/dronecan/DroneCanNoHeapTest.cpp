// DroneCanNoHeapTest.cpp — "no heap after init" for the DroneCAN codec (docs/architecture.md §5): a
// counting global operator new proves that encoding RawCommand and esc.Status (classic and CAN FD) and
// receiving them through the receivers never allocate.
#include <gtest/gtest.h>

#include "../../support/CountingAllocator.hpp"
#include "protocol/dronecan/DroneCan.hpp"

namespace auv::protocol::dronecan {
namespace {

TEST(DroneCanNoHeap, EncodeAndReceiveNeverAllocate) {
  EscStatusReceiver status_rx(100'000'000U);
  RawCommandReceiver raw_rx(100'000'000U);
  const long before = auv::test::allocationCount();
  for (std::uint32_t k = 0; k < 1000U; ++k) {
    const Transport t = (k % 2U == 0U) ? Transport::kClassic : Transport::kFd;
    const auto tid = static_cast<std::uint8_t>(k);
    RawCommandMsg cmd;
    cmd.count = static_cast<std::uint8_t>(1U + k % kMaxRawCommands);
    for (std::size_t i = 0; i < cmd.count; ++i) {
      cmd.cmd[i] = toRawCommand(0.001 * static_cast<double>(k) - 0.5);
    }
    TxFrames tx;
    ASSERT_TRUE(encodeRawCommand(cmd, 8U, 10U, tid, t, tx));
    RawCommandMsg got_cmd;
    std::uint8_t node = 0U;
    bool done = false;
    for (std::size_t i = 0; i < tx.count; ++i) {
      done = raw_rx.offer(tx.frame[i], k * 1'000'000ULL, got_cmd, node);
    }
    ASSERT_TRUE(done);
    ASSERT_EQ(got_cmd.count, cmd.count);

    EscStatusMsg st;
    st.error_count = k;
    st.voltage_V = 16.0F;
    st.esc_index = static_cast<std::uint8_t>(k % 8U);
    ASSERT_TRUE(encodeEscStatus(st, 16U, static_cast<std::uint8_t>(20U + k % 8U), tid, t, tx));
    EscStatusMsg got_st;
    done = false;
    for (std::size_t i = 0; i < tx.count; ++i) {
      done = status_rx.offer(tx.frame[i], k * 1'000'000ULL, got_st, node);
    }
    ASSERT_TRUE(done);
    ASSERT_EQ(got_st.error_count, k);
    static_cast<void>(toRxCounters(status_rx.counters()));
  }
  EXPECT_EQ(auv::test::allocationCount() - before, 0);
}

}  // namespace
}  // namespace auv::protocol::dronecan
