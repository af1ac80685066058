// Supervisor.hpp — the firmware's safety state machine (docs/architecture.md §7): boot → disarmed → armed →
// fault. It decides, once per loop tick and before the law step, whether the law may run and whether thruster
// commands may be Engaged; in every other case the commands are zero and Readiness is Standby. Pure and
// OS-free: time, the navigation status, the operator command and the last step's health are passed in; no
// heap, no exceptions, O(1) per tick. The firmware loop (auv_fw, offline runner) owns the call order:
//   read frames → Supervisor::update(input) → law step only if run_law → gateCommand() → write.
//
// Rules (every transition is taken on the tick its condition is observed):
//   boot     → disarmed  after boot_fresh_samples consecutive ticks that delivered a new valid navigation
//                        sample (a stale or invalid tick restarts the count; a tick without a new sample but
//                        still within nav_timeout_ns neither counts nor resets). boot_fresh_samples = 0
//                        leaves boot on the first update(), whatever the navigation.
//   disarmed → armed     only on a NEW Arm command whose previous operator command was Disarm (an arm edge:
//                        a switch left in Arm at power-up, or an Arm stream that outlived a fault, never
//                        arms), and only while navigation is fresh, valid and inside the vehicle envelope,
//                        the loop is not stalled and the last step reported no fatal fault / non-finite
//                        output. Otherwise refused (counted);
//                        a refused Arm needs Disarm → Arm again.
//   armed    → disarmed  on a new Disarm command.
//   armed    → fault     on navigation stale (age > nav_timeout_ns), fatal core fault, non-finite output,
//                        a stalled loop (now − last step > stall_timeout_ns) or a navigation sample outside
//                        the vehicle envelope (VehicleEnvelope: |roll|, |pitch|, depth, speed;
//                        kReasonEnvelope), on the tick that sample is used, so that tick's command is already
//                        zero. Back inside the envelope the fault stays latched (Disarm, then an Arm edge, as
//                        every fault). An invalid navigation sample (CRC fine, a value out of range: the
//                        fixed-point wire's NaN) is NOT a fault by itself: it is rejected, reported in
//                        `conditions` and does not refresh the navigation age, so the law goes on with the
//                        last valid sample and invalid navigation that persists faults as stale after
//                        nav_timeout_ns (a bad sample is rejected and counted and tracking continues, yet
//                        invalid navigation must reach zero thrust within a bounded time;
//                        docs/architecture.md §7).
//   any      → fault     on a new EStop command, the same tick. E-stop is not a separate state: it is fault
//   with
//                        kReasonEStop latched, left like every fault (Disarm, then an Arm edge).
//   fault    → disarmed  only on a new Disarm command (latched reasons are then cleared). A fault never
//   clears
//                        itself and never goes straight to armed. A configuration fault is permanent.
// Conditions observed outside armed (stale navigation, stall, ...) do not change the state; they are reported
// in `conditions` and block arming.
//
// Worst-case time from condition to zero command (decision and zeroing happen on the tick the condition is
// observed, before that tick's write):
//   e-stop frame              ≤ 1 tick period (the frame is read at the start of the next tick);
//   navigation loss           ≤ nav_timeout_ns + 1 tick period (stale on the first tick with age > timeout;
//                               defaults at 1 kHz: 20 ms + 1 ms);
//   invalid navigation        ≤ nav_timeout_ns + 1 tick period after the last valid sample (as navigation
//   loss); non-finite / fatal core   the core itself zeroes that step's commands (ControlCore safe_state);
//   the
//                               supervisor latches fault on the next tick, so no later step is Engaged;
//   stalled loop              the first tick after the loop resumes. A loop that is stuck sends nothing; the
//                               ESCs' own command timeout must cover that interval (not this class's job).
#pragma once

#include <cstdint>
#include <limits>

#include "app/SupervisorState.hpp"
#include "core/Types.hpp"
#include "protocol/EStopArmMsg.hpp"
#include "protocol/ThrusterCmdMsg.hpp"

