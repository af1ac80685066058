// CanFrame.hpp — our own CAN frame type. `struct can_frame` never appears outside hal/linux.
// Classic CAN (≤ 8 bytes) and CAN FD (≤ 64 bytes) share the one type.
#pragma once

#include <array>
#include <cstdint>

namespace auv::hal {

inline constexpr std::uint8_t kCanClassicMaxData = 8U;
inline constexpr std::uint8_t kCanFdMaxData = 64U;

struct CanFrame {
  std::uint32_t id = 0U;  //!< 11-bit standard or 29-bit extended identifier (no flag bits)
  std::uint8_t len = 0U;  //!< payload length [bytes]: 0…8 classic; 0…8,12,16,20,24,32,48,64 FD
  bool extended = false;  //!< 29-bit identifier
  bool fd = false;        //!< CAN FD frame (bit-rate switch assumed)
  std::array<std::uint8_t, kCanFdMaxData> data{};
  std::uint64_t timestamp_ns = 0U;  //!< receive time on the monotonic clock [ns]; 0 when unknown
};

}  // namespace auv::hal
