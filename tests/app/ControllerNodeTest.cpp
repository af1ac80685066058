// ControllerNodeTest.cpp — the controller node's behaviour on a bus (in-process backend): the lock-step
// handshake (one answer per new sample, NavTick echoed), arming only on a Disarm→Arm edge after boot, the
// law reset at the first armed step, e-stop zeroing the same iteration, re-arm, stale and invalid navigation,
// transport rejects that never reach the law, repeated samples, status frames and free-running stepping.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "app/ControllerNode.hpp"
#include "config/FirmwareConfig.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "protocol/E2eProtection.hpp"

namespace auv::app {
namespace {

constexpr std::uint64_t kMs = 1'000'000U;  // [ns]

/// A law that records what it was asked and answers a fixed command: isolates the node from the NN.
class RecordingLaw final : public ControlLaw {
 public:
  const core::CoreOutput& step(const core::Measurement& m, std::uint64_t tick) override {
    ticks.push_back(tick);
    last_eta = m.eta;
    out_.tick = tick;
    out_.allocation.command = core::ThrusterVector::Constant(0.25);
    out_.faults = next_faults;
    out_.safe_state = (next_faults & kFatalCoreFaults) != 0U;
    if (out_.safe_state) {
      out_.allocation.command.setZero();
    }
    return out_;
  }
  bool reset(const core::Vector6& eta) override {
    resets.push_back(eta);
    return true;
  }
  std::vector<std::uint64_t> ticks;
  std::vector<core::Vector6> resets;
  core::Vector6 last_eta = core::Vector6::Zero();
  std::uint32_t next_faults = core::kFaultNone;

