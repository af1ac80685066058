// ControllerNode.hpp — the controller side of one loop iteration on the bus (docs/architecture.md §4), the
// same code in auv_fw (SocketCAN), the offline runner (in-process bus) and the tests. Data flows one way:
//   drain port → validate/decode (NavState, EStopArm, EscFeedback) → Supervisor::update → law step (armed
//   only) → gate → encode ThrusterCmd → send → every status_every-th iteration ControllerStatus → send.
// OS-free: the port, the time and the law are passed in; no heap, no exceptions, bounded loops.
//
// Timing modes (ControllerNodeConfig::lock_step):
//   lock-step     the law steps once per NEW navigation sample (its tick differs from the last one answered)
//                 and the law's tick is the sample's tick, so a run is reproducible bit for bit whatever the
//                 wall-clock timing. Every new sample is answered by exactly one ThrusterCmd carrying its
//                 NavTick (Engaged when armed, else Standby zeros): the simulator waits for that answer.
//                 An iteration without a new sample sends nothing while armed, Standby zeros otherwise
//                 (after the first answer only, so a Standby can never be mistaken for the answer to sample
//                 0).
//   free-running  the caller runs one iteration per 1 kHz period; the law steps every iteration with the
//                 newest fresh sample (zero-order hold of the navigation), the law's tick is the iteration
//                 count, and a ThrusterCmd goes out every iteration.
// Arming: on the transition into armed the law is reset at the measured pose (ControlLaw::reset): the
// reference starts where the vehicle is and the NN weights start from their configured initial values, so
// every armed period starts bumpless and the same way (a re-arm after a fault does not inherit weights that
// were adapting while the fault developed).
// Navigation plausibility gate (NavPlausibility.hpp, ControllerNodeConfig::nav_gate): with a rule set, every
// NavState sample the channel accepted is judged against the last sample the gate accepted. A rejected
// sample is treated as an invalid one (SupervisorInput::nav_invalid: NavInvalid in ControllerStatus, arming
// refused, never a fault by itself), counted in navGate().counters(), and not used: the node's navigation
// sample and its age stay those of the last accepted sample, so the law flies on it and a glitch that
// persists goes stale and faults after nav_timeout (docs/architecture.md §7). In lock-step a rejected
// sample is not answered, like an out-of-range one. With no rule set the gate is not consulted at all.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "app/ActuatorOutput.hpp"
#include "app/ControlLaw.hpp"
#include "app/EscHealth.hpp"
#include "app/NavPlausibility.hpp"
#include "app/Supervisor.hpp"
#include "hal/CanPort.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/ControllerStatusCodec.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/RxDispatcher.hpp"
#include "protocol/ThrusterCmdCodec.hpp"

