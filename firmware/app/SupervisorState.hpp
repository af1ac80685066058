// SupervisorState.hpp — the vocabulary of the firmware's safety state machine (docs/architecture.md §7): its
// states and the reason bits it reports. Kept apart from Supervisor.hpp so telemetry and tests can name
// states and reasons without the class.
#pragma once

#include <cstdint>

#include "core/Status.hpp"
#include "protocol/ControllerStatusMsg.hpp"

namespace auv::app {

/// The supervisor's state is the wire enum of ControllerStatus.State (DBC VAL_ table), so the heartbeat
/// carries it without a mapping: boot → disarmed → armed → fault.
using SupervisorState = protocol::ControllerState;

/// Reason bits. They start at bit 8 so that they can be OR-ed with core::FaultFlags (bits 0..4) into
/// ControllerStatus.fault_flags without colliding.
enum SupervisorReason : std::uint32_t {
  kReasonNone = 0U,
  kReasonNavStale = 1U << 8,          //!< newest valid navigation older than nav_timeout_ns (or none yet)
  kReasonNavInvalid = 1U << 9,        //!< a navigation sample with invalid content arrived this tick
  kReasonEStop = 1U << 10,            //!< operator emergency stop
  kReasonNonFiniteOutput = 1U << 11,  //!< the last law step returned non-finite commands
  kReasonCoreFault = 1U << 12,        //!< the last law step reported a fatal core::FaultFlags bit
  kReasonLoopStall = 1U << 13,        //!< now − last completed loop step > stall_timeout_ns
  kReasonConfig = 1U << 14,           //!< the supervisor configuration is invalid (permanent fault)
  /// The accepted navigation sample lies outside the configured vehicle envelope (|roll|, |pitch|, depth,
  /// speed; VehicleEnvelope in Supervisor.hpp). Bit 15 of ControllerStatus.FaultFlags (32 bits wide).
  kReasonEnvelope = 1U << 15,
};

/// core::FaultFlags that make the law's output untrustworthy: fatal while armed, block arming otherwise.
/// The informational bits (weight-norm projection, infeasible allocation) are not fatal.
inline constexpr std::uint32_t kFatalCoreFaults =
    core::kFaultNonFiniteInput | core::kFaultNonFiniteOutput | core::kFaultNoThrusters;

}  // namespace auv::app
