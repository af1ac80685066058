// EscFaultBeforeArmTest.cpp — an ESC fault reported before arming (or before a re-arm) stays in force after
// the arming reset: ControllerNode hands the fault mask to the law only when it changes
// (ControllerNode.cpp), and the law resets its core on every arming (ControlLaw::reset), so the law itself
// must re-apply the mask it holds (CoreControlLaw::reset). Otherwise the failed thruster gets an Engaged
// non-zero command from the first armed step. The shipped firmware config and the real core, on the
// in-process bus, lock-step like the offline runner.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/ControlLaw.hpp"
#include "app/ControllerNode.hpp"
#include "config/FirmwareConfig.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::app {
namespace {

constexpr std::uint64_t kMs = 1'000'000U;  // [ns]

/// The bus peer: navigation source, operator console, ESC feedback, and a listener for ThrusterCmd.
class Peer {
 public:
  Peer() {
    EXPECT_TRUE(bus.attach(node_port));
    EXPECT_TRUE(bus.attach(port));
  }
  void nav(std::uint32_t tick, const core::Vector6& eta) {
    protocol::NavStateMsg m;
    m.tick = tick;
    m.eta = eta;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::NavStateCodec::encode(m, nav_counter.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(port.send(f), hal::IoResult::kOk);
  }
  void op(protocol::OperatorCommand c) {
    protocol::EStopArmMsg m;
    m.command = c;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::EStopArmCodec::encode(m, op_counter.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(port.send(f), hal::IoResult::kOk);
  }
  void esc(std::uint8_t mask) {
    protocol::EscFeedbackMsg m;
    m.fault_mask = mask;
    hal::CanFrame f{};
    ASSERT_NE(protocol::EscFeedbackCodec::encode(m, esc_counter.next(), f),
              protocol::EncodeStatus::kNonFinite);
    ASSERT_EQ(port.send(f), hal::IoResult::kOk);
  }
  /// The ThrusterCmd frames the node sent since the last call.
  std::vector<protocol::ThrusterCmdMsg> commands() {
    std::vector<protocol::ThrusterCmdMsg> cmds;
    hal::CanFrame f{};
    while (port.receive(f) == hal::IoResult::kOk) {
      if (f.id == protocol::ThrusterCmdCodec::kId) {
        protocol::ThrusterCmdMsg m;
        EXPECT_EQ(protocol::ThrusterCmdCodec::decode(f, m), protocol::DecodeStatus::kOk);
        cmds.push_back(m);
      }
    }
    return cmds;
  }

  hal::InProcessBus bus;
  hal::InProcessPort node_port;
  hal::InProcessPort port;
  protocol::AliveCounter nav_counter{};
  protocol::AliveCounter op_counter{};
  protocol::AliveCounter esc_counter{};
};

/// config/firmware/npsauv_paper.toml with the real core; `before(k)` sends frames ahead of sample k; the
/// vehicle sits 0.5 m / 0.3 m / −0.2 m / 0.1 rad off the rest pose so that every thruster is needed.
struct ArmRun {
  ArmRun() {
    fw = config::loadFirmware(std::string(AUV_CONFIG_DIR) + "/firmware/npsauv_paper.toml");
    EXPECT_TRUE(fw.ok());
    EXPECT_TRUE(law.init(fw.value->core, fw.value->initial_eta));
    node = std::make_unique<ControllerNode>(peer.node_port, law,
                                            fw.value->nodeConfig(config::LoopTiming::kLockStep));
    off << 0.5, 0.3, -0.2, 0.0, 0.0, 0.1;
  }
  /// One answer per sample (asserted), in tick order.
  template <typename Before>
  std::vector<protocol::ThrusterCmdMsg> run(std::uint32_t ticks, Before before) {
    std::vector<protocol::ThrusterCmdMsg> answers;
    LoopTiming timing{};
    for (std::uint32_t k = 0; k < ticks; ++k) {
      before(k);
      peer.nav(k, off);
      peer.bus.setTimeNs(k * kMs);
      timing.last_iteration_done_ns = k * kMs;
      static_cast<void>(node->tick(k * kMs, timing));
      const std::vector<protocol::ThrusterCmdMsg> cmds = peer.commands();
      EXPECT_EQ(cmds.size(), 1U) << "tick " << k;
      answers.push_back(cmds.empty() ? protocol::ThrusterCmdMsg{} : cmds[0]);
    }
    return answers;
  }
  config::Loaded<config::FirmwareConfig> fw;
  CoreControlLaw law;
  Peer peer;
  std::unique_ptr<ControllerNode> node;
  core::Vector6 off;
};

TEST(EscFaultBeforeArm, AFaultReportedWhileDisarmedKeepsTheThrusterOutFromTheFirstArmedStep) {
  ArmRun r;
  const std::vector<protocol::ThrusterCmdMsg> answers = r.run(80, [&](std::uint32_t k) {
    if (k == 0) {
      r.peer.op(protocol::OperatorCommand::kDisarm);
    }
    if (k == 20) {
      r.peer.esc(0x01U);  // thruster 0 faulted, long before the Arm
    }
    if (k == 50) {
      r.peer.op(protocol::OperatorCommand::kArm);
    }
  });
  ASSERT_EQ(r.node->faultedThrusters(), 0x01U);
  EXPECT_EQ(r.node->stats().esc_fault_changes, 1U) << "one change, handed to the law once, before arming";
  EXPECT_EQ(answers[49].readiness, protocol::ThrusterReadiness::kStandby);
  for (std::uint32_t k = 50; k < 80; ++k) {
    EXPECT_EQ(answers[k].readiness, protocol::ThrusterReadiness::kEngaged) << "tick " << k;
    EXPECT_EQ(answers[k].command[0], 0.0) << "tick " << k << ": the failed thruster gets nothing";
  }
  EXPECT_GT(answers[79].command.cwiseAbs().maxCoeff(), 1e-3) << "the other seven carry the wrench";
}

TEST(EscFaultBeforeArm, AFaultReportedWhileArmedSurvivesDisarmAndReArm) {
  ArmRun r;
  const std::vector<protocol::ThrusterCmdMsg> answers = r.run(120, [&](std::uint32_t k) {
    if (k == 0 || k == 80) {
      r.peer.op(protocol::OperatorCommand::kDisarm);
    }
    if (k == 50 || k == 90) {
      r.peer.op(protocol::OperatorCommand::kArm);
    }
    if (k == 60) {
      r.peer.esc(0x04U);  // thruster 2 faulted while armed
    }
  });
  EXPECT_GT(std::abs(answers[59].command[2]), 1e-3) << "before the report thruster 2 works";
  EXPECT_EQ(answers[85].readiness, protocol::ThrusterReadiness::kStandby);
  EXPECT_EQ(r.node->stats().resets, 2U) << "armed twice, reset twice";
  for (std::uint32_t k = 90; k < 120; ++k) {
    EXPECT_EQ(answers[k].readiness, protocol::ThrusterReadiness::kEngaged) << "tick " << k;
    EXPECT_EQ(answers[k].command[2], 0.0) << "tick " << k << ": still faulted after the re-arm";
  }
}

}  // namespace
}  // namespace auv::app
