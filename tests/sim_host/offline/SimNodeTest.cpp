// SimNodeTest.cpp — the simulator node's bus behaviour, frame by frame on the in-process bus: what publish()
// sends and in which order (operator EStopArm, EscFeedback every 10 ticks, NavState last), the lock-step
// answer rule of receive() (only the first ThrusterCmd whose NavTick is this tick is applied), the real-time
// rule of receiveLatest() (the newest command), and republish() (same sample, next alive counter).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "protocol/E2eProtection.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/ThrusterCmdCodec.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/offline/SimNode.hpp"

namespace auv::sim {
namespace {

class SimNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config::Loaded<Scenario> l = loadScenario(std::string(AUV_CONFIG_DIR) + "/scenarios/npsauv_paper.toml");
    ASSERT_TRUE(l.ok());
    sc_ = *l.value;
    plant_ = makeNpsAuvPlant(sc_.variant);
    ASSERT_TRUE(bus_.attach(sim_port_));
    ASSERT_TRUE(bus_.attach(fw_port_));
  }

  std::vector<hal::CanFrame> fwReceivesAll() {
    std::vector<hal::CanFrame> out;
    hal::CanFrame f{};
    while (fw_port_.receive(f) == hal::IoResult::kOk) {
      out.push_back(f);
    }
    return out;
  }