 private:
  core::CoreOutput out_{};
};

/// The other end of the bus: navigation source + operator console + a listener for what the node sends.
class Peer {
 public:
  Peer() {
    EXPECT_TRUE(bus.attach(node_port));
    EXPECT_TRUE(bus.attach(port));
  }
  void nav(std::uint32_t tick, const core::Vector6& eta = core::Vector6::Zero()) {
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
  void raw(const hal::CanFrame& f) { ASSERT_EQ(port.send(f), hal::IoResult::kOk); }
  /// Everything the node sent since the last call, decoded.
  void collect() {
    cmds.clear();
    status.clear();
    hal::CanFrame f{};
    while (port.receive(f) == hal::IoResult::kOk) {
      if (f.id == protocol::ThrusterCmdCodec::kId) {
        protocol::ThrusterCmdMsg m;
        ASSERT_EQ(protocol::ThrusterCmdCodec::decode(f, m), protocol::DecodeStatus::kOk);
        cmds.push_back(m);
      } else if (f.id == protocol::ControllerStatusCodec::kId) {
        protocol::ControllerStatusMsg m;
        ASSERT_EQ(protocol::ControllerStatusCodec::decode(f, m), protocol::DecodeStatus::kOk);
        status.push_back(m);
      }
    }
  }

  hal::InProcessBus bus;
  hal::InProcessPort node_port;
  hal::InProcessPort port;
  protocol::AliveCounter nav_counter{};
  protocol::AliveCounter op_counter{};
  std::vector<protocol::ThrusterCmdMsg> cmds;
  std::vector<protocol::ControllerStatusMsg> status;
};

ControllerNodeConfig lockStepConfig() {
  ControllerNodeConfig c;
  c.lock_step = true;
  c.supervisor.nav_timeout_ns = 20 * kMs;
  c.supervisor.stall_timeout_ns = 500 * kMs;
  c.supervisor.boot_fresh_samples = 10U;
  c.status_every = 10U;
  return c;
}

struct Rig {
  explicit Rig(const ControllerNodeConfig& c = lockStepConfig()) : node(peer.node_port, law, c) {}
  /// One lock-step tick k at k ms: optional operator frame, the sample, one node iteration.
  const NodeTelemetry& sample(std::uint32_t k, const core::Vector6& eta = core::Vector6::Zero()) {
    peer.nav(k, eta);
    return iterate(k * kMs);
  }
  const NodeTelemetry& iterate(std::uint64_t now_ns) {
    peer.bus.setTimeNs(now_ns);
    timing.last_iteration_done_ns = now_ns;
    const NodeTelemetry& t = node.tick(now_ns, timing);
    peer.collect();
    return t;
  }
  /// Boot (10 samples), Disarm, Arm: returns the tick of the first armed sample.
  std::uint32_t arm() {
    for (std::uint32_t k = 0; k < 10; ++k) {
      if (k == 0)
        peer.op(protocol::OperatorCommand::kDisarm);
      sample(k);
    }
    EXPECT_EQ(node.supervisor().state(), SupervisorState::kDisarmed);
    peer.op(protocol::OperatorCommand::kArm);
    sample(10);
    EXPECT_EQ(node.supervisor().state(), SupervisorState::kArmed);
    return 10U;
  }
  Peer peer;
  RecordingLaw law;
  ControllerNode node;
  LoopTiming timing{};
};

TEST(ControllerNode, EverySampleIsAnsweredOnceWithItsTickAndStandbyUntilArmed) {
  Rig r;
  for (std::uint32_t k = 0; k < 15; ++k) {
    const NodeTelemetry& t = r.sample(k);
    ASSERT_EQ(r.peer.cmds.size(), 1U) << "tick " << k;
    EXPECT_EQ(r.peer.cmds[0].nav_tick, k);
    EXPECT_EQ(r.peer.cmds[0].readiness, protocol::ThrusterReadiness::kStandby);
    EXPECT_TRUE(r.peer.cmds[0].command.isZero(0.0));
    EXPECT_TRUE(t.answered);
    EXPECT_FALSE(t.stepped);
  }
  EXPECT_TRUE(r.law.ticks.empty()) << "the law must not run before arming";
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kDisarmed) << "boot ends after 10 fresh samples";
}

TEST(ControllerNode, LockStepSendsNoThrusterCmdBeforeTheFirstSampleOnlyStatus) {
  Rig r;
  std::size_t status = 0U;
  for (std::uint64_t now = 0; now < 30 * kMs; now += kMs) {
    r.iterate(now);
    EXPECT_TRUE(r.peer.cmds.empty()) << "a Standby with NavTick 0 would read as the answer to sample 0";
    status += r.peer.status.size();
  }
  EXPECT_EQ(status, 3U) << "the heartbeat still goes out (the simulator finds the controller by it)";
  r.sample(0);
  ASSERT_EQ(r.peer.cmds.size(), 1U);
  EXPECT_EQ(r.peer.cmds[0].nav_tick, 0U);
  r.iterate(31 * kMs);
  EXPECT_EQ(r.peer.cmds.size(), 1U) << "after the first answer, Standby keeps going out between samples";
}

TEST(ControllerNode, ArmsOnADisarmArmEdgeResetsTheLawAtThatSampleAndEngages) {
  Rig r;
  core::Vector6 pose;
  pose << 1.0, -2.0, 3.0, 0.1, -0.05, 0.2;
  for (std::uint32_t k = 0; k < 10; ++k) {
    if (k == 0)
      r.peer.op(protocol::OperatorCommand::kDisarm);
    r.sample(k);
  }
  r.peer.op(protocol::OperatorCommand::kArm);
  const NodeTelemetry& t = r.sample(10, pose);
  EXPECT_EQ(t.state, SupervisorState::kArmed);
  EXPECT_TRUE(t.stepped);
  ASSERT_EQ(r.law.resets.size(), 1U);
  EXPECT_LT((r.law.resets[0] - pose).cwiseAbs().maxCoeff(), 1e-6)
      << "reset at the measured pose of the first armed sample (wire LSB 0.1 mm, 1e-7 rad)";
  ASSERT_EQ(r.peer.cmds.size(), 1U);
  EXPECT_EQ(r.peer.cmds[0].readiness, protocol::ThrusterReadiness::kEngaged);
  EXPECT_NEAR(r.peer.cmds[0].command[0], 0.25, 1.0 / 32767.0);
  EXPECT_EQ(r.peer.cmds[0].nav_tick, 10U);
  r.sample(11);
  r.sample(12);
  EXPECT_EQ(r.law.ticks, (std::vector<std::uint64_t>{10U, 11U, 12U}))
      << "lock-step: the law's tick is NavTick";
  EXPECT_EQ(r.law.resets.size(), 1U);
}

TEST(ControllerNode, ArmWithoutAPrecedingDisarmIsRefused) {
  Rig r;
  for (std::uint32_t k = 0; k < 12; ++k)
    r.sample(k);
  r.peer.op(protocol::OperatorCommand::kArm);  // the first operator frame: no edge
  r.sample(12);
  r.sample(13);
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kDisarmed);
  EXPECT_TRUE(r.law.ticks.empty());
  EXPECT_EQ(r.node.supervisor().counters().arm_refusals, 1U);
}

TEST(ControllerNode, EStopZeroesTheSameIterationAndReArmNeedsDisarmThenArm) {
  Rig r;
  r.arm();
  r.sample(11);
  r.peer.op(protocol::OperatorCommand::kEStop);
  const NodeTelemetry& t = r.sample(12);
  EXPECT_EQ(t.state, SupervisorState::kFault);
  ASSERT_FALSE(r.peer.cmds.empty());
  for (const protocol::ThrusterCmdMsg& c : r.peer.cmds) {
    EXPECT_EQ(c.readiness, protocol::ThrusterReadiness::kStandby);
    EXPECT_TRUE(c.command.isZero(0.0));
  }
  EXPECT_NE(t.status_flags & kReasonEStop, 0U);
  r.peer.op(protocol::OperatorCommand::kArm);
  r.sample(13);
  r.sample(14);
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kFault) << "Arm alone must not leave fault";
  EXPECT_EQ(r.peer.cmds.back().readiness, protocol::ThrusterReadiness::kStandby);
  r.peer.op(protocol::OperatorCommand::kDisarm);
  r.sample(15);
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kDisarmed);
  r.peer.op(protocol::OperatorCommand::kArm);
  r.sample(16);
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kArmed);
  EXPECT_EQ(r.peer.cmds.back().readiness, protocol::ThrusterReadiness::kEngaged);
  EXPECT_EQ(r.law.resets.size(), 2U) << "each arming starts the law afresh";
}

