// SimNode.hpp — the plant side of one tick on the bus: (operator console) → publish the (noisy) navigation
// state as NavState, take ThrusterCmd frames, drive the thruster/ESC models, integrate the vehicle by RK4
// over the control period, and report the thrusts as EscFeedback every kEscFeedbackEvery ticks. The same
// class serves the offline runner (in-process bus) and auv_sim (SocketCAN), so both run the same plant code.
//
// Per tick k the caller runs: publish(k) → [controller] → receive(k) (lock-step) or receiveLatest(k)
// (real time) → advance(k). publish(k) sends, in this order: the operator's EStopArm frame of tick k (Disarm
// at 0, Arm at the scenario's arm tick), EscFeedback when k % kEscFeedbackEvery == 0, then NavState k —
// NavState last, so whatever the controller needs for tick k is on the bus when the sample arrives.
//
// Lock-step answer rule (receive): only a ThrusterCmd whose NavTick == k is applied, and only the first one
// for k; commands for other ticks (late answers to a resent sample, Standby frames a disarmed controller
// sends between samples) are drained, validated and ignored. Real time (receiveLatest): the newest fresh
// command is applied, whatever its NavTick. In both, Standby means zero thrust; the ESC models' own
// command timeout (scenario command_timeout_s) zeroes thrust when commands stop.
// Simulated time is tick·dt in both modes (also for the receive channel's stale check).
//
// DroneCAN ESCs (the firmware file's [can] esc_protocol = "dronecan", docs/dronecan.md §9.4): the
// simulator then plays one DroneCAN ESC per thruster slot i, with node ID esc_node_id_base + esc_index[i].
// The ESC models take their setpoints only from uavcan.equipment.esc.RawCommand (element esc_index[i],
// times direction[i], /8191); each ESC publishes uavcan.equipment.esc.Status at status_rate_hz, staggered
// over the report period, before NavState (error_count rising every report while the scenario's
// [esc_fault] holds that thruster dead); no EscFeedback frame is sent. In lock-step the ThrusterCmd frame
// the controller adds (DroneCanOutput's pacing frame) is only the answer marker: the RawCommand received
// before it, if any, is applied when it arrives, its own command values are ignored. In real time the
// newest RawCommand is applied.
//
// Navigation glitches (the scenario's [[nav_glitch]] entries, Scenario.hpp): publish() alters the sample it
// SENDS — after the sensor noise, before the encoder — while the plant, lastMeasurement() and the plant CSV
// stay true: "jump" adds its magnitude to x, "velocity" to u, "freeze" sends the window's first sample again
// with the tick running. Entries may overlap; they apply in file order. Counted in
// SimNodeStats::nav_glitched.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "app/EscProtocolConfig.hpp"
#include "core/Types.hpp"
#include "hal/CanPort.hpp"
#include "protocol/AliveCounter.hpp"
#include "protocol/NavStateMsg.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/RxDispatcher.hpp"
#include "protocol/ThrusterCmdCodec.hpp"
#include "protocol/dronecan/DroneCan.hpp"
#include "sim_host/env/OceanCurrent.hpp"
#include "sim_host/env/SensorNoise.hpp"
#include "sim_host/offline/OperatorConsole.hpp"
#include "sim_host/offline/PlantEnvelope.hpp"
#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/thruster/ThrusterBank.hpp"

namespace auv::sim {

struct SimNodeStats {
  std::uint64_t commands_applied = 0U;  //!< ThrusterCmd frames (Engaged) that reached the ESC models
  std::uint64_t standby_commands = 0U;  //!< ThrusterCmd frames with Readiness = Standby applied (zero thrust)
  std::uint64_t ignored_commands = 0U;  //!< valid ThrusterCmd frames not applied (other tick, or a duplicate)
  std::uint64_t nav_sent = 0U;          //!< NavState frames handed to the port (resends included)
  std::uint64_t nav_resends = 0U;       //!< republish() calls that sent a frame
  /// Ticks whose NavState carried the out-of-range marker because a value of the sample lay beyond the
  /// DBC range (see publish(): the controller rejects the frame instead of flying on a clamped value).
  std::uint64_t nav_out_of_range = 0U;
  std::uint64_t nav_glitched = 0U;       //!< ticks whose NavState a [[nav_glitch]] entry altered
  std::uint64_t esc_feedback_sent = 0U;  //!< EscFeedback frames handed to the port
  std::uint64_t status_frames = 0U;    //!< ControllerStatus frames seen (not decoded: the plant ignores them)
  hal::TxCounters tx{};                //!< sends that were dropped (queue full) or refused (port down)
  std::uint32_t rx_unknown_id = 0U;    //!< frames that are neither ThrusterCmd nor ControllerStatus
  std::uint64_t raw_commands = 0U;     //!< DroneCAN RawCommand transfers received complete and valid
  std::uint64_t raw_applied = 0U;      //!< ... of which applied to the ESC models
  std::uint64_t esc_status_sent = 0U;  //!< DroneCAN esc.Status transfers handed to the port
};

class SimNode {
 public:
  /// Every 10th tick an EscFeedback frame (100 Hz at 1 kHz; config/can/README.md frame schedule).
  static constexpr std::uint64_t kEscFeedbackEvery = 10U;
  static constexpr int kMaxFramesPerReceive = 64;  //!< bound of one receive call's drain loop
  /// Receive routes: ThrusterCmd (validated), ControllerStatus (observed only) and, with DroneCAN ESCs,
  /// RawCommand (a frame route).
  static constexpr std::size_t kRxRoutes = 3U;

