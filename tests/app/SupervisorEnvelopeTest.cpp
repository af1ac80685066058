// SupervisorEnvelopeTest.cpp — the vehicle envelope (docs/architecture.md §7): app::VehicleEnvelope on its
// own (each bound separately, inclusive, NaN never inside, off by default), the supervisor rule (outside →
// fault on that tick with zero command and kReasonEnvelope; back inside → still fault until Disarm → Arm;
// arming refused outside) and the controller node on a bus (the first sample outside is answered with
// Standby zeros, the ControllerStatus carries the bit, the law never steps on it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "app/ControllerNode.hpp"
#include "app/Supervisor.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"

namespace auv::app {
namespace {

using protocol::OperatorCommand;
using protocol::ThrusterReadiness;

constexpr std::uint64_t kMs = 1'000'000U;  // [ns]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

VehicleEnvelope fullEnvelope() {
  VehicleEnvelope e;
  e.max_roll_rad = 0.5;
  e.max_pitch_rad = 0.4;
  e.max_depth_m = 100.0;
  e.min_depth_m = -1.0;
  e.max_speed_m_s = 2.0;
  return e;
}

/// One bound of the envelope: set it alone, and move η/ν to a value of that quantity.
struct Bound {
  const char* name;
  void (*set)(VehicleEnvelope&);
  void (*put)(core::Vector6& eta, core::Vector6& nu, double value);
  double limit;   //!< the bound's value (inside, bounds are inclusive)
  double beyond;  //!< just outside
  double other;   //!< the mirror side: inside for |·| bounds and for min/max depth
};

const Bound kBounds[] = {
    {"RollPositive", [](VehicleEnvelope& e) { e.max_roll_rad = 0.5; },
     [](core::Vector6& eta, core::Vector6&, double v) { eta(3) = v; }, 0.5, 0.5000001, -0.5},
    {"RollNegative", [](VehicleEnvelope& e) { e.max_roll_rad = 0.5; },
     [](core::Vector6& eta, core::Vector6&, double v) { eta(3) = v; }, -0.5, -0.5000001, 0.5},
    {"PitchPositive", [](VehicleEnvelope& e) { e.max_pitch_rad = 0.4; },
     [](core::Vector6& eta, core::Vector6&, double v) { eta(4) = v; }, 0.4, 0.4000001, -0.4},
    {"PitchNegative", [](VehicleEnvelope& e) { e.max_pitch_rad = 0.4; },
     [](core::Vector6& eta, core::Vector6&, double v) { eta(4) = v; }, -0.4, -0.4000001, 0.4},
    {"MaxDepth", [](VehicleEnvelope& e) { e.max_depth_m = 100.0; },
     [](core::Vector6& eta, core::Vector6&, double v) { eta(2) = v; }, 100.0, 100.0001, -500.0},
    {"MinDepth", [](VehicleEnvelope& e) { e.min_depth_m = -1.0; },
     [](core::Vector6& eta, core::Vector6&, double v) { eta(2) = v; }, -1.0, -1.0001, 500.0},
    {"SpeedSurge", [](VehicleEnvelope& e) { e.max_speed_m_s = 2.0; },
     [](core::Vector6&, core::Vector6& nu, double v) { nu(0) = v; }, 2.0, 2.000001, -2.0},
    {"SpeedSway", [](VehicleEnvelope& e) { e.max_speed_m_s = 2.0; },
     [](core::Vector6&, core::Vector6& nu, double v) { nu(1) = v; }, -2.0, -2.000001, 2.0},
    {"SpeedHeave", [](VehicleEnvelope& e) { e.max_speed_m_s = 2.0; },
     [](core::Vector6&, core::Vector6& nu, double v) { nu(2) = v; }, 2.0, 2.000001, -2.0},
};

class EnvelopeBound : public ::testing::TestWithParam<Bound> {};

TEST_P(EnvelopeBound, InsideUpToTheBoundOutsideBeyondAndOnlyThisBoundChecks) {
  const Bound& b = GetParam();
  VehicleEnvelope e;
  b.set(e);
  ASSERT_TRUE(e.enabled());
  ASSERT_TRUE(e.valid());
  core::Vector6 eta = core::Vector6::Zero();
  core::Vector6 nu = core::Vector6::Zero();
  EXPECT_TRUE(e.contains(eta, nu));
  b.put(eta, nu, b.limit);
  EXPECT_TRUE(e.contains(eta, nu)) << "bounds are inclusive";
  b.put(eta, nu, b.other);
  EXPECT_TRUE(e.contains(eta, nu));
  b.put(eta, nu, b.beyond);
  EXPECT_FALSE(e.contains(eta, nu));
  b.put(eta, nu, kNaN);
  EXPECT_FALSE(e.contains(eta, nu)) << "NaN is not inside";
  // The quantities whose bounds are not set do not matter, however far out they are.
  const std::string name = b.name;
  const bool speed = name.rfind("Speed", 0) == 0;
  const bool roll = name.rfind("Roll", 0) == 0;
  const bool pitch = name.rfind("Pitch", 0) == 0;
  const bool depth = name.find("Depth") != std::string::npos;
  core::Vector6 far_eta;
  far_eta << 1e4, -1e4, depth ? 0.0 : 5000.0, roll ? 0.0 : 3.0, pitch ? 0.0 : 1.5, -3.0;
  core::Vector6 far_nu;
  far_nu << (speed ? 0.0 : 40.0), 0.0, 0.0, 19.0, -19.0, 19.0;
  b.put(far_eta, far_nu, b.limit);
  EXPECT_TRUE(e.contains(far_eta, far_nu));
}

INSTANTIATE_TEST_SUITE_P(All, EnvelopeBound, ::testing::ValuesIn(kBounds),
                         [](const ::testing::TestParamInfo<Bound>& p) { return p.param.name; });

TEST(VehicleEnvelope, OffByDefaultAcceptsAnythingAndIsValid) {
  const VehicleEnvelope e;
  EXPECT_FALSE(e.enabled());
  EXPECT_TRUE(e.valid());
  core::Vector6 eta = core::Vector6::Constant(1e9);
  const core::Vector6 nu = core::Vector6::Constant(kNaN);
  EXPECT_TRUE(e.contains(eta, nu)) << "without the [envelope] table nothing changes";
  EXPECT_TRUE(SupervisorConfig{}.valid());
}

TEST(VehicleEnvelope, SpeedIsTheNormOfUVW) {
  VehicleEnvelope e;
  e.max_speed_m_s = 2.0;
  const core::Vector6 eta = core::Vector6::Zero();
  core::Vector6 nu = core::Vector6::Zero();
  nu << 1.5, 1.0, 0.5, 10.0, 10.0, 10.0;  // ‖(u,v,w)‖ = 1.87; rates do not count
  EXPECT_TRUE(e.contains(eta, nu));
  nu << 1.5, 1.2, 0.5, 0.0, 0.0, 0.0;  // 1.985
  EXPECT_TRUE(e.contains(eta, nu));
  nu << 1.5, 1.3, 0.5, 0.0, 0.0, 0.0;  // 2.047
  EXPECT_FALSE(e.contains(eta, nu));
}

TEST(VehicleEnvelope, AnyNonFiniteCheckedQuantityIsOutsideOnceEnabled) {
  VehicleEnvelope e;
  e.max_depth_m = 100.0;  // one bound set: the envelope is on
  for (int i : {2, 3, 4}) {
    core::Vector6 eta = core::Vector6::Zero();
    eta(i) = kNaN;
    EXPECT_FALSE(e.contains(eta, core::Vector6::Zero())) << "eta " << i;
    eta(i) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(e.contains(eta, core::Vector6::Zero())) << "eta " << i;
  }
  for (int i : {0, 1, 2}) {
    core::Vector6 nu = core::Vector6::Zero();
    nu(i) = kNaN;
    EXPECT_FALSE(e.contains(core::Vector6::Zero(), nu)) << "nu " << i;
  }
}

TEST(VehicleEnvelope, InvalidBoundsMakeAPermanentConfigFault) {
  const auto bad = [](void (*edit)(VehicleEnvelope&)) {
    SupervisorConfig c;
    c.envelope = fullEnvelope();
    edit(c.envelope);
    return c;
  };
  const std::vector<SupervisorConfig> configs{
      bad([](VehicleEnvelope& e) { e.max_roll_rad = 0.0; }),
      bad([](VehicleEnvelope& e) { e.max_pitch_rad = -0.1; }),
      bad([](VehicleEnvelope& e) { e.max_speed_m_s = kNaN; }),
      bad([](VehicleEnvelope& e) { e.max_depth_m = kNaN; }),
      bad([](VehicleEnvelope& e) { e.min_depth_m = 100.0; }),  // = max_depth_m
  };
  for (const SupervisorConfig& c : configs) {
    EXPECT_FALSE(c.valid());
    const Supervisor s(c);
    EXPECT_EQ(s.state(), SupervisorState::kFault);
    EXPECT_EQ(s.decision().fault_reasons, kReasonConfig);
  }
  SupervisorConfig good;
  good.envelope = fullEnvelope();
  EXPECT_TRUE(good.valid());
}

// ---- the supervisor rule -------------------------------------------------------------------------------

class Harness {
 public:
  explicit Harness(const VehicleEnvelope& e = fullEnvelope()) : sup(config(e)) {}
  static SupervisorConfig config(const VehicleEnvelope& e) {
    SupervisorConfig c;
    c.envelope = e;
    return c;
  }
  /// Healthy input for the next tick with a sample at (eta, nu).
  SupervisorInput healthy(const core::Vector6& eta = core::Vector6::Zero(),
                          const core::Vector6& nu = core::Vector6::Zero()) {
    now_ns += kMs;
    SupervisorInput in;
    in.now_ns = now_ns;
    in.nav_fresh_valid = true;
    in.nav_age_ns = 0U;
    in.nav_sample = true;
    in.nav_eta = eta;
    in.nav_nu = nu;
    in.last_step_ns = now_ns - kMs;
    in.command = last_command;
    return in;
  }
  const SupervisorDecision& tick(const core::Vector6& eta = core::Vector6::Zero()) {
    return sup.update(healthy(eta));
  }
  const SupervisorDecision& command(OperatorCommand c, const core::Vector6& eta = core::Vector6::Zero()) {
    SupervisorInput in = healthy(eta);
    in.command = c;
    in.command_new = true;
    last_command = c;
    return sup.update(in);
  }
  void arm() {
    for (int i = 0; i < 10; ++i) {
      static_cast<void>(tick());
    }
    ASSERT_EQ(sup.state(), SupervisorState::kDisarmed);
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
  core::ThrusterVector out = core::ThrusterVector::Constant(1.0);
  EXPECT_EQ(Supervisor::gateCommand(d, core::ThrusterVector::Constant(0.8), out),
            ThrusterReadiness::kStandby);
  EXPECT_TRUE(out.isZero(0.0));
}

core::Vector6 deep(double z) {
  core::Vector6 eta = core::Vector6::Zero();
  eta(2) = z;
  return eta;
}

TEST(SupervisorEnvelope, ArmedSampleOutsideFaultsOnThatTickWithZeroCommandAndTheReason) {
  Harness h;
  h.arm();
  EXPECT_EQ(h.tick(deep(100.0)).state, SupervisorState::kArmed) << "on the bound is inside";
  const SupervisorDecision& d = h.tick(deep(100.5));
  EXPECT_EQ(d.state, SupervisorState::kFault);
  EXPECT_TRUE(d.transitioned);
  EXPECT_EQ(d.fault_reasons, kReasonEnvelope);
  EXPECT_NE(d.conditions & kReasonEnvelope, 0U);
  expectZeroStandby(d);
  EXPECT_EQ(h.sup.counters().faults, 1U);
  EXPECT_EQ(h.sup.counters().envelope_ticks, 1U);
}

TEST(SupervisorEnvelope, BackInsideStaysFaultedUntilDisarmThenArmEdge) {
  Harness h;
  h.arm();
  core::Vector6 rolled = core::Vector6::Zero();
  rolled(3) = -0.7;
  ASSERT_EQ(h.tick(rolled).state, SupervisorState::kFault);
  for (int i = 0; i < 50; ++i) {
    const SupervisorDecision& d = h.tick();
    EXPECT_EQ(d.state, SupervisorState::kFault) << "a fault never clears itself";
    EXPECT_EQ(d.conditions & kReasonEnvelope, 0U) << "inside again: no longer observed";
    EXPECT_EQ(d.fault_reasons, kReasonEnvelope) << "but still latched";
    expectZeroStandby(d);
  }
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kFault) << "an Arm alone does not leave";
  EXPECT_EQ(h.command(OperatorCommand::kDisarm).state, SupervisorState::kDisarmed);
  EXPECT_EQ(h.sup.decision().fault_reasons, kReasonNone);
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kArmed);
  EXPECT_EQ(h.sup.counters().envelope_ticks, 1U);
}

TEST(SupervisorEnvelope, ArmingIsRefusedOutsideAndCounted) {
  Harness h;
  for (int i = 0; i < 10; ++i) {
    static_cast<void>(h.tick(deep(150.0)));  // boot is not held up by the envelope, only arming
  }
  ASSERT_EQ(h.sup.state(), SupervisorState::kDisarmed);
  static_cast<void>(h.command(OperatorCommand::kDisarm, deep(150.0)));
  const SupervisorDecision& d = h.command(OperatorCommand::kArm, deep(150.0));
  EXPECT_EQ(d.state, SupervisorState::kDisarmed) << "refused, not a fault";
  EXPECT_NE(d.conditions & kReasonEnvelope, 0U);
  expectZeroStandby(d);
  EXPECT_EQ(h.sup.counters().arm_refusals, 1U);
  // Back inside, the Arm stream that was refused does not arm; a new edge does.
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kDisarmed);
  static_cast<void>(h.command(OperatorCommand::kDisarm));
  EXPECT_EQ(h.command(OperatorCommand::kArm).state, SupervisorState::kArmed);
}

