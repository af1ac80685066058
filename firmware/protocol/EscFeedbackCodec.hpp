// EscFeedbackCodec.hpp — pack/unpack of frame EscFeedback (config/can/auv.dbc, BO_ 384): ESCs / simulator
// → controller at 100 Hz. CAN FD, 20 bytes. Layout: 0 CRC | 1 counter | 2 FaultMask | 3 reserved
// | 4–19 eight int16 LE thrusts, 0.1 N, ±3276.7 N (NPS AUV II class thrusters need more than the
// ±327 N a 0.01 N resolution would give; raw −32768 is out of range).
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/EscFeedbackMsg.hpp"
#include "protocol/Quantize.hpp"

namespace auv::protocol {

struct EscFeedbackCodec {
  using Message = EscFeedbackMsg;
  static constexpr std::uint32_t kId = 0x180U;
  static constexpr std::uint8_t kLength = 20U;
  static constexpr bool kFd = true;
  static constexpr std::uint32_t kPeriodUs = 10'000U;  //!< 100 Hz (every 10th base tick)
  static constexpr std::size_t kFaultMaskByte = 2U;
  static constexpr std::size_t kFirstThrustByte = 4U;
  static constexpr FixedPoint kThrust{0.1, 10.0, -32767, 32767};  //!< [N]

  /// Pure. Thrust clamped to ±3276.7 N (kSaturated); NaN/Inf → kNonFinite, frame untouched. O(len).
  [[nodiscard]] static EncodeStatus encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out);
  /// Pure. `out` is written only on kOk. O(len).
  [[nodiscard]] static DecodeStatus decode(const hal::CanFrame& frame, Message& out);
};

}  // namespace auv::protocol
