// NavPlausibility.hpp — the navigation plausibility gate (docs/architecture.md §7): a NavState sample can be
// well-formed (length, CRC, alive counter and ranges all fine) and still wrong — a position jump (a DVL or
// GNSS reset), a frozen solution behind a live counter, a velocity the position does not confirm. The gate
// compares every sample the NavState channel accepted with the last sample the gate accepted (the
// reference: the one the law uses) and rejects what no vehicle can do in the time between them. OS-free, no
// heap, no exceptions, fixed-size Eigen, O(1) per sample.
//
// Rules, with n = the samples between the reference and this one (NavState.Tick difference, at least 1,
// at most the stale window nav_timeout / period + 1) and Δt = n · period; every bound is per sample and is
// scaled by n, because the vehicle moves on while samples are lost or rejected:
//   position jump    ‖p − p_ref‖ ≤ n · max_position_step_m, p = (x, y, z) [m];
//   attitude jump    max over φ, θ, ψ of |wrap(a − a_ref)| ≤ n · max_attitude_step_rad, each difference
//                    wrapped to (−π, π], so yaw going round through ±π is a small step, not a jump;
//   velocity change  ‖v − v_ref‖ ≤ n · max_velocity_step_m_s, v = (u, v, w) [m/s];
//   consistency      ‖(p − p_ref) − ½ (R(η) v + R(η_ref) v_ref) Δt‖ ≤ n · max_position_residual_m: the
//                    position change against the velocity carried into NED by J(η)'s rotation block
//                    (core/Kinematics.hpp; trapezoidal mean of both ends);
//   frozen           the frozen_samples-th consecutive received sample whose η and ν are bit for bit those
//                    of the sample before while NavState.Tick advances, and every one after it, is
//                    rejected (a resend of one tick — the lock-step republish — is not a new sample and
//                    does not count). The detector runs on every received sample, rejected or not, so a
//                    source that stays frozen stays rejected after a re-seed.
// A bound left at its default (+∞; frozen_samples 0) is not checked; with none set the gate is off and the
// node behaves bit for bit as without it. The first failing rule names the verdict; a NaN fails every rule.
//
// Seeding: the first sample after construction, and the first sample after reseed(), is taken as the
// reference without comparison — there is nothing trustworthy to compare it with. The node calls reseed()
// on every tick the supervisor observes stale navigation (age > nav_timeout; a fault when armed), after
// that tick's supervision, so the stale condition is always seen before a re-seed can refresh the
// navigation (re-seeding on the gate's own clock in the same tick would hide the stale fault).
// A rejected sample does not become the reference and does not refresh the navigation age (the node keeps
// the reference as its navigation sample), so a glitch that persists goes stale and faults through the
// supervisor's nav_timeout path. Consequences, chosen on purpose:
//   - a short glitch (a few samples) is rejected, counted, and the law flies on the held sample;
//   - a genuine reset (the new position persists, e.g. a GNSS fix after a dive) larger than the scaled bound
//     is rejected until the stale window ends: the supervisor faults (stale) if armed, the next sample
//     re-seeds the gate at the new position, and the operator re-arms (Disarm → Arm; the law is reset at the
//     new pose). Disarmed, arming is refused during those nav_timeout and possible after the re-seed;
//   - a persistent offset smaller than the scaled bound reached within the stale window (at most
//     (nav_timeout / period + 1) · max_position_step_m) is accepted once n has grown enough: the gate bounds
//     how far a sample may be from the last accepted one per elapsed sample, not more.
#pragma once

#include <cstdint>
#include <limits>

#include "core/Types.hpp"

namespace auv::app {

/// The gate's bounds (the firmware file's optional [navigation] table; docs/config-schema.md).
struct NavGateConfig {
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  double max_position_step_m = kUnbounded;      //!< ‖Δp‖ per sample [m]
  double max_attitude_step_rad = kUnbounded;    //!< max |wrapped Δφ, Δθ, Δψ| per sample [rad]
  double max_velocity_step_m_s = kUnbounded;    //!< ‖Δ(u, v, w)‖ per sample [m/s]
  double max_position_residual_m = kUnbounded;  //!< ‖Δp − R v Δt‖ per sample [m]
  std::uint32_t frozen_samples = 0U;            //!< reject the N-th identical sample in a row; 0 = off

