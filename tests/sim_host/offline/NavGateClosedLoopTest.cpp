// NavGateClosedLoopTest.cpp — the navigation plausibility gate (app::NavPlausibility, docs/architecture.md
// §7) in the closed loop: the real ControllerNode against the simulator through the offline runner's tick
// (offlineTick), with the bounds the vehicle images ship (config/firmware/npsauv_vehicle.toml,
// bluerov2_heavy.toml) and glitches the simulator injects into the NavState it sends (Scenario
// [[nav_glitch]], SimNode::applyGlitches):
//  - the shipped scenarios, clean and noisy, produce no gate reject, and their largest per-sample changes
//    (printed; the figures in the firmware files' comments) stay inside the bounds with margin;
//  - each glitch kind (jump, freeze, velocity) is rejected and counted, the law never flies on a glitched
//    sample, and tracking after the glitch is as good as in the clean run;
//  - a glitch that persists faults as stale navigation within nav_timeout + 1 tick of the last accepted
//    sample, and the next sample re-seeds the gate (a genuine reset: the operator re-arms);
//  - a yaw hold at ψ ≈ π, where the navigation's yaw wraps between +π and −π on every other sample, gives no
//    reject.
// AUV_NAV_GATE_MEASURE_S (environment) sets the length of the noise runs [s] (default 60; the figures in the
// firmware files were measured over the scenarios' full 3600 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <span>
#include <string>

#include "app/ControllerNode.hpp"
#include "app/EscStack.hpp"
#include "core/Kinematics.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/offline/SimNode.hpp"
#include "tests/sim_host/offline/CsvTestSupport.hpp"

