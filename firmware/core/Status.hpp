// Status.hpp — result codes of the core. Bad data is a status, never an exception or an abort.
#pragma once

#include <cstdint>

namespace auv::core {

/// Bit flags; several faults can be present at once. 0 means healthy.
enum FaultFlags : std::uint32_t {
  kFaultNone = 0U,
  kFaultNonFiniteInput = 1U << 0,        //!< measurement or reference held NaN/Inf
  kFaultNonFiniteOutput = 1U << 1,       //!< the controller produced NaN/Inf (weights blew up)
  kFaultWeightNorm = 1U << 2,            //!< ‖Ẑ‖_F hit the projection limit (informational)
  kFaultAllocationInfeasible = 1U << 3,  //!< wrench not achievable within limits (informational)
  kFaultNoThrusters = 1U << 4,           //!< every thruster failed / removed
};

}  // namespace auv::core
