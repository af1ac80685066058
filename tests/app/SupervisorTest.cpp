// SupervisorTest.cpp — the safety state machine (docs/architecture.md §7) as a black box: every transition,
// the tick on which thrust is zeroed, the exact stale/stall bounds, no self-recovery from fault and the
// re-arm sequence.
#include "app/Supervisor.hpp"

#include <gtest/gtest.h>

#include <vector>

#include <cstdint>
#include <limits>

namespace auv::app {
namespace {

using protocol::OperatorCommand;
using protocol::ThrusterReadiness;

constexpr std::uint64_t kTickNs = 1'000'000U;  //!< 1 kHz loop period [ns]

/// Drives a Supervisor with a healthy 1 kHz loop unless a test changes the next input.
class Harness {
 public:
  explicit Harness(const SupervisorConfig& config = SupervisorConfig{}) : sup(config) {}

  /// Healthy input for the next tick: new valid navigation, loop step completed one period ago.
  SupervisorInput healthy() {
    now_ns += kTickNs;
    SupervisorInput in;
    in.now_ns = now_ns;
    in.nav_fresh_valid = true;
    in.nav_age_ns = 0U;
    in.last_step_ns = now_ns - kTickNs;
    in.command = last_command;
    return in;
  }
  const SupervisorDecision& tick() { return sup.update(healthy()); }
  const SupervisorDecision& command(OperatorCommand c) {
    SupervisorInput in = healthy();
    in.command = c;
    in.command_new = true;
    last_command = c;
    return sup.update(in);
  }
  void bootToDisarmed() {
    for (std::uint32_t i = 0; i < sup.config().boot_fresh_samples; ++i) {
      static_cast<void>(tick());
    }
    ASSERT_EQ(sup.state(), SupervisorState::kDisarmed);
  }
  void arm() {
    bootToDisarmed();
    static_cast<void>(command(OperatorCommand::kDisarm));
    ASSERT_EQ(command(OperatorCommand::kArm).state, SupervisorState::kArmed);
  }

  Supervisor sup;
  std::uint64_t now_ns = 1'000'000'000U;
  OperatorCommand last_command = OperatorCommand::kDisarm;
};

void expectZeroStandby(const SupervisorDecision& d) {
  EXPECT_FALSE(d.engage);
  EXPECT_FALSE(d.run_law);
  EXPECT_EQ(d.readiness, ThrusterReadiness::kStandby);
  const core::ThrusterVector full = core::ThrusterVector::Constant(0.8);
  core::ThrusterVector out = core::ThrusterVector::Constant(1.0);
  EXPECT_EQ(Supervisor::gateCommand(d, full, out), ThrusterReadiness::kStandby);
  EXPECT_TRUE(out.isZero(0.0));
}

TEST(Supervisor, DefaultConfigIsTheDocumentedOne) {
  const SupervisorConfig c;
  EXPECT_EQ(c.nav_timeout_ns, 20'000'000U);
  EXPECT_EQ(c.stall_timeout_ns, 5'000'000U);
  EXPECT_EQ(c.boot_fresh_samples, 10U);
  EXPECT_TRUE(c.valid());
}

TEST(Supervisor, BootLeavesAfterExactlyTheConfiguredFreshSamples) {
  Harness h;
  EXPECT_EQ(h.sup.state(), SupervisorState::kBoot);
  for (int i = 0; i < 9; ++i) {
    const SupervisorDecision& d = h.tick();
    EXPECT_EQ(d.state, SupervisorState::kBoot) << i;
    expectZeroStandby(d);
  }
  const SupervisorDecision& d = h.tick();
  EXPECT_EQ(d.state, SupervisorState::kDisarmed);
  EXPECT_TRUE(d.transitioned);
  expectZeroStandby(d);
}

TEST(Supervisor, BootCountRestartsOnStaleOrInvalidAndIgnoresTicksWithoutNewSample) {
  Harness h;
  for (int i = 0; i < 9; ++i) {
    static_cast<void>(h.tick());
  }
  SupervisorInput in = h.healthy();
  in.nav_invalid = true;
  static_cast<void>(h.sup.update(in));  // count back to 0
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(h.tick().state, SupervisorState::kBoot);
  }
  in = h.healthy();  // no new sample, still within the timeout: neither counts nor resets
  in.nav_fresh_valid = false;
  in.nav_age_ns = 5'000'000U;
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kBoot);
  in = h.healthy();  // stale: count back to 0
  in.nav_fresh_valid = false;
  in.nav_age_ns = 20'000'001U;
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kBoot);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(h.tick().state, SupervisorState::kBoot);
  }
  EXPECT_EQ(h.tick().state, SupervisorState::kDisarmed);
}

