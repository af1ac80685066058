// SafetyRulesClosedLoopTest.cpp — two safety rules in the closed loop, the real ControllerNode against the
// simulator through the offline runner's tick (offlineTick: SimNode.publish → in-process bus →
// ControllerNode.tick → SimNode.receive → advance), on the shipped BlueROV2 Heavy scenario:
//  - the vehicle envelope (firmware [envelope], docs/architecture.md §7): with a max_roll_rad tighter than
//    the trajectory's 10° roll steps, the node faults on the first sample outside and from that tick on
//    sends only Standby zeros, which is also what the plant's ESC models get;
//  - the honest navigation encoder (SimNode::publish): a sample beyond NavState's DBC range goes out with
//    the out-of-range marker instead of a clamped value; the node rejects every such frame, never steps on
//    a clamped value, and its navigation goes stale → fault → zero thrust within nav_timeout + 1 tick.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "app/ControllerNode.hpp"
#include "app/EscStack.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/offline/SimNode.hpp"
#include "tests/sim_host/offline/CsvTestSupport.hpp"

namespace auv::sim {
namespace {

const std::string kConfig = AUV_CONFIG_DIR;
using testing::loadOrDie;

/// The offline runner's set-up (OfflineRun.cpp) with the pieces kept, so a test can look at every tick.
struct Loop {
  explicit Loop(const Scenario& sc) : plant(makeBlueRov2HeavyPlant()), sim(sc, *plant, sim_port) {
    EXPECT_TRUE(bus.attach(fw_port));
    EXPECT_TRUE(bus.attach(sim_port));
    core::CoreParams params = sc.core;
    params.controller.mode = core::ControllerMode::kNn;
    EXPECT_TRUE(law.init(params, sc.firmware.initial_eta, nullptr));
    esc = std::make_unique<app::EscStack>(sc.firmware.esc, sc.core.thrusters.count, true);
    node = std::make_unique<app::ControllerNode>(
        fw_port, law, esc->output(), sc.firmware.nodeConfig(config::LoopTiming::kLockStep), esc->health());
    dt = sc.dt();
  }
  OfflineTick tick(std::uint64_t k) {
    const auto now_ns = static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * dt * 1e9));
    return offlineTick(bus, sim, *node, k, now_ns);
  }
  hal::InProcessBus bus;
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  std::unique_ptr<PlantModel> plant;
  SimNode sim;
  app::CoreControlLaw law;
  std::unique_ptr<app::EscStack> esc;
  std::unique_ptr<app::ControllerNode> node;
  double dt = 0.001;
};

TEST(SafetyRulesClosedLoop, LeavingTheEnvelopeFaultsOnTheFirstSampleOutsideAndZeroesThrustFromThen) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_square.toml");
  ASSERT_TRUE(sc.firmware.envelope.enabled()) << "the shipped image states its envelope";
  constexpr double kMaxRoll = 0.1;  // the trajectory's first roll step goes to 10° = 0.175 rad
  sc.firmware.envelope.max_roll_rad = kMaxRoll;
  sc.duration_s = 8.0;
  const auto owned = std::make_unique<Loop>(sc);  // the law and the plant are large: not on the stack
  Loop& loop = *owned;
  const auto ticks = static_cast<std::uint64_t>(std::llround(sc.duration_s / sc.dt()));
  std::uint64_t outside_at = OfflineRunResult::kNever;
  std::uint64_t armed_ticks = 0U;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const OfflineTick t = loop.tick(k);
    const app::NodeTelemetry& tel = t.node;
    ASSERT_TRUE(t.answered) << "every sample is answered (lock-step), faulted or not; tick " << k;
    ASSERT_TRUE(tel.nav_new) << k;
    const bool outside = std::fabs(tel.measurement.eta(3)) > kMaxRoll;
    if (outside_at == OfflineRunResult::kNever && outside) {
      outside_at = k;
      EXPECT_EQ(tel.state, app::SupervisorState::kFault) << "fault on the first tick outside, " << k;
      EXPECT_NE(tel.status_flags & app::kReasonEnvelope, 0U);
      EXPECT_EQ(loop.node->supervisor().decision().fault_reasons, app::kReasonEnvelope);
    }
    if (outside_at == OfflineRunResult::kNever) {
      armed_ticks += tel.state == app::SupervisorState::kArmed ? 1U : 0U;
      continue;
    }
    // From the first sample outside on: fault, no law step, Standby zeros sent and applied.
    ASSERT_EQ(tel.state, app::SupervisorState::kFault) << k;
    ASSERT_FALSE(tel.stepped) << k;
    ASSERT_EQ(tel.readiness, protocol::ThrusterReadiness::kStandby) << k;
    ASSERT_TRUE(tel.command.isZero(0.0)) << k;
    ASSERT_TRUE(loop.sim.lastCommand().isZero(0.0)) << "the plant's ESCs got zeros, tick " << k;
  }
  ASSERT_NE(outside_at, OfflineRunResult::kNever) << "the scenario never left the tightened envelope";
  EXPECT_GT(armed_ticks, 500U) << "the vehicle was armed and flying before it left the envelope";
  EXPECT_EQ(loop.node->supervisor().counters().faults, 1U);
  EXPECT_GE(loop.node->supervisor().counters().envelope_ticks, 1U);
  EXPECT_EQ(loop.node->navCounters().out_of_range, 0U);
}

