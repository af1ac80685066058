// EStopSameDrainTest.cpp — an EStop and a later operator frame read in the same iteration
// (ControllerNode.cpp, onOperator): the EStop is never overwritten. An Arm stream that goes on after the
// e-stop button (a console that repeats its last switch position) puts an Arm frame right behind the EStop;
// if the later frame won, the supervisor would see only "Arm while armed" and the vehicle would keep its
// thrust.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::app {
namespace {

constexpr std::uint64_t kMs = 1'000'000U;  // [ns]

/// A law that always asks for 0.25 on every thruster.
class ConstantLaw final : public ControlLaw {
 public:
  const core::CoreOutput& step(const core::Measurement& /*m*/, std::uint64_t tick) override {
    out_.tick = tick;
    out_.allocation.command = core::ThrusterVector::Constant(0.25);
    return out_;
  }
  bool reset(const core::Vector6& /*eta*/) override { return true; }

 private:
  core::CoreOutput out_{};
};

class Rig {
 public:
  Rig() : node(node_port, law, config()) {
    EXPECT_TRUE(bus.attach(node_port));
    EXPECT_TRUE(bus.attach(port));
  }
  static ControllerNodeConfig config() {
    ControllerNodeConfig c;
    c.lock_step = true;
    c.supervisor.boot_fresh_samples = 10U;
    c.supervisor.stall_timeout_ns = 500 * kMs;
    return c;
  }
  void op(protocol::OperatorCommand c) {
    protocol::EStopArmMsg m;
    m.command = c;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::EStopArmCodec::encode(m, op_counter.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(port.send(f), hal::IoResult::kOk);
  }
  /// Sample k at k ms, one node iteration; returns the ThrusterCmd frames it sent.
  std::vector<protocol::ThrusterCmdMsg> sample(std::uint32_t k) {
    protocol::NavStateMsg m;
    m.tick = k;
    hal::CanFrame f{};
    EXPECT_EQ(protocol::NavStateCodec::encode(m, nav_counter.next(), f), protocol::EncodeStatus::kOk);
    EXPECT_EQ(port.send(f), hal::IoResult::kOk);
    bus.setTimeNs(k * kMs);
    LoopTiming timing{};
    timing.last_iteration_done_ns = k * kMs;
    static_cast<void>(node.tick(k * kMs, timing));
    std::vector<protocol::ThrusterCmdMsg> cmds;
    while (port.receive(f) == hal::IoResult::kOk) {
      protocol::ThrusterCmdMsg c;
      if (f.id == protocol::ThrusterCmdCodec::kId &&
          protocol::ThrusterCmdCodec::decode(f, c) == protocol::DecodeStatus::kOk) {
        cmds.push_back(c);
      }
    }
    return cmds;
  }
  /// Boot, Disarm, Arm: armed and engaged at sample 10.
  void arm() {
    for (std::uint32_t k = 0; k < 10U; ++k) {
      if (k == 0U) {
        op(protocol::OperatorCommand::kDisarm);
      }
      static_cast<void>(sample(k));
    }
    op(protocol::OperatorCommand::kArm);
    const std::vector<protocol::ThrusterCmdMsg> cmds = sample(10U);
    ASSERT_EQ(node.supervisor().state(), SupervisorState::kArmed);
    ASSERT_EQ(cmds.size(), 1U);
    ASSERT_EQ(cmds[0].readiness, protocol::ThrusterReadiness::kEngaged);
  }

  hal::InProcessBus bus;
  hal::InProcessPort node_port;
  hal::InProcessPort port;
  protocol::AliveCounter nav_counter{};
  protocol::AliveCounter op_counter{};
  ConstantLaw law;
  ControllerNode node;
};

TEST(EStopSameDrain, AnArmRightBehindTheEStopDoesNotHideIt) {
  Rig r;
  r.arm();
  r.op(protocol::OperatorCommand::kEStop);
  r.op(protocol::OperatorCommand::kArm);  // the stream's next frame, read in the same drain
  const std::vector<protocol::ThrusterCmdMsg> cmds = r.sample(11U);
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kFault);
  EXPECT_NE(r.node.last().status_flags & kReasonEStop, 0U);
  ASSERT_EQ(cmds.size(), 1U);
  EXPECT_EQ(cmds[0].readiness, protocol::ThrusterReadiness::kStandby);
  EXPECT_TRUE(cmds[0].command.isZero(0.0)) << "zero on the e-stop iteration";
  EXPECT_EQ(r.node.supervisor().counters().estops, 1U);
}

TEST(EStopSameDrain, ADisarmRightBehindTheEStopDoesNotClearItInTheSameIteration) {
  Rig r;
  r.arm();
  r.op(protocol::OperatorCommand::kEStop);
  r.op(protocol::OperatorCommand::kDisarm);
  static_cast<void>(r.sample(11U));
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kFault) << "the e-stop is latched first";
  EXPECT_NE(r.node.last().status_flags & kReasonEStop, 0U);
}

}  // namespace
}  // namespace auv::app
