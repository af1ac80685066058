// EscFeedbackMsg.hpp — what the ESCs (or the simulator's thruster model) report back: measured thrust
// per thruster slot and a fault bit per slot (frame EscFeedback, DBC 0x180).
#pragma once

#include <cstdint>

#include "protocol/WireTypes.hpp"

namespace auv::protocol {

struct EscFeedbackMsg {
  WireThrusterVector thrust_N = WireThrusterVector::Zero();  //!< measured/estimated thrust [N]
  std::uint8_t fault_mask = 0U;                              //!< bit i set: thruster slot i reports a fault
};

}  // namespace auv::protocol
