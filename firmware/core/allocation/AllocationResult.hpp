// AllocationResult.hpp — what one allocation tick hands to the bus encoder and to telemetry.
#pragma once

#include <cstdint>

#include "core/Status.hpp"
#include "core/Types.hpp"

namespace auv::core {

struct AllocationResult {
  ThrusterVector thrust_n = ThrusterVector::Zero();   //!< per-thruster thrust along its direction [N]
  ThrusterVector command = ThrusterVector::Zero();    //!< normalised ESC command [-1, 1]
  Vector6 achieved = Vector6::Zero();                 //!< B·thrust: the wrench actually produced [N, N m]
  bool saturated = false;                             //!< some limit was active
  std::uint32_t faults = kFaultNone;                  //!< FaultFlags bits
  Scalar direction_error_rad = 0.0;  //!< angle between achieved and requested (WrenchDirection metric) [rad]
};

}  // namespace auv::core