TEST(SupervisorEnvelope, EachBoundAloneFaultsAnArmedVehicle) {
  for (const Bound& b : kBounds) {
    VehicleEnvelope e;
    b.set(e);
    Harness h(e);
    h.arm();
    core::Vector6 eta = core::Vector6::Zero();
    core::Vector6 nu = core::Vector6::Zero();
    b.put(eta, nu, b.limit);
    EXPECT_EQ(h.sup.update(h.healthy(eta, nu)).state, SupervisorState::kArmed) << b.name;
    b.put(eta, nu, b.beyond);
    const SupervisorDecision& d = h.sup.update(h.healthy(eta, nu));
    EXPECT_EQ(d.state, SupervisorState::kFault) << b.name;
    EXPECT_EQ(d.fault_reasons, kReasonEnvelope) << b.name;
  }
}

TEST(SupervisorEnvelope, NaNSampleFaultsAnArmedVehicle) {
  Harness h;
  h.arm();
  core::Vector6 eta = core::Vector6::Zero();
  eta(4) = kNaN;
  const SupervisorDecision& d = h.tick(eta);
  EXPECT_EQ(d.state, SupervisorState::kFault);
  EXPECT_EQ(d.fault_reasons, kReasonEnvelope);
}

TEST(SupervisorEnvelope, WithoutASampleTheEnvelopeIsNotCheckedStaleNavigationIs) {
  Harness h;
  h.arm();
  SupervisorInput in = h.healthy(deep(500.0));
  in.nav_sample = false;  // nothing fresh to check: a tick without a new sample, still within the timeout
  in.nav_fresh_valid = false;
  in.nav_age_ns = 5 * kMs;
  EXPECT_EQ(h.sup.update(in).state, SupervisorState::kArmed);
  EXPECT_EQ(h.sup.counters().envelope_ticks, 0U);
}