TEST(SafetyRulesClosedLoop, ShippedEnvelopeDoesNotTripOnTheShippedScenario) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_square.toml");
  sc.duration_s = 8.0;
  const OfflineRunResult r = runOffline(sc, ControllerKind::kNn, "");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.node_fault_ticks, 0U);
  EXPECT_EQ(r.final_state, app::SupervisorState::kArmed);
  EXPECT_EQ(r.nav_out_of_range_sent, 0U);
}

TEST(SafetyRulesClosedLoop, NavigationBeyondTheWireRangeIsRejectedNotClampedAndFaults) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_square.toml");
  // Start 0.1 m short of NavState's ±100 km position range, moving at 2 m/s towards it: the plant crosses it
  // a few tens of ms after arming. The plant's own validity envelope is widened so the run goes on.
  constexpr double kWireLimit = 1.0e5;  // [m] PosX range (config/can/auv.dbc)
  sc.initial_eta(0) = kWireLimit - 0.1;
  sc.initial_nu(0) = 2.0;
  sc.envelope.max_position_m = 2.0e5;
  sc.arm_at_s = 0.02;
  sc.firmware.lock_step_nav_timeout_s = 0.02;  // the free-running bound (20 ms) in this lock-step run
  sc.duration_s = 1.0;
  const auto owned = std::make_unique<Loop>(sc);  // the law and the plant are large: not on the stack
  Loop& loop = *owned;
  const auto ticks = static_cast<std::uint64_t>(std::llround(sc.duration_s / sc.dt()));
  const std::uint64_t timeout_ticks = 20U;
  std::uint64_t first_marked = OfflineRunResult::kNever;
  std::uint64_t last_valid = 0U;
  std::uint64_t armed_steps = 0U;
  std::uint64_t fault_at = OfflineRunResult::kNever;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const std::uint64_t marked_before = loop.sim.stats().nav_out_of_range;
    const OfflineTick t = loop.tick(k);
    const app::NodeTelemetry& tel = t.node;
    const bool marked = loop.sim.stats().nav_out_of_range > marked_before;
    if (marked && first_marked == OfflineRunResult::kNever) {
      first_marked = k;
    }
    if (!marked) {
      last_valid = k;
    }
    if (tel.stepped) {
      ++armed_steps;
      // A clamped sample would read exactly 100 km; every sample the law used was the plant's, quantised.
      ASSERT_LT(tel.measurement.eta(0), kWireLimit) << "the law flew on a clamped position, tick " << k;
    }
    if (tel.state == app::SupervisorState::kFault && fault_at == OfflineRunResult::kNever) {
      fault_at = k;
    }
    if (fault_at != OfflineRunResult::kNever) {
      ASSERT_EQ(tel.state, app::SupervisorState::kFault) << k;
      ASSERT_TRUE(tel.command.isZero(0.0)) << k;
    }
  }
  ASSERT_NE(first_marked, OfflineRunResult::kNever) << "the plant never crossed the wire range";
  EXPECT_GT(armed_steps, 0U) << "armed and flying before the crossing";
  EXPECT_GT(loop.sim.eta()(0), kWireLimit) << "the plant is beyond the range (no clamped value sent)";
  // Every marked frame was rejected by the controller as out of range, none accepted.
  EXPECT_EQ(loop.node->navCounters().out_of_range, loop.sim.stats().nav_out_of_range);
  EXPECT_GT(loop.sim.stats().nav_out_of_range, 900U);
  // Stale → fault within nav_timeout + 1 tick of the last valid sample; zero thrust from then on.
  ASSERT_NE(fault_at, OfflineRunResult::kNever);
  EXPECT_LE(fault_at, last_valid + timeout_ticks + 1U);
  EXPECT_LT(last_valid, first_marked + 1U) << "the plant stays beyond the range once it crossed";
  EXPECT_NE(loop.node->supervisor().decision().fault_reasons & app::kReasonNavStale, 0U);
  // Lock-step: the simulator applies only answers to its samples, and a rejected sample gets none, so the
  // plant's ESC models stop on their own command timeout (scenario command_timeout_s, 0.1 s): at the end
  // the thrust has decayed through the T200 dynamics to below 10 mN.
  EXPECT_LT(loop.sim.thrusts().cwiseAbs().maxCoeff(), 1e-2);
}

}  // namespace
}  // namespace auv::sim