TEST(Supervisor, ZeroBootSamplesLeavesBootOnFirstUpdateEvenWithoutNavigation) {
  SupervisorConfig c;
  c.boot_fresh_samples = 0U;
  Supervisor sup(c);
  SupervisorInput in;  // no navigation ever
  in.now_ns = 1U;
  const SupervisorDecision& d = sup.update(in);
  EXPECT_EQ(d.state, SupervisorState::kDisarmed);
  EXPECT_TRUE((d.conditions & kReasonNavStale) != 0U);
  expectZeroStandby(d);
}

TEST(Supervisor, DisarmThenArmEngages) {
  Harness h;
  h.bootToDisarmed();
  expectZeroStandby(h.command(OperatorCommand::kDisarm));
  const SupervisorDecision& d = h.command(OperatorCommand::kArm);
  EXPECT_EQ(d.state, SupervisorState::kArmed);
  EXPECT_TRUE(d.transitioned);
  EXPECT_TRUE(d.run_law);
  EXPECT_TRUE(d.engage);
  EXPECT_EQ(d.readiness, ThrusterReadiness::kEngaged);
  const core::ThrusterVector cmd = core::ThrusterVector::Constant(0.3);
  core::ThrusterVector out = core::ThrusterVector::Zero();
  EXPECT_EQ(Supervisor::gateCommand(d, cmd, out), ThrusterReadiness::kEngaged);
  EXPECT_EQ(out, cmd);
  EXPECT_EQ(h.tick().state, SupervisorState::kArmed);  // stays armed while healthy
}

TEST(Supervisor, ArmStreamPresentAtPowerUpNeverArms) {
  Harness h;
  h.last_command = OperatorCommand::kArm;
  for (int i = 0; i < 50; ++i) {
    expectZeroStandby(h.command(OperatorCommand::kArm));
  }
  EXPECT_EQ(h.sup.state(), SupervisorState::kDisarmed);
  EXPECT_EQ(h.sup.counters().arm_refusals, 1U);  // one request, repeated: one refusal
  static_cast<void>(h.command(OperatorCommand::kDisarm));
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kArmed);
}

TEST(Supervisor, ArmIsRefusedDuringBoot) {
  Harness h;
  static_cast<void>(h.command(OperatorCommand::kDisarm));
  expectZeroStandby(h.command(OperatorCommand::kArm));
  EXPECT_EQ(h.sup.state(), SupervisorState::kBoot);
  EXPECT_EQ(h.sup.counters().arm_refusals, 1U);
}

TEST(Supervisor, DisarmFromArmed) {
  Harness h;
  h.arm();
  const SupervisorDecision& d = h.command(OperatorCommand::kDisarm);
  EXPECT_EQ(d.state, SupervisorState::kDisarmed);
  EXPECT_EQ(d.fault_reasons, kReasonNone);
  expectZeroStandby(d);
  EXPECT_EQ(h.sup.counters().disarms, 1U);
}

// One unsafe condition, applied to a healthy input.
struct Condition {
  const char* name;
  std::uint32_t reason;
  void (*apply)(SupervisorInput&);
};

const Condition kConditions[] = {
    {"NavStale", kReasonNavStale,
     [](SupervisorInput& in) {
       in.nav_fresh_valid = false;
       in.nav_age_ns = 20'000'001U;
     }},
    {"NavNever", kReasonNavStale,
     [](SupervisorInput& in) {
       in.nav_fresh_valid = false;
       in.nav_age_ns = SupervisorInput::kNavNever;
     }},
    {"NavInvalid", kReasonNavInvalid, [](SupervisorInput& in) { in.nav_invalid = true; }},
    {"NonFiniteOutput", kReasonNonFiniteOutput,
     [](SupervisorInput& in) { in.last_step_output_finite = false; }},
    {"CoreNonFiniteInput", kReasonCoreFault,
     [](SupervisorInput& in) { in.last_step_faults = core::kFaultNonFiniteInput; }},
    {"CoreNonFiniteOutput", kReasonCoreFault,
     [](SupervisorInput& in) { in.last_step_faults = core::kFaultNonFiniteOutput | core::kFaultWeightNorm; }},
    {"CoreNoThrusters", kReasonCoreFault,
     [](SupervisorInput& in) { in.last_step_faults = core::kFaultNoThrusters; }},
    {"LoopStall", kReasonLoopStall, [](SupervisorInput& in) { in.last_step_ns = in.now_ns - 5'000'001U; }},
};

