// CodecStatus.hpp — results of the frame encoders and decoders. Bad data from the bus is a counted
// status, never an exception or an abort (docs/architecture.md §5).
#pragma once

#include <cstdint>

namespace auv::protocol {

/// Encoder result. The encoders never produce a frame their own decoder would reject.
enum class EncodeStatus : std::uint8_t {
  kOk = 0,         //!< every value representable; frame written
  kSaturated = 1,  //!< at least one value was clamped to its DBC [min|max]; frame written
  kNonFinite = 2,  //!< a value was NaN/Inf; the output frame is NOT modified (send nothing)
};

/// Decoder result, in the order the checks run.
enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kWrongId = 1,     //!< identifier (or the extended flag) does not belong to this codec
  kBadLength = 2,   //!< len differs from the DBC length
  kBadCrc = 3,      //!< E2E CRC mismatch (includes the Data ID)
  kOutOfRange = 4,  //!< CRC fine but a signal lies outside its DBC [min|max] or enum table
};

}  // namespace auv::protocol
