// AllocationResult.hpp — what one allocation tick hands to the bus encoder and to telemetry.
#pragma once

#include <cstdint>

#include "core/Status.hpp"
#include "core/Types.hpp"

namespace auv::core {

/// Which stage of ControlAllocator::allocate produced the thrust (telemetry; see ControlAllocator.cpp).
enum class AllocationMethod : std::uint8_t {
  kNone,               //!< no thrust computed (not initialised, no thrusters, non-finite τ)
  kUnconstrained,      //!< weighted minimum-norm solution, inside all limits
  kRedistributed,      //!< redistributed pseudo-inverse met τ exactly
  kScaled,             //!< exact maximal direction-preserving scaling (LP vertex)
  kRedistributedBest,  //!< RPI result kept: smallest direction error though τ not met
  kClipped,            //!< plain clipping kept: smallest direction error (e.g. rate windows exclude α·τ)
};

struct AllocationResult {
  ThrusterVector thrust_n = ThrusterVector::Zero();  //!< per-thruster thrust along its direction [N]
  ThrusterVector command = ThrusterVector::Zero();   //!< normalised ESC command [-1, 1]
  Vector6 achieved = Vector6::Zero();                //!< B·thrust: the wrench actually produced [N, N m]
  bool saturated = false;                            //!< some limit was active
  std::uint32_t faults = kFaultNone;                 //!< FaultFlags bits
  AllocationMethod method = AllocationMethod::kNone;
  Scalar direction_error_rad = 0.0;  //!< angle between achieved and requested (WrenchDirection metric) [rad]
};

}  // namespace auv::core