  void sendCmd(std::uint32_t nav_tick, protocol::ThrusterReadiness r, double value) {
    protocol::ThrusterCmdMsg m;
    m.nav_tick = nav_tick;
    m.readiness = r;
    m.command.setConstant(value);
    hal::CanFrame f{};
    ASSERT_EQ(protocol::ThrusterCmdCodec::encode(m, cmd_counter_.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(fw_port_.send(f), hal::IoResult::kOk);
  }

  Scenario sc_;
  std::unique_ptr<PlantModel> plant_;
  hal::InProcessBus bus_;
  hal::InProcessPort sim_port_;
  hal::InProcessPort fw_port_;
  protocol::AliveCounter cmd_counter_{};
};

TEST_F(SimNodeTest, PublishSendsOperatorFramesOnceEscFeedbackEveryTenTicksAndNavStateLast) {
  SimNode sim(sc_, *plant_, sim_port_);
  const std::uint64_t arm = sc_.armTick();
  ASSERT_EQ(arm, 50U);
  std::vector<protocol::OperatorCommand> commands;
  std::uint64_t esc = 0U;
  for (std::uint64_t k = 0; k <= 60U; ++k) {
    sim.publish(k);
    const std::vector<hal::CanFrame> frames = fwReceivesAll();
    ASSERT_FALSE(frames.empty());
    const hal::CanFrame& last = frames.back();
    ASSERT_EQ(last.id, protocol::NavStateCodec::kId) << "tick " << k;
    protocol::NavStateMsg nav;
    ASSERT_EQ(protocol::NavStateCodec::decode(last, nav), protocol::DecodeStatus::kOk);
    EXPECT_EQ(nav.tick, k);
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
      if (frames[i].id == protocol::EStopArmCodec::kId) {
        protocol::EStopArmMsg op;
        ASSERT_EQ(protocol::EStopArmCodec::decode(frames[i], op), protocol::DecodeStatus::kOk);
        commands.push_back(op.command);
        EXPECT_TRUE(k == 0U || k == arm) << "operator frame at tick " << k;
        EXPECT_EQ(i, 0U) << "the operator frame comes first";
      } else if (frames[i].id == protocol::EscFeedbackCodec::kId) {
        EXPECT_EQ(k % SimNode::kEscFeedbackEvery, 0U) << "tick " << k;
        protocol::EscFeedbackMsg fb;
        ASSERT_EQ(protocol::EscFeedbackCodec::decode(frames[i], fb), protocol::DecodeStatus::kOk);
        EXPECT_EQ(fb.fault_mask, 0U);
        ++esc;
      } else {
        ADD_FAILURE() << "unexpected frame 0x" << std::hex << frames[i].id;
      }
    }
    sim.advance(k);
  }
  ASSERT_EQ(commands.size(), 2U);
  EXPECT_EQ(commands[0], protocol::OperatorCommand::kDisarm);
  EXPECT_EQ(commands[1], protocol::OperatorCommand::kArm);
  EXPECT_EQ(esc, 7U);  // ticks 0, 10, …, 60
  EXPECT_EQ(sim.operatorConsole().framesSent(), 2U);
}

TEST_F(SimNodeTest, OperatorDisabledSendsNoEStopArm) {
  sc_.operator_enabled = false;
  SimNode sim(sc_, *plant_, sim_port_);
  for (std::uint64_t k = 0; k <= 60U; ++k) {
    sim.publish(k);
    for (const hal::CanFrame& f : fwReceivesAll()) {
      EXPECT_NE(f.id, protocol::EStopArmCodec::kId) << "tick " << k;
    }
  }
  EXPECT_EQ(sim.operatorConsole().framesSent(), 0U);
}

TEST_F(SimNodeTest, LockStepReceiveAppliesOnlyTheFirstAnswerToThisTick) {
  SimNode sim(sc_, *plant_, sim_port_);
  sim.publish(7U);
  static_cast<void>(fwReceivesAll());
  sendCmd(6U, protocol::ThrusterReadiness::kEngaged, 0.5);  // late answer to the previous tick
  sendCmd(6U, protocol::ThrusterReadiness::kStandby, 0.0);  // Standby between samples
  EXPECT_FALSE(sim.receive(7U));
  EXPECT_EQ(sim.lastCommand().maxCoeff(), 0.0);
  sendCmd(7U, protocol::ThrusterReadiness::kEngaged, 0.25);  // the answer
  sendCmd(7U, protocol::ThrusterReadiness::kEngaged, 0.75);  // a duplicate (answer to a resend)
  EXPECT_TRUE(sim.receive(7U));
  EXPECT_NEAR(sim.lastCommand()[0], 0.25, 1e-4);
  EXPECT_NEAR(sim.lastCommand()[7], 0.25, 1e-4);
  EXPECT_TRUE(sim.receive(7U));  // still answered; nothing new applied
  EXPECT_NEAR(sim.lastCommand()[0], 0.25, 1e-4);
  EXPECT_EQ(sim.stats().commands_applied, 1U);
  EXPECT_EQ(sim.stats().ignored_commands, 3U);
  EXPECT_FALSE(sim.receive(8U));                            // the next tick starts unanswered
  sendCmd(8U, protocol::ThrusterReadiness::kStandby, 0.9);  // Standby answer: zero thrust
  EXPECT_TRUE(sim.receive(8U));
  EXPECT_EQ(sim.lastCommand().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(sim.stats().standby_commands, 1U);
  EXPECT_EQ(sim.commandCounters().accepted, 5U);
}

TEST_F(SimNodeTest, RealtimeReceiveAppliesTheNewestCommandWhateverItsTick) {
  SimNode sim(sc_, *plant_, sim_port_);
  EXPECT_FALSE(sim.receiveLatest(3U));
  sendCmd(1U, protocol::ThrusterReadiness::kEngaged, 0.1);
  sendCmd(2U, protocol::ThrusterReadiness::kEngaged, 0.2);
  EXPECT_TRUE(sim.receiveLatest(3U));
  EXPECT_NEAR(sim.lastCommand()[3], 0.2, 1e-4);
  EXPECT_EQ(sim.stats().commands_applied, 1U);
  EXPECT_EQ(sim.stats().ignored_commands, 1U);
}

TEST_F(SimNodeTest, RepublishSendsTheSameSampleWithTheNextAliveCounter) {
  sc_.noise.eta_sigma.setConstant(0.01);  // a resend must not draw new noise
  SimNode sim(sc_, *plant_, sim_port_);
  EXPECT_FALSE(sim.republish());  // nothing published yet
  sim.publish(5U);
  const hal::CanFrame first = fwReceivesAll().back();
  ASSERT_TRUE(sim.republish());
  const std::vector<hal::CanFrame> again = fwReceivesAll();
  ASSERT_EQ(again.size(), 1U);
  protocol::NavStateMsg a;
  protocol::NavStateMsg b;
  ASSERT_EQ(protocol::NavStateCodec::decode(first, a), protocol::DecodeStatus::kOk);
  ASSERT_EQ(protocol::NavStateCodec::decode(again[0], b), protocol::DecodeStatus::kOk);
  EXPECT_EQ(b.tick, 5U);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(protocol::e2eCounter(again[0]), (protocol::e2eCounter(first) + 1U) & protocol::kAliveCounterMask);
  EXPECT_EQ(sim.stats().nav_resends, 1U);
}

}  // namespace
}  // namespace auv::sim
