// EStopWhileArmedTest.cpp — an e-stop in the middle of an armed closed-loop run
// (config/scenarios/npsauv_paper.toml, the firmware's node and the real core against the simulator over the
// in-process bus, lock-step). The simulated operator console only sends Disarm and Arm (OperatorConsole.hpp),
// so it is switched off and a console port of the test's own on the same bus sends every EStopArm frame (one
// sender: the frame's alive counter is one sequence). Checked: zero thrust
// reaches the plant from the e-stop tick on (docs/architecture.md §7: e-stop ≤ 1 tick; lock-step reads the
// frame with that tick's sample), every sample is still answered (Standby), the fault is latched with
// kReasonEStop and an Arm alone does not clear it, and Disarm then Arm re-arms with a fresh law reset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "app/ControlLaw.hpp"
#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/offline/SimNode.hpp"

namespace auv::sim {
namespace {

constexpr std::uint64_t kEStopTick = 5000U;     // 5 s at the scenario's 1 kHz, long after the 0.05 s Arm
constexpr std::uint64_t kArmAloneTick = 6000U;  // an Arm without a Disarm first
constexpr std::uint64_t kDisarmTick = 7000U;    // then the re-arm sequence
constexpr std::uint64_t kReArmTick = 7100U;
constexpr std::uint64_t kEndTick = 9000U;

void sendOperator(hal::InProcessPort& port, protocol::AliveCounter& counter, protocol::OperatorCommand c) {
  protocol::EStopArmMsg m;
  m.command = c;
  hal::CanFrame f{};
  ASSERT_EQ(protocol::EStopArmCodec::encode(m, counter.next(), f), protocol::EncodeStatus::kOk);
  ASSERT_EQ(port.send(f), hal::IoResult::kOk);
}

TEST(EStopWhileArmed, ZeroThrustReachesThePlantOnTheEStopTickAndOnlyDisarmThenArmReArms) {
  config::Loaded<Scenario> l = loadScenario(std::string(AUV_CONFIG_DIR) + "/scenarios/npsauv_paper.toml");
  ASSERT_TRUE(l.ok()) << (l.errors.empty() ? "" : l.errors[0].message());
  Scenario sc = *l.value;
  ASSERT_TRUE(sc.operator_enabled);
  sc.operator_enabled = false;  // this test is the console
  ASSERT_LT(sc.armTick(), kEStopTick);
  ASSERT_DOUBLE_EQ(sc.dt(), 1e-3);

  const std::unique_ptr<PlantModel> plant = makeNpsAuvPlant(sc.variant);
  hal::InProcessBus bus;
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  hal::InProcessPort console_port;  // the test's operator console
  ASSERT_TRUE(bus.attach(fw_port) && bus.attach(sim_port) && bus.attach(console_port));
  SimNode sim(sc, *plant, sim_port);
  app::CoreControlLaw law;
  ASSERT_TRUE(law.init(sc.core, sc.initial_eta));
  app::ControllerNode node(fw_port, law, sc.firmware.nodeConfig(config::LoopTiming::kLockStep));
  protocol::AliveCounter console_counter;

  double max_cmd_before = 0.0;      // max |command| the plant applied while armed, before the e-stop [-1, 1]
  double max_cmd_stopped = 0.0;     // the same from the e-stop tick until the re-arm
  double max_wrench_stopped = 0.0;  // max ‖B·f‖ on the plant over the same ticks [N, N m]
  double max_cmd_rearmed = 0.0;
  std::uint64_t unanswered = 0U;
  std::uint64_t armed_while_stopped = 0U;
  for (std::uint64_t k = 0; k < kEndTick; ++k) {
    bus.setTimeNs(k * 1'000'000U);  // the frame below carries this tick's time, like SimNode's
    if (k == 0U || k == kDisarmTick) {
      sendOperator(console_port, console_counter, protocol::OperatorCommand::kDisarm);
    }
    if (k == sc.armTick() || k == kArmAloneTick || k == kReArmTick) {
      sendOperator(console_port, console_counter, protocol::OperatorCommand::kArm);
    }
    if (k == kEStopTick) {
      sendOperator(console_port, console_counter, protocol::OperatorCommand::kEStop);
    }
    const OfflineTick t = offlineTick(bus, sim, node, k, k * 1'000'000U);
    for (hal::CanFrame f{}; console_port.receive(f) == hal::IoResult::kOk;) {
      // the console reads nothing, but a full receive queue would block the bus for everyone
    }
    unanswered += t.answered ? 0U : 1U;
    const double cmd = sim.lastCommand().cwiseAbs().maxCoeff();
    if (k > sc.armTick() + 100U && k < kEStopTick) {
      ASSERT_EQ(t.node.state, app::SupervisorState::kArmed) << "tick " << k;
      max_cmd_before = std::max(max_cmd_before, cmd);
    }
    if (k == kEStopTick) {
      EXPECT_EQ(t.node.state, app::SupervisorState::kFault);
      EXPECT_NE(t.node.status_flags & app::kReasonEStop, 0U);
      EXPECT_FALSE(t.node.stepped) << "the law does not run on the e-stop tick";
      EXPECT_EQ(t.node.readiness, protocol::ThrusterReadiness::kStandby);
    }
    if (k >= kEStopTick && k < kReArmTick) {
      max_cmd_stopped = std::max(max_cmd_stopped, cmd);
      max_wrench_stopped = std::max(max_wrench_stopped, sim.appliedWrench().norm());
      armed_while_stopped += t.node.state == app::SupervisorState::kArmed ? 1U : 0U;
      EXPECT_TRUE(t.node.command.isZero(0.0)) << "tick " << k;
    }
    if (k == kArmAloneTick) {
      EXPECT_EQ(t.node.state, app::SupervisorState::kFault) << "an Arm alone does not leave the fault";
    }
    if (k == kReArmTick) {
      EXPECT_EQ(t.node.state, app::SupervisorState::kArmed);
      EXPECT_TRUE(t.node.stepped);
    }
    if (k > kReArmTick) {
      max_cmd_rearmed = std::max(max_cmd_rearmed, cmd);
    }
  }
  EXPECT_EQ(unanswered, 0U) << "every sample is answered, Standby included";
  EXPECT_GT(max_cmd_before, 1e-3) << "the thrusters worked before the e-stop";
  EXPECT_EQ(max_cmd_stopped, 0.0) << "nothing Engaged reaches the plant after the e-stop";
  EXPECT_EQ(max_wrench_stopped, 0.0) << "static thrusters: the wrench is zero on the e-stop tick";
  EXPECT_EQ(armed_while_stopped, 0U);
  EXPECT_EQ(node.supervisor().counters().estops, 1U);
  EXPECT_EQ(node.stats().resets, 2U) << "the re-arm reset the law at the measured pose";
  EXPECT_GT(max_cmd_rearmed, 1e-3) << "re-armed, the thrusters work again";
  EXPECT_EQ(node.supervisor().state(), app::SupervisorState::kArmed);
  EXPECT_TRUE(std::isfinite(sim.eta().norm()));
}

}  // namespace
}  // namespace auv::sim
