// EStopArmCodec.hpp — pack/unpack of frame EStopArm (config/can/auv.dbc, BO_ 16): operator → controller.
// Classic CAN (3 bytes) on purpose: any classic-CAN tool or e-stop box can send it on the FD bus.
// Highest priority identifier of the schedule.
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/EStopArmMsg.hpp"

namespace auv::protocol {

struct EStopArmCodec {
  using Message = EStopArmMsg;
  static constexpr std::uint32_t kId = 0x010U;
  static constexpr std::uint8_t kLength = 3U;
  static constexpr bool kFd = false;
  static constexpr std::uint32_t kPeriodUs = 100'000U;  //!< 10 Hz, plus immediately on change
  static constexpr std::size_t kCommandByte = 2U;

  /// Pure. Writes id, len, fd, payload, counter, CRC. O(len).
  [[nodiscard]] static EncodeStatus encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out);
  /// Pure. `out` is written only on kOk. O(len).
  [[nodiscard]] static DecodeStatus decode(const hal::CanFrame& frame, Message& out);
};

}  // namespace auv::protocol
