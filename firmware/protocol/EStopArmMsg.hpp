// EStopArmMsg.hpp — the operator's arm / disarm / emergency-stop request (frame EStopArm, DBC 0x010).
#pragma once

#include <cstdint>

namespace auv::protocol {

/// DBC VAL_ table of EStopArm.Command. Values are wire values; never renumber.
enum class OperatorCommand : std::uint8_t {
  kDisarm = 0,  //!< go to (or stay) disarmed: zero thrust
  kArm = 1,     //!< request armed (accepted by the firmware only from disarmed, never from fault)
  kEStop = 2,   //!< emergency stop: zero thrust now, latch until re-armed
};
inline constexpr std::uint8_t kOperatorCommandMax = 2U;

struct EStopArmMsg {
  OperatorCommand command = OperatorCommand::kDisarm;
};

}  // namespace auv::protocol
