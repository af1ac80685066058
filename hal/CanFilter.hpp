// CanFilter.hpp — an acceptance filter, the same on every backend: SocketCAN installs it in the kernel
// (CAN_RAW_FILTER), the in-process bus applies it on delivery. A node's receive dispatcher derives its
// filter list from the channels it registered (protocol/RxDispatcher.hpp), so no list is written by hand.
#pragma once

#include <cstddef>
#include <cstdint>

namespace auv::hal {

/// Accept a data frame when (rx_id & mask) == (id & mask) and its format (11/29 bit) equals `extended`.
/// Remote (RTR) frames never match.
struct CanIdFilter {
  std::uint32_t id = 0U;
  std::uint32_t mask = 0U;  //!< 0x7FF / 0x1FFFFFFF for an exact match
  bool extended = false;
};

inline constexpr std::uint32_t kStandardIdMask = 0x7FFU;       //!< exact match of an 11-bit identifier
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;  //!< exact match of a 29-bit identifier

/// Whether `f` accepts a data frame with identifier `id` in format `extended`. O(1).
[[nodiscard]] constexpr bool accepts(const CanIdFilter& f, std::uint32_t id, bool extended) {
  return f.extended == extended && (id & f.mask) == (f.id & f.mask);
}

}  // namespace auv::hal