  /// The plant model and the port must outlive the node. The scenario is read here only. `plant` is the
  /// nominal model (the one the computed-torque law is given); when the scenario's [mismatch] is not the
  /// identity the node builds and integrates its own perturbed plant instead (docs/campaign.md §2), with
  /// the scenario's per-thruster thrust gains in the ESC models.
  SimNode(const Scenario& scenario, const PlantModel& plant, hal::CanPort& port);

  /// Operator frame of tick k (if any), EscFeedback (every kEscFeedbackEvery ticks), then sample the
  /// current and the sensors at tick k and send NavState{η̃, ν̃, k}. O(1).
  /// A sample with a value beyond NavState's DBC range (|u| > 50 m/s, |pitch| > π/2, a position beyond
  /// 100 km, ...) is not clamped: it goes out with that value as the out-of-range marker
  /// (NavStateCodec::Overflow::kMark), so the controller rejects it as out of range (NavInvalid, counted
  /// in nav_out_of_range) and its navigation goes stale instead of tracking a plausible, wrong value; the
  /// tick is counted in SimNodeStats::nav_out_of_range. Why a marker and not silence: the controller then
  /// knows why navigation stopped (reject counter, ControllerStatus), and the alive counter stays in step.
  /// A non-finite sample (a diverged plant) still sends nothing.
  void publish(std::uint64_t tick);
  /// Send the last NavState again, unchanged but with a new alive counter (lock-step answer timeout).
  /// Nothing is sampled again, so a resend does not change the run. False if there is nothing to resend
  /// or the port did not take the frame.
  bool republish();
  /// Lock-step: drain (bounded) and apply the first ThrusterCmd answering tick k. Returns whether tick k
  /// has been answered (by this call or an earlier one). O(frames).
  bool receive(std::uint64_t tick);
  /// Real time: drain (bounded) and apply the newest fresh ThrusterCmd. Returns whether one was applied
  /// in this call. O(frames).
  bool receiveLatest(std::uint64_t tick);
  /// Drain (bounded) without applying anything: ThrusterCmd frames are still validated (so the alive
  /// counter stays in sync) and counted as ignored. Returns the controller frames seen (ThrusterCmd or
  /// ControllerStatus, valid or not): > 0 means a controller is on the bus. O(frames).
  int drainPending(std::uint64_t tick);
  /// Integrate thrusters and vehicle from t_k to t_k + dt (plant_substeps RK4 steps). O(substeps).
  void advance(std::uint64_t tick);

  [[nodiscard]] const core::Vector6& eta() const { return eta_; }
  [[nodiscard]] const core::Vector6& nu() const { return nu_; }
  [[nodiscard]] const core::ThrusterVector& thrusts() const { return bank_.thrusts(); }
  [[nodiscard]] const core::Vector6& appliedWrench() const { return tau_; }  //!< last substep's B·f [N, N m]
  /// The command the ESC models were last given (zeros for Standby) [-1, 1].
  [[nodiscard]] const core::ThrusterVector& lastCommand() const { return command_; }
  [[nodiscard]] const CurrentSample& current() const { return current_; }
  [[nodiscard]] const core::Measurement& lastMeasurement() const { return measurement_; }
  [[nodiscard]] const protocol::RxCounters& commandCounters() const { return cmd_rx_.counters(); }
  /// DroneCAN RawCommand receive counters (zeros unless the ESCs speak DroneCAN).
  [[nodiscard]] const protocol::dronecan::RxCounters& rawCommandCounters() const {
    return raw_rx_.counters();
  }
  [[nodiscard]] bool droneCan() const { return dronecan_; }
  [[nodiscard]] const SimNodeStats& stats() const { return stats_; }
  /// The port the node sends and receives on (SimLoop waits on it and services it).
  [[nodiscard]] hal::CanPort& port() { return *port_; }
  /// The identifiers this node receives, as exact-match acceptance filters (install them in the kernel).
  [[nodiscard]] std::span<const hal::CanIdFilter> rxFilters() const { return rx_.filters(); }
  [[nodiscard]] const OperatorConsole& operatorConsole() const { return operator_; }
  [[nodiscard]] int thrusterCount() const { return thruster_count_; }
  /// Whether (and where) the plant left the scenario's envelope (PlantEnvelope.hpp): the run has diverged
  /// and the caller stops it. Set by advance(); the first violation is kept.
  [[nodiscard]] const Divergence& divergence() const { return divergence_; }
  [[nodiscard]] double dt() const { return dt_s_; }