namespace auv::app {

struct ControllerNodeConfig {
  SupervisorConfig supervisor{};  //!< supervisor.nav_timeout_ns is also the NavState channel's stale timeout
  bool lock_step = true;          //!< see the file comment
  std::uint32_t status_every = 10U;  //!< ControllerStatus every N iterations (10 → 100 Hz at 1 kHz); ≥ 1
  std::uint64_t esc_timeout_ns = 50'000'000U;  //!< EscFeedback older than this is stale [ns] (README: 50 ms)
  std::uint64_t period_ns = 1'000'000U;  //!< loop period [ns]: lock-step supervision time = NavTick · period
  /// The navigation plausibility gate's bounds (default: off). Its stale window is supervisor.nav_timeout_ns
  /// and its sample period period_ns.
  NavGateConfig nav_gate{};
};

/// Loop timing the caller measured (auv_fw's loop; zeros offline). Reported in ControllerStatus.
struct LoopTiming {
  std::uint32_t overruns = 0U;       //!< periods skipped since start
  std::uint32_t worst_step_us = 0U;  //!< longest read→step→write so far [µs]
  /// Monotonic time the previous iteration completed [ns] (SupervisorInput::kNoStepYet before the first).
  std::uint64_t last_iteration_done_ns = SupervisorInput::kNoStepYet;
};

/// One iteration's record for telemetry (a POD: copied into the lock-free ring by auv_fw).
struct NodeTelemetry {
  std::uint64_t iteration = 0U;  //!< tick() calls so far, this one included
  std::uint64_t now_ns = 0U;     //!< time passed to tick() [ns]
  std::uint32_t nav_tick = 0U;   //!< NavState.Tick used (or answered) this iteration
  bool nav_new = false;          //!< a new valid navigation sample arrived this iteration
  bool answered = false;         //!< a ThrusterCmd answering nav_tick was sent (lock-step handshake)
  bool stepped = false;          //!< the law ran this iteration; `output` is this iteration's
  SupervisorState state = SupervisorState::kBoot;
  protocol::ThrusterReadiness readiness = protocol::ThrusterReadiness::kStandby;
  std::uint32_t status_flags = 0U;  //!< ControllerStatus.FaultFlags: core faults | supervisor reasons
  core::Measurement measurement{};  //!< the navigation sample used (η̃, ν̃)
  core::CoreOutput output{};        //!< the law's output when stepped (zero-initialised otherwise)
  core::ThrusterVector command = core::ThrusterVector::Zero();  //!< what was sent (after gating) [-1, 1]
};

struct ControllerNodeStats {
  std::uint64_t iterations = 0U;         //!< tick() calls
  std::uint64_t steps = 0U;              //!< law steps taken
  std::uint64_t answers = 0U;            //!< new navigation samples answered with a ThrusterCmd
  std::uint64_t resets = 0U;             //!< law resets (one per arming)
  std::uint32_t status_sent = 0U;        //!< ControllerStatus frames handed to the port
  hal::TxCounters tx{};                  //!< sends that were dropped (queue full) or refused (link down)
  std::uint32_t rx_drain_limit = 0U;     //!< iterations that stopped reading at kMaxFramesPerTick
  std::uint32_t esc_fault_changes = 0U;  //!< EscFeedback fault-mask changes handed to the law
};

class ControllerNode {
 public:
  /// Receive routes: NavState, EStopArm, EscFeedback and, with an EscHealth, its frames (the filter list
  /// auv_fw installs).
  static constexpr std::size_t kRxRoutes = 4U;
  using Dispatcher = protocol::RxDispatcher<kRxRoutes>;

  /// Neither reference may dangle. An invalid supervisor config leaves the node in a permanent fault.
  /// Commands go out as ThrusterCmd frames (ThrusterCmdOutput).
  ControllerNode(hal::CanPort& port, ControlLaw& law, const ControllerNodeConfig& config);
  /// As above with another actuator output (another ESC protocol); `output` must outlive the node.
  ControllerNode(hal::CanPort& port, ControlLaw& law, ActuatorOutput& output,
                 const ControllerNodeConfig& config);
  /// As above with an ESC health source (the ESC protocol's own status frames, e.g. DroneCAN esc.Status);
  /// null: none. `health` must outlive the node.
  ControllerNode(hal::CanPort& port, ControlLaw& law, ActuatorOutput& output,
                 const ControllerNodeConfig& config, EscHealth* health);

  /// One loop iteration at monotonic time now_ns (see the file comment). O(frames + kMaxThrusters).
  const NodeTelemetry& tick(std::uint64_t now_ns, const LoopTiming& timing);

  /// Send Standby zeros once (the loop's last act when it stops). O(1).
  void sendStandby() {
    sendCommand(core::ThrusterVector::Zero(), last_answered_tick_, protocol::ThrusterReadiness::kStandby,
                config_.lock_step ? last_answered_tick_ : stats_.iterations);
  }

