// DroneCanNodeNoHeapTest.cpp — "no heap after init" for the controller node with the DroneCAN ESC stack
// (docs/architecture.md §5, docs/dronecan.md §9): a counting global operator new proves that, once built,
// the node's ticks — receiving NavState, EStopArm and multi-frame esc.Status through the frame route, the
// health rules, RawCommand transfers at the divided rate plus the lock-step pacing frame, an e-stop's
// Standby at once, ControllerStatus — never allocate. The law is a stub (the core has its own no-heap tests).
#include <gtest/gtest.h>

#include "../support/CountingAllocator.hpp"
#include "app/ControllerNode.hpp"
#include "app/EscStack.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::app {
namespace {

namespace dc = protocol::dronecan;

class StubLaw final : public ControlLaw {
 public:
  const core::CoreOutput& step(const core::Measurement& /*m*/, std::uint64_t tick) override {
    out_.tick = tick;
    out_.allocation.command = core::ThrusterVector::Constant(0.3);
    return out_;
  }
  bool reset(const core::Vector6& /*eta*/) override { return true; }
  void setFaultedThrusters(std::uint8_t mask) override { last_mask = mask; }
  std::uint8_t last_mask = 0U;

 private:
  core::CoreOutput out_{};
};

TEST(DroneCanNodeNoHeap, TicksWithStatusRawCommandAndEStopNeverAllocate) {
  hal::InProcessBus bus;
  hal::InProcessPort node_port;
  hal::InProcessPort peer;
  ASSERT_TRUE(bus.attach(node_port));
  ASSERT_TRUE(bus.attach(peer));
  EscOutputConfig esc;
  esc.protocol = EscProtocol::kDroneCan;
  esc.dronecan.rate_divisor = 4U;
  EscStack stack(esc, 8, true);
  StubLaw law;
  ControllerNodeConfig cfg;
  cfg.lock_step = true;
  ControllerNode node(node_port, law, stack.output(), cfg, stack.health());
  protocol::AliveCounter nav_counter;
  protocol::AliveCounter op_counter;
  std::array<std::uint8_t, 8> tid{};
  hal::CanFrame sink{};
  const auto op = [&](protocol::OperatorCommand c) {
    protocol::EStopArmMsg m;
    m.command = c;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::EStopArmCodec::encode(m, op_counter.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(peer.send(f), hal::IoResult::kOk);
  };
  const long before = auv::test::allocationCount();
  for (std::uint32_t k = 0; k < 3000U; ++k) {
    const std::uint32_t e = k % 50U;  // each of the 8 ESCs reports every 50 samples, staggered
    if (e < 8U) {
      dc::EscStatusMsg st;
      st.esc_index = static_cast<std::uint8_t>(e);
      st.error_count = k > 2000U && e == 3U ? k : 0U;  // ESC 3 starts counting errors: slot 3 leaves
      dc::TxFrames frames;
      ASSERT_TRUE(dc::encodeEscStatus(st, 8U, static_cast<std::uint8_t>(20U + e), tid[e]++,
                                      dc::Transport::kClassic, frames));
      for (std::size_t i = 0; i < frames.count; ++i) {
        ASSERT_EQ(peer.send(frames.frame[i]), hal::IoResult::kOk);
      }
    }
    if (k == 20U) {
      op(protocol::OperatorCommand::kDisarm);
    }
    if (k == 30U || k == 1600U) {
      op(protocol::OperatorCommand::kArm);
    }
    if (k == 1501U) {  // off the divisor grid: the Standby goes out at once
      op(protocol::OperatorCommand::kEStop);
    }
    if (k == 1550U) {
      op(protocol::OperatorCommand::kDisarm);
    }
    protocol::NavStateMsg m;
    m.tick = k;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::NavStateCodec::encode(m, nav_counter.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(peer.send(f), hal::IoResult::kOk);
    static_cast<void>(node.tick(static_cast<std::uint64_t>(k) * 1'000'000U, LoopTiming{}));
    while (peer.receive(sink) == hal::IoResult::kOk) {
    }
  }
  const long allocations = auv::test::allocationCount() - before;
  EXPECT_EQ(allocations, 0);
  // The run did what it should (so the loop above exercised the paths it claims to).
  EXPECT_GT(stack.dronecanOutput().stats().transfers, 700U);
  EXPECT_GE(stack.dronecanOutput().stats().standby_at_once, 1U);
  EXPECT_GT(stack.dronecanHealth().counters().accepted, 400U);
  EXPECT_EQ(law.last_mask, 0x08U);
  EXPECT_EQ(node.supervisor().state(), SupervisorState::kArmed);
}

}  // namespace
}  // namespace auv::app