  /// At least one rule is set.
  [[nodiscard]] bool enabled() const;
  /// Every bound > 0 (a NaN is invalid) and frozen_samples 0 or ≥ 2.
  [[nodiscard]] bool valid() const;
};

/// What the gate decided about one sample.
enum class NavVerdict : std::uint8_t {
  kSeeded,          //!< taken as the reference without comparison (first sample, or after reseed())
  kAccepted,        //!< every rule held: the new reference
  kPositionJump,    //!< rejected: position step
  kAttitudeJump,    //!< rejected: attitude step
  kVelocityJump,    //!< rejected: velocity change
  kInconsistent,    //!< rejected: position change contradicts the velocity
  kFrozen,          //!< rejected: frozen value
  kRejectedConfig,  //!< rejected: the gate's configuration is invalid (nothing is ever accepted)
};

/// True for the verdicts that let the sample through.
[[nodiscard]] constexpr bool passes(NavVerdict v) {
  return v == NavVerdict::kSeeded || v == NavVerdict::kAccepted;
}

struct NavGateCounters {
  std::uint32_t accepted = 0U;  //!< samples compared and accepted
  std::uint32_t seeded = 0U;    //!< samples taken as the reference without comparison
  std::uint32_t position_jump = 0U;
  std::uint32_t attitude_jump = 0U;
  std::uint32_t velocity_jump = 0U;
  std::uint32_t inconsistent = 0U;
  std::uint32_t frozen = 0U;
  std::uint32_t config = 0U;  //!< rejected because the configuration is invalid

  /// Every rejected sample, whatever the rule. O(1).
  [[nodiscard]] std::uint32_t rejected() const;
};

/// The largest per-sample values of the samples the gate compared and accepted, each divided by n: what the
/// bounds must clear on a clean or noisy stream (the shipped bounds were set from these on the noise
/// scenarios, config/firmware/*.toml). identical_run counts every received sample.
struct NavGateWorst {
  double position_step_m = 0.0;
  double attitude_step_rad = 0.0;
  double velocity_step_m_s = 0.0;
  double position_residual_m = 0.0;
  std::uint32_t identical_run = 0U;  //!< longest run of bit-identical consecutive samples (1 = none)
};

class NavPlausibility {
 public:
  /// period_ns: the navigation sample period (the loop period) [ns]; stale_ns: the navigation timeout
  /// (nav_timeout) [ns], which bounds n: a reference older than that has been re-seeded.
  NavPlausibility(const NavGateConfig& config, std::uint64_t period_ns, std::uint64_t stale_ns);

  [[nodiscard]] bool enabled() const { return enabled_; }

  /// Judge one sample that the NavState channel accepted (η [m, rad], ν [m/s, rad/s], its NavState.Tick).
  /// O(1): one rotation matrix per end, no loop beyond the six components.
  NavVerdict check(const core::Vector6& eta, const core::Vector6& nu, std::uint32_t tick);

  /// Forget the reference (the next sample seeds): navigation went stale. The frozen detector and the
  /// counters are kept. O(1).
  void reseed() { have_ref_ = false; }

  [[nodiscard]] const NavGateCounters& counters() const { return counters_; }
  [[nodiscard]] const NavGateWorst& worst() const { return worst_; }
  [[nodiscard]] const NavGateConfig& config() const { return config_; }

 private:
  NavGateConfig config_;
  bool valid_;
  bool enabled_;
  double period_s_;
  std::uint32_t max_gap_;  //!< n is clamped to this: the samples that fit in the stale window

  bool have_ref_ = false;
  core::Vector6 ref_eta_ = core::Vector6::Zero();
  core::Vector6 ref_nu_ = core::Vector6::Zero();
  std::uint32_t ref_tick_ = 0U;

  bool have_prev_ = false;  //!< the frozen detector's previous received sample
  core::Vector6 prev_eta_ = core::Vector6::Zero();
  core::Vector6 prev_nu_ = core::Vector6::Zero();
  std::uint32_t prev_tick_ = 0U;
  std::uint32_t identical_run_ = 0U;  //!< consecutive received samples equal to the one before (first = 1)

  NavGateCounters counters_{};
  NavGateWorst worst_{};
};

}  // namespace auv::app