  [[nodiscard]] const NodeTelemetry& last() const { return telemetry_; }
  [[nodiscard]] const Supervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] const protocol::RxCounters& navCounters() const { return nav_rx_.counters(); }
  [[nodiscard]] const protocol::RxCounters& operatorCounters() const { return op_rx_.counters(); }
  [[nodiscard]] const protocol::RxCounters& escCounters() const { return esc_rx_.counters(); }
  /// The navigation plausibility gate (its counters: samples rejected by which rule).
  [[nodiscard]] const NavPlausibility& navGate() const { return nav_gate_; }
  /// Every receive counter summed, frames for nobody included (the ControllerStatus receive summary).
  [[nodiscard]] protocol::RxCounters rxTotal() const { return rx_.total(); }
  /// Frames that are none of ours (unknown 11-bit IDs, every extended frame).
  [[nodiscard]] std::uint32_t rxUnknownIds() const { return rx_.unknownIds(); }
  /// The identifiers this node receives, as exact-match acceptance filters (install them in the kernel).
  [[nodiscard]] std::span<const hal::CanIdFilter> rxFilters() const { return rx_.filters(); }
  [[nodiscard]] const ControllerNodeStats& stats() const { return stats_; }
  /// The newest EscFeedback (zero until one arrived); its fault mask is acted on (see ControllerNode.cpp).
  [[nodiscard]] const protocol::EscFeedbackMsg& escFeedback() const { return esc_; }
  /// Thrusters currently out of the allocation because their ESC reported a fault (EscFeedback) or the
  /// EscHealth source counts them as failed (bit i = slot i).
  [[nodiscard]] std::uint8_t faultedThrusters() const { return faulted_mask_; }

  static constexpr int kMaxFramesPerTick = 64;  //!< bound of the receive loop per iteration

 private:
  void drain(std::uint64_t now_ns);
  void onNav(protocol::RxResult r, std::uint64_t now_ns);
  void onOperator(protocol::RxResult r, std::uint64_t now_ns);
  void onEscFeedback(protocol::RxResult r, std::uint64_t now_ns);
  void onEscHealthFrame(const hal::CanFrame& frame, std::uint64_t now_ns);
  void applyFaultMask();
  void sendCommand(const core::ThrusterVector& command, std::uint32_t nav_tick, protocol::ThrusterReadiness r,
                   std::uint64_t period);
  void sendStatus(const LoopTiming& timing);

  hal::CanPort* port_;
  ControlLaw* law_;
  ThrusterCmdOutput default_output_{};
  ActuatorOutput* output_;
  EscHealth* health_;
  ControllerNodeConfig config_;
  Supervisor supervisor_;
  protocol::RxChannel<protocol::NavStateCodec> nav_rx_;
  NavPlausibility nav_gate_;
  bool have_held_ = false;            //!< held_nav_ holds a sample the gate passed (gate on only)
  protocol::NavStateMsg held_nav_{};  //!< the last sample the gate passed: the node's navigation (gate on)
  std::uint64_t held_ns_ = 0U;        //!< its receive time [ns]
  protocol::RxChannel<protocol::EStopArmCodec> op_rx_;
  protocol::RxChannel<protocol::EscFeedbackCodec> esc_rx_;
  Dispatcher rx_{};
  protocol::AliveCounter status_counter_{};
  protocol::EscFeedbackMsg esc_{};
  std::uint8_t feedback_mask_ = 0U;  //!< the newest valid EscFeedback's fault mask
  std::uint8_t health_mask_ = 0U;    //!< the EscHealth source's failed slots
  std::uint8_t faulted_mask_ = 0U;   //!< what the law was last given: feedback_mask_ | health_mask_

  // Per-iteration receive results (drain → supervisor).
  bool nav_new_ = false;
  bool nav_invalid_ = false;
  bool op_new_ = false;
  protocol::OperatorCommand op_command_ = protocol::OperatorCommand::kDisarm;

  bool have_answered_ = false;
  std::uint32_t last_answered_tick_ = 0U;
  core::ThrusterVector last_answer_ = core::ThrusterVector::Zero();  //!< for a repeated sample
  protocol::ThrusterReadiness last_answer_readiness_ = protocol::ThrusterReadiness::kStandby;
  bool reset_pending_ = false;  //!< armed: reset the law at the next step's measurement
  std::uint64_t law_tick_ = 0U;
  std::uint32_t last_step_faults_ = core::kFaultNone;
  bool last_step_finite_ = true;
  NodeTelemetry telemetry_{};
  ControllerNodeStats stats_{};
};

}  // namespace auv::app