TEST(ControllerNode, NavigationLossFaultsWithinTheTimeoutPlusOnePeriodAndSendsZeros) {
  Rig r;
  r.arm();
  r.sample(11);  // last sample at 11 ms
  std::uint64_t fault_at = 0U;
  for (std::uint64_t now = 12 * kMs; now <= 40 * kMs; now += kMs) {
    const NodeTelemetry& t = r.iterate(now);
    if (t.state == SupervisorState::kFault && fault_at == 0U) {
      fault_at = now;
      ASSERT_EQ(r.peer.cmds.size(), 1U);
      EXPECT_EQ(r.peer.cmds[0].readiness, protocol::ThrusterReadiness::kStandby);
      EXPECT_TRUE(r.peer.cmds[0].command.isZero(0.0));
    }
    if (fault_at == 0U) {
      EXPECT_TRUE(r.peer.cmds.empty()) << "armed, no new sample: nothing to answer";
    }
  }
  ASSERT_NE(fault_at, 0U);
  EXPECT_LE(fault_at - 11 * kMs, 20 * kMs + kMs) << "nav_timeout + one period";
  EXPECT_GT(fault_at - 11 * kMs, 20 * kMs) << "not before the timeout";
}

TEST(ControllerNode, TransportRejectsAreCountedAndNeverStepTheLaw) {
  Rig r;
  r.arm();
  const std::size_t steps = r.law.ticks.size();
  // A good frame to corrupt.
  protocol::NavStateMsg m;
  m.tick = 11;
  hal::CanFrame good{};
  ASSERT_EQ(protocol::NavStateCodec::encode(m, r.peer.nav_counter.next(), good), protocol::EncodeStatus::kOk);
  hal::CanFrame bad_crc = good;
  bad_crc.data[10] ^= 0x01U;
  r.peer.raw(bad_crc);
  r.iterate(11 * kMs);
  hal::CanFrame short_frame = good;
  short_frame.len = 48U;
  r.peer.raw(short_frame);
  r.iterate(11 * kMs + 100'000U);
  EXPECT_EQ(r.node.navCounters().bad_crc, 1U);
  EXPECT_EQ(r.node.navCounters().bad_length, 1U);
  EXPECT_EQ(r.law.ticks.size(), steps) << "a rejected frame must not step the law";
  // Counter jump: skip two counter values.
  static_cast<void>(r.peer.nav_counter.next());
  static_cast<void>(r.peer.nav_counter.next());
  r.sample(12);
  EXPECT_EQ(r.node.navCounters().counter_jump, 1U);
  EXPECT_EQ(r.law.ticks.size(), steps);
  r.sample(13);  // the channel re-synchronised on the jump: the next consecutive frame is used
  EXPECT_EQ(r.law.ticks.size(), steps + 1U);
  EXPECT_EQ(r.node.supervisor().state(), SupervisorState::kArmed) << "isolated rejects do not fault";
}

TEST(ControllerNode, OutOfRangeNavigationIsRejectedTrackingContinuesAndPersistingItGoesStale) {
  Rig r;
  r.arm();
  auto invalid = [&](std::uint32_t tick) {
    protocol::NavStateMsg m;
    m.tick = tick;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::NavStateCodec::encode(m, r.peer.nav_counter.next(), f), protocol::EncodeStatus::kOk);
    // PosX raw = INT32_MIN: outside the ±100 km envelope (the fixed-point wire's stand-in for a non-finite
    // value).
    f.data[8] = 0x00U;
    f.data[9] = 0x00U;
    f.data[10] = 0x00U;
    f.data[11] = 0x80U;
    protocol::e2eProtect(f, protocol::e2eCounter(f));
    r.peer.raw(f);
  };
  const std::size_t steps = r.law.ticks.size();
  invalid(11);
  const NodeTelemetry& t = r.iterate(11 * kMs);
  EXPECT_EQ(r.node.navCounters().out_of_range, 1U);
  EXPECT_FALSE(t.stepped) << "an invalid sample is never acted on";
  EXPECT_EQ(r.law.ticks.size(), steps);
  EXPECT_EQ(t.state, SupervisorState::kArmed) << "one rejected sample: tracking continues";
  EXPECT_NE(t.status_flags & kReasonNavInvalid, 0U) << "and it is reported";
  r.sample(12);
  EXPECT_EQ(r.law.ticks.size(), steps + 1U) << "the next valid sample is used";
  // Invalid navigation that persists: no valid sample refreshes the age, so it faults as stale.
  std::uint64_t fault_at = 0U;
  for (std::uint32_t k = 13; k < 40 && fault_at == 0U; ++k) {
    invalid(k);
    if (r.iterate(k * kMs).state == SupervisorState::kFault)
      fault_at = k * kMs;
  }
  ASSERT_NE(fault_at, 0U);
  EXPECT_LE(fault_at - 12 * kMs, 20 * kMs + kMs)
      << "within nav_timeout + one period of the last valid sample";
  EXPECT_TRUE(r.peer.cmds.back().command.isZero(0.0));
}