namespace auv::sim {
namespace {

const std::string kConfig = AUV_CONFIG_DIR;
using testing::loadOrDie;

std::unique_ptr<PlantModel> plantOf(const Scenario& sc) {
  return sc.vehicle == VehicleKind::kNpsAuv ? makeNpsAuvPlant(sc.variant) : makeBlueRov2HeavyPlant();
}

/// The offline runner's set-up (OfflineRun.cpp) with the pieces kept, so a test can look at every tick.
struct Loop {
  explicit Loop(const Scenario& sc) : plant(plantOf(sc)), sim(sc, *plant, sim_port) {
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
  /// Position error of the true plant against the law's reference this tick [m] (0 when the law did not
  /// step).
  [[nodiscard]] double positionError(const app::NodeTelemetry& tel) const {
    return tel.stepped ? (tel.output.reference.eta_d.head<3>() - sim.eta().head<3>()).norm() : 0.0;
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

std::uint64_t ticksOf(const Scenario& sc) {
  return static_cast<std::uint64_t>(std::llround(sc.duration_s / sc.dt()));
}

double measureSeconds() {
  const char* env = std::getenv("AUV_NAV_GATE_MEASURE_S");
  return env != nullptr ? std::strtod(env, nullptr) : 60.0;
}

/// The shipped scenario with the shipped gate, for `seconds`: no reject; prints the gate's largest
/// per-sample figures and checks them against the bounds with a margin of 2.
void expectNoRejects(const std::string& file, double seconds) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/" + file);
  ASSERT_TRUE(sc.firmware.nav_gate.enabled()) << file << ": the shipped image states its gate";
  sc.duration_s = std::min(sc.duration_s, seconds);
  const auto owned = std::make_unique<Loop>(sc);
  Loop& loop = *owned;
  const std::uint64_t ticks = ticksOf(sc);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const OfflineTick t = loop.tick(k);
    ASSERT_TRUE(t.answered) << file << " tick " << k;
  }
  const app::NavPlausibility& gate = loop.node->navGate();
  const app::NavGateWorst& w = gate.worst();
  const app::NavGateConfig& b = gate.config();
  std::printf(
      "%s over %.0f s: largest per-sample position step %.6g m, attitude step %.6g rad, velocity "
      "step %.6g m/s, position residual %.6g m, longest identical run %u samples\n",
      file.c_str(), sc.duration_s, w.position_step_m, w.attitude_step_rad, w.velocity_step_m_s,
      w.position_residual_m, w.identical_run);
  EXPECT_EQ(gate.counters().rejected(), 0U) << file;
  EXPECT_EQ(gate.counters().seeded, 1U) << file << ": seeded once, at the first sample";
  EXPECT_EQ(loop.node->supervisor().counters().faults, 0U) << file;
  EXPECT_EQ(loop.node->last().state, app::SupervisorState::kArmed) << file;
  EXPECT_LT(2.0 * w.position_step_m, b.max_position_step_m) << file;
  EXPECT_LT(2.0 * w.attitude_step_rad, b.max_attitude_step_rad) << file;
  EXPECT_LT(2.0 * w.velocity_step_m_s, b.max_velocity_step_m_s) << file;
  EXPECT_LT(2.0 * w.position_residual_m, b.max_position_residual_m) << file;
  EXPECT_LT(2U * w.identical_run, b.frozen_samples) << file;
}

TEST(NavGateClosedLoop, NoiseScenariosGiveNoRejects) {
  expectNoRejects("npsauv_vehicle_current_noise.toml", measureSeconds());
  expectNoRejects("bluerov2_heavy_current_noise.toml", measureSeconds());
}

TEST(NavGateClosedLoop, CleanScenariosGiveNoRejects) {
  // No noise: before arming the plant rests and its samples may repeat bit for bit — the frozen detector
  // must not call the shipped scenarios' boot frozen.
  expectNoRejects("npsauv_vehicle_lag.toml", 30.0);
  expectNoRejects("bluerov2_heavy_square.toml", 30.0);
}

/// One run of bluerov2_heavy_current_noise (shipped gate) with at most one glitch: what the gate and the
/// law did, and the tracking error of the true plant after the glitch.
struct GlitchRun {
  app::NavGateCounters gate{};
  std::uint64_t glitched_ticks = 0U;   //!< samples the simulator altered
  std::uint64_t flown_on_glitch = 0U;  //!< law steps whose measurement was an altered sample
  std::uint32_t faults = 0U;           //!< supervisor fault entries
  double max_error_after_m = 0.0;      //!< max ‖ηd − η‖ (x, y, z) from 1 s after the glitch [m]
  app::SupervisorState final_state = app::SupervisorState::kBoot;
};

constexpr double kGlitchAt_s = 8.0;    // [s] well after arming and the first reference steps
constexpr double kRunLength_s = 16.0;  // [s]

GlitchRun runGlitch(const NavGlitch* glitch) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_current_noise.toml");
  sc.duration_s = kRunLength_s;
  if (glitch != nullptr) {
    sc.nav_glitches.push_back(*glitch);
  }
  const auto owned = std::make_unique<Loop>(sc);
  Loop& loop = *owned;
  GlitchRun r;
  const double after_s = kGlitchAt_s + (glitch != nullptr ? glitch->duration_s : 0.0) + 1.0;
  const std::uint64_t ticks = ticksOf(sc);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const std::uint64_t glitched_before = loop.sim.stats().nav_glitched;
    const OfflineTick t = loop.tick(k);
    const app::NodeTelemetry& tel = t.node;
    const bool glitched = loop.sim.stats().nav_glitched > glitched_before;
    if (glitched && tel.stepped) {
      // The law's measurement is the held sample or the glitched one: the glitched one would be off the
      // true plant by the glitch (1 m in x, 1.5 m/s in u), a held one by a few millimetres.
      const bool jump_flown = std::fabs(tel.measurement.eta(0) - loop.sim.eta()(0)) > 0.5;
      const bool velocity_flown = std::fabs(tel.measurement.nu(0) - loop.sim.nu()(0)) > 0.25;
      r.flown_on_glitch += (jump_flown || velocity_flown) ? 1U : 0U;
    }
    if (static_cast<double>(k) * sc.dt() >= after_s) {
      r.max_error_after_m = std::max(r.max_error_after_m, loop.positionError(tel));
    }
  }
  r.gate = loop.node->navGate().counters();
  r.glitched_ticks = loop.sim.stats().nav_glitched;
  r.faults = loop.node->supervisor().counters().faults;
  r.final_state = loop.node->last().state;
  return r;
}

/// The clean run's figures, computed once.
const GlitchRun& cleanRun() {
  static const GlitchRun r = runGlitch(nullptr);
  return r;
}

void expectRejectedAndTracking(const GlitchRun& r, const char* what) {
  const GlitchRun& clean = cleanRun();
  EXPECT_EQ(clean.gate.rejected(), 0U);
  EXPECT_EQ(r.faults, 0U) << what << ": a short glitch is not a fault";
  EXPECT_EQ(r.final_state, app::SupervisorState::kArmed) << what;
  EXPECT_EQ(r.flown_on_glitch, 0U) << what << ": the law flew on a glitched sample";
  EXPECT_EQ(r.gate.seeded, 1U) << what << ": no re-seed (the glitch is shorter than nav_timeout)";
  // Tracking after the glitch as in the clean run: the same bound with 20 % and 2 mm of slack.
  std::printf(
      "%s: %u rejected of %llu glitched samples; max position error from 1 s after: %.4g m (clean "
      "%.4g m)\n",
      what, r.gate.rejected(), static_cast<unsigned long long>(r.glitched_ticks), r.max_error_after_m,
      clean.max_error_after_m);
  EXPECT_LE(r.max_error_after_m, 1.2 * clean.max_error_after_m + 0.002) << what;
}

TEST(NavGateClosedLoop, AShortPositionJumpIsRejectedCountedAndTrackingGoesOn) {
  const NavGlitch g{NavGlitchKind::kJump, kGlitchAt_s, 0.010, 1.0};  // a 1 m reset for 10 samples
  const GlitchRun r = runGlitch(&g);
  EXPECT_EQ(r.glitched_ticks, 10U);
  EXPECT_EQ(r.gate.position_jump, 10U) << "every glitched sample, and nothing else";
  EXPECT_EQ(r.gate.rejected(), 10U);
  expectRejectedAndTracking(r, "jump");
}

TEST(NavGateClosedLoop, AShortVelocityGlitchIsRejectedCountedAndTrackingGoesOn) {
  // u + 1.5 m/s for 10 samples: beyond 10 × the shipped 0.1 m/s per sample
  // (config/firmware/bluerov2_heavy.toml).
  const NavGlitch g{NavGlitchKind::kVelocity, kGlitchAt_s, 0.010, 1.5};
  const GlitchRun r = runGlitch(&g);
  EXPECT_EQ(r.glitched_ticks, 10U);
  EXPECT_EQ(r.gate.velocity_jump, 10U);
  EXPECT_EQ(r.gate.rejected(), 10U);
  expectRejectedAndTracking(r, "velocity");
}

TEST(NavGateClosedLoop, AFrozenSolutionIsRejectedFromTheNthSampleAndTrackingGoesOn) {
  // 0.4 s frozen (lock-step nav_timeout 0.5 s: not stale): the first frozen_samples − 1 repeats pass (a
  // resting vehicle may repeat itself that long), every later one is rejected.
  const NavGlitch g{NavGlitchKind::kFreeze, kGlitchAt_s, 0.400, 0.0};
  const GlitchRun r = runGlitch(&g);
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_current_noise.toml");
  const std::uint32_t n = sc.firmware.nav_gate.frozen_samples;
  ASSERT_GT(n, 1U);
  ASSERT_LT(n, 400U);
  EXPECT_EQ(r.glitched_ticks, 400U);
  // The window's first sample is live; samples 2 … 400 repeat it: the n-th of the run and later are rejected.
  EXPECT_EQ(r.gate.frozen, 400U - n + 1U);
  EXPECT_EQ(r.gate.rejected(), r.gate.frozen);
  expectRejectedAndTracking(r, "freeze");
}

/// A glitch that persists, on the shipped scenario with the free-running nav_timeout (20 ms) in lock-step:
/// the node faults as stale within nav_timeout + 1 tick of the last accepted sample with zero thrust from
/// then on; the first sample after the stale window re-seeds the gate (jump, velocity: at the glitched
/// value — a genuine reset is taken over this way — freeze: only once the source is live again).
void expectPersistentGlitchFaultsStale(const NavGlitch& g, const char* what) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_current_noise.toml");
  sc.duration_s = 10.0;
  sc.firmware.lock_step_nav_timeout_s = 0.02;
  sc.nav_glitches.push_back(g);
  const auto owned = std::make_unique<Loop>(sc);
  Loop& loop = *owned;
  const std::uint64_t timeout_ticks = 20U;
  std::uint64_t last_accepted = 0U;
  std::uint64_t fault_at = OfflineRunResult::kNever;
  const std::uint64_t ticks = ticksOf(sc);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const std::uint32_t rejected_before = loop.node->navGate().counters().rejected();
    const OfflineTick t = loop.tick(k);
    const app::NodeTelemetry& tel = t.node;
    const bool rejected = loop.node->navGate().counters().rejected() > rejected_before;
    if (fault_at == OfflineRunResult::kNever && !rejected) {
      last_accepted = k;
    }
    if (fault_at == OfflineRunResult::kNever && tel.state == app::SupervisorState::kFault) {
      fault_at = k;
    }
    if (fault_at != OfflineRunResult::kNever) {
      ASSERT_EQ(tel.state, app::SupervisorState::kFault) << what << " " << k;
      ASSERT_FALSE(tel.stepped) << what << " " << k;
      ASSERT_TRUE(tel.command.isZero(0.0)) << what << " " << k;
    }
  }
  const app::NavGateCounters& c = loop.node->navGate().counters();
  std::printf(
      "%s: seeded %u accepted %u position %u attitude %u velocity %u inconsistent %u frozen %u; "
      "glitched %llu\n",
      what, c.seeded, c.accepted, c.position_jump, c.attitude_jump, c.velocity_jump, c.inconsistent, c.frozen,
      static_cast<unsigned long long>(loop.sim.stats().nav_glitched));
  ASSERT_NE(fault_at, OfflineRunResult::kNever) << what << ": a persistent glitch must fault";
  EXPECT_GE(static_cast<double>(fault_at) * sc.dt(), g.start_s) << what;
  EXPECT_LE(fault_at, last_accepted + timeout_ticks + 1U) << what;
  EXPECT_EQ(loop.node->supervisor().decision().fault_reasons, app::kReasonNavStale) << what;
  EXPECT_EQ(loop.node->supervisor().counters().faults, 1U) << what;
  EXPECT_GE(loop.node->navGate().counters().rejected(), timeout_ticks) << what;
  EXPECT_EQ(loop.node->navGate().counters().seeded, 2U) << what << ": re-seeded once after the stale window";
}

