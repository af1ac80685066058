// RxResult.hpp — what a receiver did with one frame, and whether stored data may still be used.
#pragma once

#include <cstdint>

namespace auv::protocol {

/// Outcome of offering one frame to a receiver. Each reject kind has its own RxCounters field.
enum class RxResult : std::uint8_t {
  kAccepted = 0,
  kBadLength = 1,
  kBadCrc = 2,
  kCounterJump = 3,
  kOutOfRange = 4,
  kUnknownId = 5,
};

/// Outcome of reading a receiver's newest data at a given time.
enum class Freshness : std::uint8_t {
  kFresh = 0,   //!< data copied out; age ≤ timeout
  kStale = 1,   //!< data exists but is older than the timeout; nothing copied, RxCounters::stale +1
  kNoData = 2,  //!< nothing accepted yet (boot); nothing copied, not counted
};

}  // namespace auv::protocol