class SupervisorCondition : public ::testing::TestWithParam<Condition> {};

// The conditions that fault an armed vehicle on the tick they are seen: all but NavInvalid (see
// InvalidNavigationWhileArmedIsReportedButGoesStaleToFault).
class SupervisorFatalCondition : public ::testing::TestWithParam<Condition> {};

TEST_P(SupervisorFatalCondition, ArmedFaultsAndZeroesOnTheSameTick) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy();
  GetParam().apply(in);
  const SupervisorDecision& d = h.sup.update(in);
  EXPECT_EQ(d.state, SupervisorState::kFault);
  EXPECT_TRUE(d.transitioned);
  EXPECT_EQ(d.fault_reasons, GetParam().reason);
  EXPECT_TRUE((d.conditions & GetParam().reason) != 0U);
  expectZeroStandby(d);
  EXPECT_EQ(h.sup.counters().faults, 1U);
  if (GetParam().reason == kReasonCoreFault) {
    EXPECT_EQ(d.core_faults, in.last_step_faults & kFatalCoreFaults);  // informational bits not latched
  } else {
    EXPECT_EQ(d.core_faults, core::kFaultNone);
  }
}

TEST_P(SupervisorCondition, ArmIsRefusedInDisarmedAndTheConditionIsReported) {
  Harness h;
  h.bootToDisarmed();
  static_cast<void>(h.command(OperatorCommand::kDisarm));
  SupervisorInput in = h.healthy();
  GetParam().apply(in);
  in.command = OperatorCommand::kArm;
  in.command_new = true;
  h.last_command = OperatorCommand::kArm;
  const SupervisorDecision& d = h.sup.update(in);
  EXPECT_EQ(d.state, SupervisorState::kDisarmed);  // not a fault: nothing was armed
  EXPECT_TRUE((d.conditions & GetParam().reason) != 0U);
  expectZeroStandby(d);
  EXPECT_EQ(h.sup.counters().arm_refusals, 1U);
  // The condition clears; the operator's Arm stream goes on: still disarmed until Disarm → Arm.
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kDisarmed);
  }
  static_cast<void>(h.command(OperatorCommand::kDisarm));
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kArmed);
}

INSTANTIATE_TEST_SUITE_P(All, SupervisorCondition, ::testing::ValuesIn(kConditions),
                         [](const ::testing::TestParamInfo<Condition>& p) { return p.param.name; });

std::vector<Condition> fatalConditions() {
  std::vector<Condition> out;
  for (const Condition& c : kConditions) {
    if (c.reason != kReasonNavInvalid)
      out.push_back(c);
  }
  return out;
}
INSTANTIATE_TEST_SUITE_P(AllButNavInvalid, SupervisorFatalCondition, ::testing::ValuesIn(fatalConditions()),
                         [](const ::testing::TestParamInfo<Condition>& p) { return p.param.name; });

TEST(Supervisor, InvalidNavigationWhileArmedIsReportedButGoesStaleToFault) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy();
  in.nav_invalid = true;
  in.nav_fresh_valid = false;
  const SupervisorDecision& d = h.sup.update(in);
  EXPECT_EQ(d.state, SupervisorState::kArmed)
      << "one rejected sample: the law goes on with the last valid one";
  EXPECT_NE(d.conditions & kReasonNavInvalid, 0U) << "but it is reported";
  EXPECT_TRUE(d.engage);
  // Invalid samples do not refresh the age: once it passes the timeout the vehicle faults as stale.
  in.nav_age_ns = 20'000'001U;
  const SupervisorDecision& late = h.sup.update(in);
  EXPECT_EQ(late.state, SupervisorState::kFault);
  EXPECT_NE(late.fault_reasons & kReasonNavStale, 0U);
  expectZeroStandby(late);
}

TEST(Supervisor, InformationalCoreFaultsDoNotFault) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy();
  in.last_step_faults = core::kFaultWeightNorm | core::kFaultAllocationInfeasible;
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kArmed);
}