namespace auv::app {

/// The vehicle envelope (docs/architecture.md §7): bounds on the accepted navigation sample, from the
/// firmware file's [envelope] table. A bound left at its default (±∞) is not checked; with every bound at
/// its default the envelope is off and contains() accepts anything (the behaviour without the table).
/// Angles are compared as the navigation sends them (NavState carries roll in (−π, π], pitch in ±π/2).
struct VehicleEnvelope {
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  double max_roll_rad = kUnbounded;   //!< inside: |φ| ≤ max_roll_rad [rad]
  double max_pitch_rad = kUnbounded;  //!< inside: |θ| ≤ max_pitch_rad [rad]
  double max_depth_m = kUnbounded;    //!< inside: z ≤ max_depth_m (NED, z positive down) [m]
  double min_depth_m =
      -kUnbounded;  //!< inside: z ≥ min_depth_m (e.g. −1: not above 1 m over the surface) [m]
  double max_speed_m_s = kUnbounded;  //!< inside: ‖(u, v, w)‖ ≤ max_speed_m_s [m/s]

  /// At least one bound is set.
  [[nodiscard]] bool enabled() const;
  /// No bound is NaN; roll, pitch and speed bounds are > 0; min_depth_m < max_depth_m.
  [[nodiscard]] bool valid() const;
  /// True when the envelope is off, or when φ, θ, z, u, v, w are all finite (a NaN is never inside) and
  /// every set bound holds (bounds inclusive). η = (x, y, z, φ, θ, ψ), ν = (u, v, w, p, q, r). O(1).
  [[nodiscard]] bool contains(const core::Vector6& eta, const core::Vector6& nu) const;
};

struct SupervisorConfig {
  /// Navigation older than this is stale [ns]. Default 20 ms = 20 periods of the 1 kHz navigation stream.
  std::uint64_t nav_timeout_ns = 20'000'000U;
  /// Longest accepted time from the last completed loop step to now [ns]. Default 5 ms = 5 periods at 1 kHz.
  std::uint64_t stall_timeout_ns = 5'000'000U;
  /// Consecutive new valid navigation samples needed to leave boot. Default 10 (10 ms at 1 kHz); 0 = leave
  /// boot on the first update().
  std::uint32_t boot_fresh_samples = 10U;
  /// Bounds on the navigation sample (default: off). Outside: fault when armed, arming refused.
  VehicleEnvelope envelope{};

  /// Both timeouts must be > 0, boot_fresh_samples ≤ kMaxBootFreshSamples and the envelope valid().
  [[nodiscard]] bool valid() const;
  static constexpr std::uint32_t kMaxBootFreshSamples = 1'000'000U;  //!< 1000 s at 1 kHz: beyond is a typo
};

/// Everything the supervisor looks at, sampled by the loop once per tick.
struct SupervisorInput {
  /// nav_age_ns when no valid navigation was ever received.
  static constexpr std::uint64_t kNavNever = std::numeric_limits<std::uint64_t>::max();
  /// last_step_ns before the first loop step completed: stall detection is off until then.
  static constexpr std::uint64_t kNoStepYet = std::numeric_limits<std::uint64_t>::max();