TEST(NavGateClosedLoop, APersistentJumpFaultsAsStaleWithinNavTimeout) {
  expectPersistentGlitchFaultsStale(NavGlitch{NavGlitchKind::kJump, 5.0, 5.0, 1.0}, "jump");
}

TEST(NavGateClosedLoop, APersistentVelocityGlitchFaultsAsStaleWithinNavTimeout) {
  // 3 m/s: beyond the 21 × 0.1 m/s the bound reaches within the 20 ms window (a smaller persistent velocity
  // error is taken over, config/firmware/bluerov2_heavy.toml).
  expectPersistentGlitchFaultsStale(NavGlitch{NavGlitchKind::kVelocity, 5.0, 5.0, 3.0}, "velocity");
}

TEST(NavGateClosedLoop, APersistentFreezeFaultsAsStaleWithinNavTimeout) {
  // Frozen until the end of the run: no re-seed while frozen, then one when it is live again — so the
  // freeze ends 1 s before the run does.
  expectPersistentGlitchFaultsStale(NavGlitch{NavGlitchKind::kFreeze, 5.0, 4.0, 0.0}, "freeze");
}

TEST(NavGateClosedLoop, AGenuineResetFaultsReseedsAndTheOperatorReArmsAtTheNewPosition) {
  // A 3 m reset that persists (a GNSS fix after a dive): rejected, stale, fault; the gate re-seeds at the
  // new position, and Disarm → Arm flies on from there (the law is reset at the new pose).
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_current_noise.toml");
  sc.duration_s = 12.0;
  sc.firmware.lock_step_nav_timeout_s = 0.02;
  sc.operator_enabled = false;  // this test is the operator
  sc.nav_glitches.push_back(NavGlitch{NavGlitchKind::kJump, 5.0, 7.0, 3.0});
  const auto owned = std::make_unique<Loop>(sc);
  Loop& loop = *owned;
  hal::InProcessPort op_port;
  ASSERT_TRUE(loop.bus.attach(op_port));
  // The console listens to nothing (an unused identifier): a port that never drains would fill its ring
  // and block every send on the bus (delivery is all-or-nothing, InProcessBus.hpp).
  const hal::CanIdFilter nothing{0x7FFU, hal::kStandardIdMask, false};
  ASSERT_TRUE(op_port.configure(std::span<const hal::CanIdFilter>(&nothing, 1U)));
  protocol::AliveCounter counter;
  const auto send = [&](protocol::OperatorCommand c) {
    protocol::EStopArmMsg msg;
    msg.command = c;
    hal::CanFrame frame{};
    ASSERT_EQ(protocol::EStopArmCodec::encode(msg, counter.next(), frame), protocol::EncodeStatus::kOk);
    hal::TxCounters tx{};
    ASSERT_EQ(hal::sendCounted(op_port, frame, tx), hal::IoResult::kOk);
  };
  std::uint64_t fault_at = OfflineRunResult::kNever;
  std::uint64_t rearmed_at = OfflineRunResult::kNever;
  std::uint64_t steps_after = 0U;
  const std::uint64_t ticks = ticksOf(sc);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (k == 0U) {
      send(protocol::OperatorCommand::kDisarm);
    } else if (k == 50U) {
      send(protocol::OperatorCommand::kArm);
    } else if (fault_at != OfflineRunResult::kNever && k == fault_at + 100U) {
      send(protocol::OperatorCommand::kDisarm);
    } else if (fault_at != OfflineRunResult::kNever && k == fault_at + 200U) {
      send(protocol::OperatorCommand::kArm);
    }
    const OfflineTick t = loop.tick(k);
    const app::NodeTelemetry& tel = t.node;
    if (fault_at == OfflineRunResult::kNever && tel.state == app::SupervisorState::kFault) {
      fault_at = k;
    }
    if (fault_at != OfflineRunResult::kNever && rearmed_at == OfflineRunResult::kNever &&
        tel.state == app::SupervisorState::kArmed) {
      rearmed_at = k;
    }
    if (rearmed_at != OfflineRunResult::kNever && tel.stepped) {
      ++steps_after;
      // The law flies on the reset navigation (x is 3 m off the plant), accepted sample by sample.
      ASSERT_NEAR(tel.measurement.eta(0) - loop.sim.eta()(0), 3.0, 0.1) << k;
    }
  }
  ASSERT_NE(fault_at, OfflineRunResult::kNever);
  EXPECT_LE(fault_at, 5000U + 21U);
  ASSERT_NE(rearmed_at, OfflineRunResult::kNever) << "Disarm → Arm after the re-seed must arm";
  EXPECT_EQ(rearmed_at, fault_at + 200U);
  EXPECT_GT(steps_after, 1000U);
  EXPECT_EQ(loop.node->navGate().counters().seeded, 2U);
  EXPECT_EQ(loop.node->supervisor().counters().arms, 2U);
  EXPECT_EQ(loop.node->supervisor().counters().faults, 1U) << "no second fault after the re-arm";
  EXPECT_EQ(loop.node->last().state, app::SupervisorState::kArmed);
}