TEST(SupervisorEnvelope, OffEnvelopeNeverReportsTheReason) {
  Harness h{VehicleEnvelope{}};
  h.arm();
  core::Vector6 eta = core::Vector6::Constant(1e4);
  const core::Vector6 nu = core::Vector6::Constant(40.0);
  const SupervisorDecision& d = h.sup.update(h.healthy(eta, nu));
  EXPECT_EQ(d.state, SupervisorState::kArmed);
  EXPECT_EQ(d.conditions, kReasonNone);
}

// ---- the controller node on a bus ----------------------------------------------------------------------

class FixedLaw final : public ControlLaw {
 public:
  const core::CoreOutput& step(const core::Measurement& m, std::uint64_t tick) override {
    stepped_on.push_back(m.eta);
    out_.tick = tick;
    out_.allocation.command = core::ThrusterVector::Constant(0.25);
    return out_;
  }
  bool reset(const core::Vector6& /*eta*/) override { return true; }
  std::vector<core::Vector6> stepped_on;

 private:
  core::CoreOutput out_{};
};

struct Rig {
  Rig() : node(port_node, law, config()) {
    EXPECT_TRUE(bus.attach(port_node));
    EXPECT_TRUE(bus.attach(port));
  }
  static ControllerNodeConfig config() {
    ControllerNodeConfig c;
    c.lock_step = true;
    c.supervisor.stall_timeout_ns = 500 * kMs;
    c.supervisor.envelope = fullEnvelope();
    c.status_every = 1U;
    return c;
  }
  void op(OperatorCommand c) {
    protocol::EStopArmMsg m;
    m.command = c;
    hal::CanFrame f{};
    ASSERT_EQ(protocol::EStopArmCodec::encode(m, op_counter.next(), f), protocol::EncodeStatus::kOk);
    ASSERT_EQ(port.send(f), hal::IoResult::kOk);
  }
  /// Sample k at k ms, one node iteration; returns the ThrusterCmd frames and the last status it sent.
  const NodeTelemetry& sample(std::uint32_t k, const core::Vector6& eta = core::Vector6::Zero(),
                              const core::Vector6& nu = core::Vector6::Zero()) {
    protocol::NavStateMsg m;
    m.tick = k;
    m.eta = eta;
    m.nu = nu;
    hal::CanFrame f{};
    EXPECT_EQ(protocol::NavStateCodec::encode(m, nav_counter.next(), f), protocol::EncodeStatus::kOk);
    EXPECT_EQ(port.send(f), hal::IoResult::kOk);
    bus.setTimeNs(k * kMs);
    timing.last_iteration_done_ns = k * kMs;
    const NodeTelemetry& t = node.tick(k * kMs, timing);
    cmds.clear();
    while (port.receive(f) == hal::IoResult::kOk) {
      if (f.id == protocol::ThrusterCmdCodec::kId) {
        protocol::ThrusterCmdMsg c;
        EXPECT_EQ(protocol::ThrusterCmdCodec::decode(f, c), protocol::DecodeStatus::kOk);
        cmds.push_back(c);
      } else if (f.id == protocol::ControllerStatusCodec::kId) {
        EXPECT_EQ(protocol::ControllerStatusCodec::decode(f, status), protocol::DecodeStatus::kOk);
      }
    }
    return t;
  }
  hal::InProcessBus bus;
  hal::InProcessPort port_node;
  hal::InProcessPort port;
  FixedLaw law;
  ControllerNode node;
  LoopTiming timing{};
  protocol::AliveCounter nav_counter{};
  protocol::AliveCounter op_counter{};
  std::vector<protocol::ThrusterCmdMsg> cmds;
  protocol::ControllerStatusMsg status{};
};