TEST(ControllerNode, ARepeatedSampleGetsTheSameAnswerWithoutASecondStep) {
  Rig r;
  r.arm();
  r.sample(11);
  const protocol::ThrusterCmdMsg first = r.peer.cmds.at(0);
  const std::size_t steps = r.law.ticks.size();
  r.sample(11);  // the simulator timed out and sent sample 11 again
  ASSERT_EQ(r.peer.cmds.size(), 1U);
  EXPECT_EQ(r.peer.cmds[0].nav_tick, 11U);
  EXPECT_EQ(r.peer.cmds[0].command, first.command);
  EXPECT_EQ(r.peer.cmds[0].readiness, first.readiness);
  EXPECT_EQ(r.law.ticks.size(), steps);
}

TEST(ControllerNode, StatusFramesEveryTenIterationsCarryStateAndLoopTiming) {
  Rig r;
  r.timing.overruns = 7U;
  r.timing.worst_step_us = 123U;
  std::vector<protocol::ControllerStatusMsg> seen;
  for (std::uint32_t k = 0; k < 30; ++k) {
    if (k == 0)
      r.peer.op(protocol::OperatorCommand::kDisarm);
    if (k == 20)
      r.peer.op(protocol::OperatorCommand::kArm);
    r.sample(k);
    seen.insert(seen.end(), r.peer.status.begin(), r.peer.status.end());
  }
  ASSERT_EQ(seen.size(), 3U);
  EXPECT_EQ(seen[0].state, protocol::ControllerState::kBoot);
  EXPECT_EQ(seen[1].state, protocol::ControllerState::kDisarmed);
  EXPECT_EQ(seen[2].state, protocol::ControllerState::kArmed);
  EXPECT_EQ(seen[2].overrun_count, 7U);
  EXPECT_EQ(seen[2].worst_step_us, 123U);
}

TEST(ControllerNode, FreeRunningStepsEveryIterationOnTheHeldSample) {
  ControllerNodeConfig c = lockStepConfig();
  c.lock_step = false;
  Rig r(c);
  r.arm();
  const std::size_t steps = r.law.ticks.size();
  for (std::uint64_t now = 11 * kMs; now < 15 * kMs; now += kMs) {
    r.iterate(now);  // no new sample, still fresh
    ASSERT_EQ(r.peer.cmds.size(), 1U) << "free-running: a command every iteration";
    EXPECT_EQ(r.peer.cmds[0].readiness, protocol::ThrusterReadiness::kEngaged);
  }
  EXPECT_EQ(r.law.ticks.size(), steps + 4U);
}

TEST(ControllerNode, AFatalCoreFaultLatchesFaultOnTheNextIteration) {
  Rig r;
  r.arm();
  r.law.next_faults = core::kFaultNonFiniteOutput;
  r.sample(11);
  EXPECT_EQ(r.peer.cmds.at(0).readiness, protocol::ThrusterReadiness::kStandby)
      << "the core zeroed this step";
  r.law.next_faults = core::kFaultNone;
  const NodeTelemetry& t = r.sample(12);
  EXPECT_EQ(t.state, SupervisorState::kFault);
  EXPECT_FALSE(t.stepped);
}

