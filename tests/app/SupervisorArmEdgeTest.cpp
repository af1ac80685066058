// SupervisorArmEdgeTest.cpp — the arm edge (docs/architecture.md §7): an Arm arms only when the operator
// command before it was Disarm. The one previous command that is neither Disarm nor Arm is the power-up
// value (Supervisor keeps kEStop until the first frame), so the first frame the node ever receives being an
// Arm that arrives after boot must be refused. SupervisorTest's power-up case sends its Arm during boot,
// where every Arm is refused anyway; this one reaches disarmed first.
#include <gtest/gtest.h>

#include <cstdint>

#include "app/Supervisor.hpp"

namespace auv::app {
namespace {

using protocol::OperatorCommand;
using protocol::ThrusterReadiness;

constexpr std::uint64_t kTickNs = 1'000'000U;  //!< 1 kHz loop period [ns] (SupervisorConfig's default rate)

/// A healthy 1 kHz input: new valid navigation, loop step completed one period ago.
SupervisorInput healthy(std::uint64_t tick) {
  SupervisorInput in;
  in.now_ns = (tick + 1U) * kTickNs;
  in.nav_fresh_valid = true;
  in.nav_age_ns = 0U;
  in.last_step_ns = tick * kTickNs;
  return in;
}

SupervisorInput withCommand(std::uint64_t tick, OperatorCommand c) {
  SupervisorInput in = healthy(tick);
  in.command = c;
  in.command_new = true;
  return in;
}

TEST(SupervisorArmEdge, AFirstEverArmAfterBootIsRefusedUntilDisarmThenArm) {
  Supervisor sup;
  std::uint64_t tick = 0U;
  for (; tick < sup.config().boot_fresh_samples; ++tick) {
    static_cast<void>(sup.update(healthy(tick)));  // no operator frame at all yet
  }
  ASSERT_EQ(sup.state(), SupervisorState::kDisarmed);

  const SupervisorDecision& refused = sup.update(withCommand(tick++, OperatorCommand::kArm));
  EXPECT_EQ(refused.state, SupervisorState::kDisarmed) << "no Disarm came before this Arm: no edge";
  EXPECT_FALSE(refused.engage);
  EXPECT_FALSE(refused.run_law);
  EXPECT_EQ(refused.readiness, ThrusterReadiness::kStandby);
  EXPECT_EQ(sup.counters().arms, 0U);
  EXPECT_EQ(sup.counters().arm_refusals, 1U);

  // The Arm stream goes on: still no edge.
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(sup.update(withCommand(tick++, OperatorCommand::kArm)).state, SupervisorState::kDisarmed);
  }
  EXPECT_EQ(sup.counters().arm_refusals, 1U) << "one request, repeated: one refusal";

  EXPECT_EQ(sup.update(withCommand(tick++, OperatorCommand::kDisarm)).state, SupervisorState::kDisarmed);
  const SupervisorDecision& armed = sup.update(withCommand(tick++, OperatorCommand::kArm));
  EXPECT_EQ(armed.state, SupervisorState::kArmed);
  EXPECT_TRUE(armed.engage);
  EXPECT_EQ(sup.counters().arms, 1U);
}

TEST(SupervisorArmEdge, AnEStopAsTheLastCommandIsNoEdgeEvenAfterTheFaultIsCleared) {
  Supervisor sup;
  std::uint64_t tick = 0U;
  for (; tick < sup.config().boot_fresh_samples; ++tick) {
    static_cast<void>(sup.update(healthy(tick)));
  }
  ASSERT_EQ(sup.update(withCommand(tick++, OperatorCommand::kEStop)).state, SupervisorState::kFault);
  EXPECT_EQ(sup.update(withCommand(tick++, OperatorCommand::kArm)).state, SupervisorState::kFault);
  ASSERT_EQ(sup.update(withCommand(tick++, OperatorCommand::kDisarm)).state, SupervisorState::kDisarmed);
  EXPECT_EQ(sup.update(withCommand(tick++, OperatorCommand::kArm)).state, SupervisorState::kArmed)
      << "Disarm → Arm is the edge";
}

}  // namespace
}  // namespace auv::app