 private:
  [[nodiscard]] double timeOf(std::uint64_t tick) const { return static_cast<double>(tick) * dt_s_; }
  [[nodiscard]] std::uint64_t nsOf(std::uint64_t tick) const;
  void sendEscFeedback(std::uint64_t tick);
  /// What a drain does with each accepted, fresh ThrusterCmd.
  enum class DrainMode : std::uint8_t {
    kIgnore,  //!< count it as ignored (drainPending)
    kAnswer,  //!< apply the first one answering the drained tick (receive)
    kNewest,  //!< keep the newest; the caller applies it (receiveLatest)
  };
  /// Drain the port (bounded) through the routing table. Returns the controller frames read (ThrusterCmd
  /// or ControllerStatus, valid or not).
  int drain(std::uint64_t tick, DrainMode mode);
  void onCommand(protocol::RxResult r, std::uint64_t now_ns);
  void onStatus(protocol::RxResult r, std::uint64_t now_ns);
  void applyCommand(const protocol::ThrusterCmdMsg& msg, std::uint64_t tick);
  void onRawCommandFrame(const hal::CanFrame& frame, std::uint64_t now_ns);
  void applyRawCommand(const protocol::dronecan::RawCommandMsg& msg, std::uint64_t tick);
  void sendEscStatus(std::uint64_t tick);

  std::unique_ptr<PlantModel> perturbed_;  //!< the plant with the scenario's mismatch (null: nominal)
  const PlantModel* plant_;                //!< the plant integrated: the caller's or perturbed_
  hal::CanPort* port_;
  double dt_s_;
  int substeps_;
  int thruster_count_;
  core::EffectivenessMatrix b_;  //!< true geometry of the vehicle's thrusters
  ThrusterBank bank_{};
  bool current_enabled_;
  OceanCurrent ocean_{};
  SensorNoise noise_{};
  bool noise_enabled_ = false;  //!< any σ or bias non-zero
  OperatorConsole operator_;
  protocol::RxChannel<protocol::ThrusterCmdCodec> cmd_rx_;
  protocol::RxDispatcher<kRxRoutes> rx_{};
  bool dronecan_ = false;  //!< the ESCs speak DroneCAN (see the file comment)
  app::DroneCanConfig dc_{};
  protocol::dronecan::RawCommandReceiver raw_rx_;
  protocol::RxCounters raw_counters_{};  //!< raw_rx_'s counters in the project's terms
  bool have_raw_ = false;                //!< raw_ holds a RawCommand not applied yet
  protocol::dronecan::RawCommandMsg raw_{};
  std::uint64_t status_every_ = 1U;                               //!< ticks between two reports of one ESC
  std::array<std::uint8_t, core::kMaxThrusters> status_tid_{};    //!< per ESC, 5-bit transfer ID
  std::array<std::uint32_t, core::kMaxThrusters> error_count_{};  //!< per ESC
  DrainMode drain_mode_ = DrainMode::kIgnore;                     //!< per-drain state (drain → handlers)
  std::uint64_t drain_tick_ = 0U;
  int from_controller_ = 0;
  bool have_newest_ = false;
  protocol::ThrusterCmdMsg newest_{};
  protocol::AliveCounter nav_counter_{};
  protocol::AliveCounter esc_counter_{};
  int esc_fault_index_ = -1;  //!< scenario [esc_fault]: this thruster is dead from esc_fault_tick_ on
  std::uint64_t esc_fault_tick_ = 0U;
  bool esc_fault_silent_ = false;  //!< DroneCAN: the failed ESC sends no esc.Status
  [[nodiscard]] bool escFaulted(std::uint64_t tick) const {
    return esc_fault_index_ >= 0 && tick >= esc_fault_tick_;
  }

  /// One [[nav_glitch]] entry in ticks: it alters the samples of ticks [start, end).
  struct GlitchWindow {
    NavGlitchKind kind = NavGlitchKind::kJump;
    std::uint64_t start = 0U;
    std::uint64_t end = 0U;
    double magnitude = 0.0;
    bool have_frozen = false;  //!< freeze: frozen_eta/nu hold the window's first sample
    core::Vector6 frozen_eta = core::Vector6::Zero();
    core::Vector6 frozen_nu = core::Vector6::Zero();
  };
  std::array<GlitchWindow, Scenario::kMaxNavGlitches> glitches_{};
  std::size_t glitch_count_ = 0U;
  /// Alter nav_msg_ by the glitch windows that contain `tick`; true if one did. O(kMaxNavGlitches).
  bool applyGlitches(std::uint64_t tick);

  bool have_nav_ = false;            //!< nav_msg_ holds a published sample (for republish)
  protocol::NavStateMsg nav_msg_{};  //!< the last NavState published
  bool answered_ = false;            //!< answered_tick_ has been answered
  std::uint64_t answered_tick_ = 0U;

  core::Vector6 eta_;
  core::Vector6 nu_;
  core::Vector6 tau_ = core::Vector6::Zero();
  core::ThrusterVector command_ = core::ThrusterVector::Zero();
  CurrentSample current_{};
  core::Measurement measurement_{};
  PlantEnvelope envelope_{};
  Divergence divergence_{};
  SimNodeStats stats_{};
};

}  // namespace auv::sim