/// bluerov2_heavy_current_noise started at ψ = π with the yaw reference centred on π and the given square
/// amplitude: returns how often the navigation's yaw crossed ±π; no sample may be rejected.
std::uint64_t yawRunAtPi(double yaw_amplitude_rad, const char* what) {
  Scenario sc = loadOrDie(kConfig + "/scenarios/bluerov2_heavy_current_noise.toml");
  sc.duration_s = 30.0;
  sc.initial_eta(5) = std::numbers::pi;
  sc.firmware.initial_eta(5) = std::numbers::pi;
  sc.core.reference.square.offset(5) = std::numbers::pi;
  sc.core.reference.square.amplitude(5) = yaw_amplitude_rad;
  const auto owned = std::make_unique<Loop>(sc);
  Loop& loop = *owned;
  std::uint64_t crossings = 0U;
  double previous_yaw = std::numbers::pi;
  const std::uint64_t ticks = ticksOf(sc);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const OfflineTick t = loop.tick(k);
    EXPECT_TRUE(t.answered) << what << " " << k;
    const double yaw = t.node.measurement.eta(5);
    if (std::fabs(yaw - previous_yaw) > std::numbers::pi) {
      ++crossings;  // a sign change across ±π (not across 0)
    }
    previous_yaw = yaw;
  }
  const app::NavPlausibility& gate = loop.node->navGate();
  std::printf("%s: %llu crossings of +-pi, largest per-sample attitude step %.4g rad\n", what,
              static_cast<unsigned long long>(crossings), gate.worst().attitude_step_rad);
  EXPECT_EQ(gate.counters().rejected(), 0U) << what;
  EXPECT_EQ(loop.node->supervisor().counters().faults, 0U) << what;
  EXPECT_EQ(loop.node->last().state, app::SupervisorState::kArmed) << what;
  EXPECT_LT(gate.worst().attitude_step_rad, 0.01) << what;
  return crossings;
}

TEST(NavGateClosedLoop, YawThroughPlusMinusPiGivesNoRejects) {
  // A hold at ψ = π: the law holds the measured yaw at π, and its noise (σ 8.7e-5 rad per sample) sends
  // +3.14159… and −3.14159… in turn (the wire wraps yaw to (−π, π]). (When the first sample reads −π + ε,
  // the reference filter, which starts at the measured pose, is not wrap-aware and turns the vehicle once
  // round to +π first, at up to 1.3e-3 rad per sample: a turn through ±π as well.)
  EXPECT_GT(yawRunAtPi(0.0, "yaw hold at pi"), 100U) << "the hold must actually cross ±π";
  // Turning: the square reference steps yaw by ±15° about π, so the vehicle turns through ±π.
  EXPECT_GE(yawRunAtPi(0.2617993877991494, "yaw steps about pi"), 2U) << "the turns must cross ±π";
}

}  // namespace
}  // namespace auv::sim
