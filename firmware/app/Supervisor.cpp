// Supervisor.cpp — see Supervisor.hpp for the rules and the timing bounds.
#include "app/Supervisor.hpp"

#include <cmath>

namespace auv::app {

namespace {

/// Conditions that turn armed into fault and that refuse an Arm in disarmed.
constexpr std::uint32_t kUnsafeConditions = kReasonNavStale | kReasonNavInvalid | kReasonNonFiniteOutput |
                                            kReasonCoreFault | kReasonLoopStall | kReasonConfig |
                                            kReasonEnvelope;

}  // namespace

bool VehicleEnvelope::enabled() const {
  return max_roll_rad != kUnbounded || max_pitch_rad != kUnbounded || max_depth_m != kUnbounded ||
         min_depth_m != -kUnbounded || max_speed_m_s != kUnbounded;
}

bool VehicleEnvelope::valid() const {
  // Written so that a NaN bound fails every comparison and is therefore invalid.
  return max_roll_rad > 0.0 && max_pitch_rad > 0.0 && max_speed_m_s > 0.0 && min_depth_m < max_depth_m;
}

bool VehicleEnvelope::contains(const core::Vector6& eta, const core::Vector6& nu) const {
  if (!enabled()) {
    return true;
  }
  const double roll = eta(3);
  const double pitch = eta(4);
  const double z = eta(2);
  const double u = nu(0);
  const double v = nu(1);
  const double w = nu(2);
  if (!(std::isfinite(roll) && std::isfinite(pitch) && std::isfinite(z) && std::isfinite(u) &&
        std::isfinite(v) && std::isfinite(w))) {
    return false;  // a NaN (or ∞) is never inside
  }
  // Squared speed against the squared bound: no square root; an unset bound is +∞ and ∞² = ∞.
  const double speed2 = u * u + v * v + w * w;
  return std::fabs(roll) <= max_roll_rad && std::fabs(pitch) <= max_pitch_rad && z <= max_depth_m &&
         z >= min_depth_m && speed2 <= max_speed_m_s * max_speed_m_s;
}

bool SupervisorConfig::valid() const {
  return nav_timeout_ns > 0U && stall_timeout_ns > 0U && boot_fresh_samples <= kMaxBootFreshSamples &&
         envelope.valid();
}

Supervisor::Supervisor(const SupervisorConfig& config) : config_(config), config_valid_(config.valid()) {
  if (!config_valid_) {
    enterFault(kReasonConfig, core::kFaultNone);
    decision_.transitioned = false;
  }
}

std::uint32_t Supervisor::observe(const SupervisorInput& input) const {
  std::uint32_t c = kReasonNone;
  if (input.nav_age_ns > config_.nav_timeout_ns) {
    c |= kReasonNavStale;
  }
  if (input.nav_invalid) {
    c |= kReasonNavInvalid;
  }
  if ((input.last_step_faults & kFatalCoreFaults) != 0U) {
    c |= kReasonCoreFault;
  }
  if (!input.last_step_output_finite) {
    c |= kReasonNonFiniteOutput;
  }
  // A clock that reads earlier than the last step (cannot happen with a monotonic clock) is not a stall.
  if (input.last_step_ns != SupervisorInput::kNoStepYet && input.now_ns > input.last_step_ns &&
      input.now_ns - input.last_step_ns > config_.stall_timeout_ns) {
    c |= kReasonLoopStall;
  }
  if (input.command_new && input.command == protocol::OperatorCommand::kEStop) {
    c |= kReasonEStop;
  }
  if (input.nav_sample && !config_.envelope.contains(input.nav_eta, input.nav_nu)) {
    c |= kReasonEnvelope;
  }
  if (!config_valid_) {
    c |= kReasonConfig;
  }
  return c;
}

const SupervisorDecision& Supervisor::update(const SupervisorInput& input) {
  ++counters_.ticks;
  decision_.transitioned = false;
  const std::uint32_t conditions = observe(input);
  if ((conditions & kReasonNavStale) != 0U) {
    ++counters_.nav_stale_ticks;
  }
  if ((conditions & kReasonLoopStall) != 0U) {
    ++counters_.stalls;
  }
  if ((conditions & kReasonEnvelope) != 0U) {
    ++counters_.envelope_ticks;
  }

  const bool new_arm = input.command_new && input.command == protocol::OperatorCommand::kArm;
  const bool arm_edge = new_arm && previous_command_ == protocol::OperatorCommand::kDisarm;

  if ((conditions & kReasonEStop) != 0U) {
    ++counters_.estops;
    enterFault(kReasonEStop, core::kFaultNone);  // any state, this tick
  } else {
    switch (decision_.state) {
      case SupervisorState::kBoot:
        handleBoot(input, conditions);
        break;
      case SupervisorState::kDisarmed:
        handleDisarmed(conditions, arm_edge);
        break;
      case SupervisorState::kArmed:
        handleArmed(input, conditions);
        break;
      case SupervisorState::kFault:
        handleFault(input);
        break;
    }
  }
  // An Arm that starts a new request (not the repeat of a stream) and did not arm is a refusal.
  if (new_arm && previous_command_ != protocol::OperatorCommand::kArm &&
      !(decision_.transitioned && decision_.state == SupervisorState::kArmed)) {
    ++counters_.arm_refusals;
  }
  if (input.command_new) {
    previous_command_ = input.command;
  }

  const bool armed = decision_.state == SupervisorState::kArmed;
  decision_.run_law = armed;
  decision_.engage = armed;
  decision_.readiness = armed ? protocol::ThrusterReadiness::kEngaged : protocol::ThrusterReadiness::kStandby;
  decision_.conditions = conditions;
  if (!armed) {
    ++counters_.standby_ticks;
  }
  return decision_;
}

void Supervisor::enter(SupervisorState next) {
  if (decision_.state != next) {
    decision_.state = next;
    decision_.transitioned = true;
  }
}

void Supervisor::enterFault(std::uint32_t reasons, std::uint32_t core_faults) {
  if (decision_.state != SupervisorState::kFault) {
    ++counters_.faults;
    enter(SupervisorState::kFault);
  }
  decision_.fault_reasons |= reasons;
  decision_.core_faults |= core_faults;
}

void Supervisor::handleBoot(const SupervisorInput& input, std::uint32_t conditions) {
  if (config_.boot_fresh_samples == 0U) {
    enter(SupervisorState::kDisarmed);
    return;
  }
  if ((conditions & (kReasonNavStale | kReasonNavInvalid)) != 0U) {
    boot_fresh_count_ = 0U;
  } else if (input.nav_fresh_valid) {
    ++boot_fresh_count_;
  }
  if (boot_fresh_count_ >= config_.boot_fresh_samples) {
    enter(SupervisorState::kDisarmed);
  }
}

void Supervisor::handleDisarmed(std::uint32_t conditions, bool arm_edge) {
  if (arm_edge && (conditions & kUnsafeConditions) == 0U) {
    ++counters_.arms;
    enter(SupervisorState::kArmed);
  }
}

void Supervisor::handleArmed(const SupervisorInput& input, std::uint32_t conditions) {
  // Invalid navigation blocks arming but does not fault an armed vehicle: see Supervisor.hpp.
  const std::uint32_t unsafe = conditions & kUnsafeConditions & ~kReasonNavInvalid;
  if (unsafe != 0U) {
    enterFault(unsafe, input.last_step_faults & kFatalCoreFaults);
    return;
  }
  if (input.command_new && input.command == protocol::OperatorCommand::kDisarm) {
    ++counters_.disarms;
    enter(SupervisorState::kDisarmed);
  }
}

void Supervisor::handleFault(const SupervisorInput& input) {
  if (config_valid_ && input.command_new && input.command == protocol::OperatorCommand::kDisarm) {
    ++counters_.disarms;
    decision_.fault_reasons = kReasonNone;
    decision_.core_faults = core::kFaultNone;
    enter(SupervisorState::kDisarmed);
  }
}

protocol::ThrusterReadiness Supervisor::gateCommand(const SupervisorDecision& decision,
                                                    const core::ThrusterVector& command,
                                                    core::ThrusterVector& out) {
  // Non-finite commands are zeroed here too, on the tick they appear (the core already does; this does not
  // rely on it).
  if (decision.engage && command.allFinite()) {
    out = command;
    return protocol::ThrusterReadiness::kEngaged;
  }
  out.setZero();
  return protocol::ThrusterReadiness::kStandby;
}

}  // namespace auv::app