  std::uint64_t now_ns = 0U;             //!< monotonic time of this tick [ns]
  bool nav_fresh_valid = false;          //!< a new, valid navigation sample arrived this tick
  std::uint64_t nav_age_ns = kNavNever;  //!< now − time of the newest valid navigation sample [ns]
  /// A navigation sample arrived this tick with invalid content (non-finite or out of range): reported and
  /// blocks arming and leaving boot, never a fault by itself (it does not refresh nav_age_ns, so persisting
  /// invalid navigation goes stale). Transport rejects (CRC, alive counter, length) do not set it.
  bool nav_invalid = false;
  /// nav_eta/nav_nu hold the newest valid navigation sample, the one the law uses this tick (the node sets
  /// it whenever its navigation is fresh); only then is the vehicle envelope checked.
  bool nav_sample = false;
  core::Vector6 nav_eta = core::Vector6::Zero();                           //!< η of that sample [m, rad]
  core::Vector6 nav_nu = core::Vector6::Zero();                            //!< ν of that sample [m/s, rad/s]
  protocol::OperatorCommand command = protocol::OperatorCommand::kDisarm;  //!< latest EStopArm command
  bool command_new = false;  //!< a new EStopArm frame arrived this tick (only then is it acted on)
  std::uint32_t last_step_faults = core::kFaultNone;  //!< core::FaultFlags of the last law step
  bool last_step_output_finite = true;                //!< every command of the last law step was finite
  std::uint64_t last_step_ns = kNoStepYet;  //!< time the last loop iteration (read→step→write) completed [ns]
};

struct SupervisorCounters {
  std::uint64_t ticks = 0U;            //!< update() calls
  std::uint64_t standby_ticks = 0U;    //!< ticks whose commands were forced to zero (not armed)
  std::uint32_t arms = 0U;             //!< disarmed → armed
  std::uint32_t arm_refusals = 0U;     //!< Arm commands not accepted (wrong state, no edge, conditions)
  std::uint32_t disarms = 0U;          //!< armed → disarmed and fault → disarmed
  std::uint32_t faults = 0U;           //!< entries into fault
  std::uint32_t estops = 0U;           //!< EStop commands received (in any state)
  std::uint32_t nav_stale_ticks = 0U;  //!< ticks with stale navigation (any state)
  std::uint32_t stalls = 0U;           //!< ticks that observed a stalled loop
  std::uint32_t envelope_ticks = 0U;   //!< ticks whose navigation sample was outside the envelope (any state)
};

/// What the loop must do this tick.
struct SupervisorDecision {
  SupervisorState state = SupervisorState::kBoot;
  bool run_law = false;  //!< the law may step this tick (armed only)
  bool engage = false;   //!< commands may be sent Engaged (armed only); otherwise zero + Standby
  protocol::ThrusterReadiness readiness = protocol::ThrusterReadiness::kStandby;
  std::uint32_t conditions = kReasonNone;     //!< SupervisorReason bits observed this tick
  std::uint32_t fault_reasons = kReasonNone;  //!< SupervisorReason bits latched by the current fault
  /// Fatal core::FaultFlags latched by the current fault; OR with fault_reasons for ControllerStatus.
  std::uint32_t core_faults = core::kFaultNone;
  bool transitioned = false;  //!< the state changed on this tick
};

class Supervisor {
 public:
  /// An invalid configuration puts the supervisor in a permanent fault (kReasonConfig): nothing ever arms.
  explicit Supervisor(const SupervisorConfig& config = SupervisorConfig{});

  /// One tick. O(1), no allocation.
  const SupervisorDecision& update(const SupervisorInput& input);

  /// The command to send this tick: `command` when the decision engages, else exactly zero. Returns the
  /// Readiness to send with it. O(kMaxThrusters).
  static protocol::ThrusterReadiness gateCommand(const SupervisorDecision& decision,
                                                 const core::ThrusterVector& command,
                                                 core::ThrusterVector& out);

  [[nodiscard]] SupervisorState state() const { return decision_.state; }
  [[nodiscard]] const SupervisorDecision& decision() const { return decision_; }
  [[nodiscard]] const SupervisorCounters& counters() const { return counters_; }
  [[nodiscard]] const SupervisorConfig& config() const { return config_; }

 private:
  [[nodiscard]] std::uint32_t observe(const SupervisorInput& input) const;
  void enter(SupervisorState next);
  void enterFault(std::uint32_t reasons, std::uint32_t core_faults);
  void handleBoot(const SupervisorInput& input, std::uint32_t conditions);
  void handleDisarmed(std::uint32_t conditions, bool arm_edge);
  void handleArmed(const SupervisorInput& input, std::uint32_t conditions);
  void handleFault(const SupervisorInput& input);

  SupervisorConfig config_;
  bool config_valid_;
  SupervisorDecision decision_{};
  SupervisorCounters counters_{};
  std::uint32_t boot_fresh_count_ = 0U;
  /// Last operator command received. Starts as kEStop so that the first Arm after power-up needs a Disarm
  /// first.
  protocol::OperatorCommand previous_command_ = protocol::OperatorCommand::kEStop;
};

}  // namespace auv::app