// E-stop from every state: fault and zero on the very tick the command is read.
enum class From { kBoot, kDisarmed, kArmed, kFault };

const char* fromName(const ::testing::TestParamInfo<From>& info) {
  switch (info.param) {
    case From::kBoot:
      return "Boot";
    case From::kDisarmed:
      return "Disarmed";
    case From::kArmed:
      return "Armed";
    case From::kFault:
      return "Fault";
  }
  return "Unknown";
}

class SupervisorEStop : public ::testing::TestWithParam<From> {};

TEST_P(SupervisorEStop, FaultsAndZeroesOnTheSameTick) {
  Harness h;
  switch (GetParam()) {
    case From::kBoot:
      break;
    case From::kDisarmed:
      h.bootToDisarmed();
      break;
    case From::kArmed:
      h.arm();
      break;
    case From::kFault: {
      h.arm();
      SupervisorInput in = h.healthy();
      in.last_step_output_finite = false;
      ASSERT_EQ(h.sup.update(in).state, SupervisorState::kFault);
      break;
    }
  }
  const std::uint32_t faults_before = h.sup.counters().faults;
  const SupervisorDecision& d = h.command(OperatorCommand::kEStop);
  EXPECT_EQ(d.state, SupervisorState::kFault);
  EXPECT_TRUE((d.fault_reasons & kReasonEStop) != 0U);
  expectZeroStandby(d);
  EXPECT_EQ(h.sup.counters().estops, 1U);
  EXPECT_EQ(h.sup.counters().faults, faults_before + (GetParam() == From::kFault ? 0U : 1U));
  // Latched: e-stop frames stop, everything is healthy, still fault.
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(h.tick().state, SupervisorState::kFault);
  }
}

INSTANTIATE_TEST_SUITE_P(AllStates, SupervisorEStop,
                         ::testing::Values(From::kBoot, From::kDisarmed, From::kArmed, From::kFault),
                         fromName);

TEST(Supervisor, StaleNavigationFaultsAfterExactlyTheBound) {
  Harness h;
  h.arm();
  const std::uint64_t last_nav_ns = h.now_ns;  // the arm tick carried the last sample
  for (int i = 1; i <= 20; ++i) {              // age 1 ms … 20 ms = nav_timeout_ns: still armed
    SupervisorInput in = h.healthy();
    in.nav_fresh_valid = false;
    in.nav_age_ns = in.now_ns - last_nav_ns;
    EXPECT_EQ(h.sup.update(in).state, SupervisorState::kArmed) << "age " << in.nav_age_ns;
  }
  SupervisorInput in = h.healthy();
  in.nav_fresh_valid = false;
  in.nav_age_ns = in.now_ns - last_nav_ns;  // 21 ms = timeout + 1 tick: zero now
  const SupervisorDecision& d = h.sup.update(in);
  EXPECT_EQ(d.state, SupervisorState::kFault);
  EXPECT_EQ(d.fault_reasons, kReasonNavStale);
  expectZeroStandby(d);
  EXPECT_LE(in.now_ns - last_nav_ns, h.sup.config().nav_timeout_ns + kTickNs);  // docs/architecture.md §7

  // Age one nanosecond past the bound is already stale.
  Harness g;
  g.arm();
  SupervisorInput at = g.healthy();
  at.nav_fresh_valid = false;
  at.nav_age_ns = 20'000'000U;
  EXPECT_EQ(g.sup.update(at).state, SupervisorState::kArmed);
  at = g.healthy();
  at.nav_fresh_valid = false;
  at.nav_age_ns = 20'000'001U;
  EXPECT_EQ(g.sup.update(at).state, SupervisorState::kFault);
}

TEST(Supervisor, StallFaultsAfterExactlyTheBound) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy();
  in.last_step_ns = in.now_ns - 5'000'000U;  // exactly stall_timeout_ns: not a stall
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kArmed);
  in = h.healthy();
  in.last_step_ns = in.now_ns - 5'000'001U;
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kFault);
  EXPECT_EQ(h.sup.counters().stalls, 1U);
}

TEST(Supervisor, NoStepYetIsNotAStall) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy();
  in.last_step_ns = SupervisorInput::kNoStepYet;
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kArmed);
}

