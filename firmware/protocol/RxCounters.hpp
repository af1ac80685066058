// RxCounters.hpp — how many received frames were accepted, and how many were rejected for which reason.
// One field per kind so a bus problem can be told from a sender problem (CRC vs counter vs stale).
#pragma once

#include <cstdint>
#include <limits>

namespace auv::protocol {

struct RxCounters {
  std::uint32_t accepted = 0U;      //!< frames that passed every check
  std::uint32_t bad_length = 0U;    //!< len ≠ DBC length
  std::uint32_t bad_crc = 0U;       //!< E2E CRC mismatch
  std::uint32_t counter_jump = 0U;  //!< alive counter delta ≠ +1 (mod 16): lost, repeated or reordered
  std::uint32_t stale = 0U;         //!< reads refused because the newest accepted data was too old
  std::uint32_t out_of_range = 0U;  //!< CRC fine, a value outside its DBC range / enum table
  std::uint32_t unknown_id = 0U;    //!< identifier no channel is listening to (or extended frame)

  /// Field-wise saturating sum. O(1).
  RxCounters& operator+=(const RxCounters& o);
};

/// Saturating increment (a counter stops at its maximum instead of wrapping to 0). O(1).
constexpr void saturatingIncrement(std::uint32_t& c) {
  if (c != std::numeric_limits<std::uint32_t>::max()) {
    ++c;
  }
}

}  // namespace auv::protocol