TEST(ControllerNodeEnvelope, FirstSampleOutsideIsAnsweredWithStandbyZerosAndReported) {
  Rig r;
  r.op(OperatorCommand::kDisarm);
  for (std::uint32_t k = 0; k < 10; ++k) {
    r.sample(k);
  }
  r.op(OperatorCommand::kArm);
  ASSERT_EQ(r.sample(10).state, SupervisorState::kArmed);
  ASSERT_EQ(r.cmds.size(), 1U);
  EXPECT_EQ(r.cmds[0].readiness, ThrusterReadiness::kEngaged);
  core::Vector6 nu = core::Vector6::Zero();
  nu(0) = 2.5;  // faster than max_speed_m_s = 2
  const std::size_t steps_before = r.law.stepped_on.size();
  const NodeTelemetry& t = r.sample(11, core::Vector6::Zero(), nu);
  EXPECT_EQ(t.state, SupervisorState::kFault);
  EXPECT_FALSE(t.stepped) << "the law never steps on a sample outside the envelope";
  EXPECT_EQ(r.law.stepped_on.size(), steps_before);
  ASSERT_EQ(r.cmds.size(), 1U);
  EXPECT_EQ(r.cmds[0].nav_tick, 11U);
  EXPECT_EQ(r.cmds[0].readiness, ThrusterReadiness::kStandby);
  EXPECT_TRUE(r.cmds[0].command.isZero(0.0));
  EXPECT_NE(t.status_flags & kReasonEnvelope, 0U);
  EXPECT_EQ(r.status.state, SupervisorState::kFault);
  EXPECT_NE(r.status.fault_flags & kReasonEnvelope, 0U) << "ControllerStatus.FaultFlags bit 15";
  // Inside again: zeros until the operator's Disarm → Arm.
  for (std::uint32_t k = 12; k < 40; ++k) {
    const NodeTelemetry& again = r.sample(k);
    EXPECT_EQ(again.state, SupervisorState::kFault);
    ASSERT_EQ(r.cmds.size(), 1U);
    EXPECT_TRUE(r.cmds[0].command.isZero(0.0));
    EXPECT_EQ(r.cmds[0].readiness, ThrusterReadiness::kStandby);
  }
  EXPECT_EQ(r.node.supervisor().counters().envelope_ticks, 1U);
}

}  // namespace
}  // namespace auv::app