TEST(Supervisor, FaultNeverRecoversByItself) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy();
  in.last_step_output_finite = false;
  ASSERT_EQ(h.sup.update(in).state, SupervisorState::kFault);
  for (int i = 0; i < 1000; ++i) {  // healthy again, the operator's Arm stream continues
    const SupervisorDecision& d = h.command(OperatorCommand::kArm);
    EXPECT_EQ(d.state, SupervisorState::kFault);
    EXPECT_EQ(d.fault_reasons, kReasonNonFiniteOutput);  // latched, though no longer observed
    expectZeroStandby(d);
  }
}

TEST(Supervisor, ArmInFaultIsRefusedAndReArmNeedsDisarmThenArm) {
  Harness h;
  h.arm();
  ASSERT_EQ(h.command(OperatorCommand::kEStop).state, SupervisorState::kFault);
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kFault);  // no shortcut to armed
  EXPECT_EQ(h.sup.counters().arm_refusals, 1U);
  const SupervisorDecision& d = h.command(OperatorCommand::kDisarm);
  EXPECT_EQ(d.state, SupervisorState::kDisarmed);
  EXPECT_EQ(d.fault_reasons, kReasonNone);
  expectZeroStandby(d);
  const SupervisorDecision& armed = h.command(OperatorCommand::kArm);
  EXPECT_EQ(armed.state, SupervisorState::kArmed);
  EXPECT_TRUE(armed.engage);
}

TEST(Supervisor, InvalidConfigIsAPermanentFault) {
  SupervisorConfig c;
  c.nav_timeout_ns = 0U;
  Harness h(c);
  EXPECT_EQ(h.sup.state(), SupervisorState::kFault);
  EXPECT_EQ(h.sup.decision().fault_reasons, kReasonConfig);
  for (const OperatorCommand cmd :
       {OperatorCommand::kDisarm, OperatorCommand::kArm, OperatorCommand::kDisarm, OperatorCommand::kArm}) {
    const SupervisorDecision& d = h.command(cmd);
    EXPECT_EQ(d.state, SupervisorState::kFault);
    expectZeroStandby(d);
  }
  SupervisorConfig s;
  s.stall_timeout_ns = 0U;
  EXPECT_FALSE(s.valid());
  SupervisorConfig b;
  b.boot_fresh_samples = SupervisorConfig::kMaxBootFreshSamples + 1U;
  EXPECT_FALSE(b.valid());
}

TEST(Supervisor, GateZeroesNonFiniteCommandsEvenWhenEngaged) {
  SupervisorDecision d;
  d.engage = true;
  core::ThrusterVector cmd = core::ThrusterVector::Constant(0.2);
  cmd(3) = std::numeric_limits<double>::quiet_NaN();
  core::ThrusterVector out = core::ThrusterVector::Constant(1.0);
  EXPECT_EQ(Supervisor::gateCommand(d, cmd, out), ThrusterReadiness::kStandby);
  EXPECT_TRUE(out.isZero(0.0));
}

TEST(Supervisor, CountersFollowASession) {
  Harness h;
  h.arm();                                                 // 10 boot + Disarm + Arm ticks
  static_cast<void>(h.tick());                             // armed
  static_cast<void>(h.command(OperatorCommand::kDisarm));  // armed → disarmed
  static_cast<void>(h.command(OperatorCommand::kArm));     // → armed
  static_cast<void>(h.command(OperatorCommand::kEStop));   // → fault
  static_cast<void>(h.command(OperatorCommand::kDisarm));  // → disarmed
  SupervisorInput in = h.healthy();                        // stale while disarmed: counted, no fault
  in.nav_fresh_valid = false;
  in.nav_age_ns = SupervisorInput::kNavNever;
  static_cast<void>(h.sup.update(in));
  const SupervisorCounters& c = h.sup.counters();
  EXPECT_EQ(c.ticks, 18U);
  EXPECT_EQ(c.arms, 2U);
  EXPECT_EQ(c.disarms, 2U);
  EXPECT_EQ(c.faults, 1U);
  EXPECT_EQ(c.estops, 1U);
  EXPECT_EQ(c.arm_refusals, 0U);
  EXPECT_EQ(c.nav_stale_ticks, 1U);
  EXPECT_EQ(c.stalls, 0U);
  EXPECT_EQ(c.standby_ticks, 18U - 3U);  // armed ticks: arm, tick, re-arm
}

}  // namespace
}  // namespace auv::app