/// The shipped firmware config and the real core on a bus, run lock-step like the offline runner: Disarm at
/// tick 0, Arm at 50, the sample at `off` from tick 51; `before(k)` may inject frames ahead of sample k.
struct RealCoreRun {
  RealCoreRun() {
    fw = config::loadFirmware(std::string(AUV_CONFIG_DIR) + "/firmware/npsauv_paper.toml");
    EXPECT_TRUE(fw.ok());
    EXPECT_TRUE(law.init(fw.value->core, fw.value->initial_eta));
    node = std::make_unique<ControllerNode>(peer.node_port, law,
                                            fw.value->nodeConfig(config::LoopTiming::kLockStep));
  }
  /// One ThrusterCmd per tick (asserted), returned in tick order.
  template <typename Before>
  std::vector<protocol::ThrusterCmdMsg> run(std::uint32_t ticks, const core::Vector6& off, Before before) {
    std::vector<protocol::ThrusterCmdMsg> answers;
    LoopTiming timing{};
    for (std::uint32_t k = 0; k < ticks; ++k) {
      if (k == 0)
        peer.op(protocol::OperatorCommand::kDisarm);
      if (k == 50)
        peer.op(protocol::OperatorCommand::kArm);
      before(k);
      peer.nav(k, k >= 51 ? off : core::Vector6::Zero());
      peer.bus.setTimeNs(k * kMs);
      timing.last_iteration_done_ns = k * kMs;
      static_cast<void>(node->tick(k * kMs, timing));
      peer.collect();
      EXPECT_EQ(peer.cmds.size(), 1U) << "tick " << k;
      answers.push_back(peer.cmds.empty() ? protocol::ThrusterCmdMsg{} : peer.cmds[0]);
    }
    return answers;
  }
  config::Loaded<config::FirmwareConfig> fw;
  CoreControlLaw law;
  Peer peer;
  std::unique_ptr<ControllerNode> node;
};

TEST(ControllerNode, ShippedFirmwareConfigArmsAndEngagesTheRealCore) {
  RealCoreRun r;
  core::Vector6 off;
  off << 0.5, 0.0, 0.0, 0.0, 0.0, 0.0;  // half a metre from the reference rest pose
  const std::vector<protocol::ThrusterCmdMsg> answers = r.run(60, off, [](std::uint32_t) {});
  EXPECT_EQ(answers[49].readiness, protocol::ThrusterReadiness::kStandby);
  EXPECT_EQ(answers[59].readiness, protocol::ThrusterReadiness::kEngaged);
  EXPECT_GT(answers[59].command.cwiseAbs().maxCoeff(), 1e-3) << "an offset pose must produce thrust";
}

TEST(ControllerNode, AnEscFaultTakesTheThrusterOutAndAClearedReportBringsItBack) {
  RealCoreRun r;
  protocol::AliveCounter esc_counter;
  auto esc = [&](std::uint8_t mask) {
    protocol::EscFeedbackMsg m;
    m.fault_mask = mask;
    hal::CanFrame f{};
    ASSERT_NE(protocol::EscFeedbackCodec::encode(m, esc_counter.next(), f),
              protocol::EncodeStatus::kNonFinite);
    r.peer.raw(f);
  };
  core::Vector6 off;
  off << 0.5, 0.3, -0.2, 0.0, 0.0, 0.1;
  const std::vector<protocol::ThrusterCmdMsg> answers = r.run(90, off, [&](std::uint32_t k) {
    if (k == 60)
      esc(0x01U);  // thruster 0 faulted
    if (k == 75)
      esc(0x00U);  // and back
  });
  EXPECT_GT(std::abs(answers[59].command[0]), 1e-3) << "before the fault thruster 0 works";
  for (std::uint32_t k = 60; k < 75; ++k) {
    EXPECT_EQ(answers[k].command[0], 0.0) << "tick " << k << ": a faulted thruster gets nothing";
    EXPECT_EQ(answers[k].readiness, protocol::ThrusterReadiness::kEngaged) << "the other seven carry on";
  }
  EXPECT_GT(answers[70].command.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(std::abs(answers[89].command[0]), 1e-3) << "a cleared report returns the thruster";
  EXPECT_EQ(r.node->stats().esc_fault_changes, 2U);
  EXPECT_EQ(r.node->faultedThrusters(), 0U);
}

}  // namespace
}  // namespace auv::app
