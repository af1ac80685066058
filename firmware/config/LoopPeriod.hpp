// LoopPeriod.hpp — the control loop's period is stated once, as [loop] rate_hz of the firmware file
// (docs/configuration.md). The controller, trajectory and thruster files it names get their step dt_s from
// it: their own dt_s key may be left out (and is, in the shipped files); when it is still there it must be
// the same double, else that file is rejected with the key, its line and both values.
#pragma once

#include <cstdint>
#include <string>

#include "config/TomlReader.hpp"

namespace auv::config {

struct LoopPeriod {
  double dt_s = 0.0;   //!< 1 / rate_hz [s]
  std::string origin;  //!< where it was stated, for messages: "loop.rate_hz = 1000 in <file> (line 12)"
};

/// The period of `rate_hz` [Hz]: 1.0 / rate_hz, the same double as the decimal 1/rate_hz written in a file
/// (IEEE division is correctly rounded), e.g. 1000 Hz → 0.001 s.
[[nodiscard]] double periodOfRate(std::int64_t rate_hz);

/// When `loop` is given: a `dt_s` key of `reader` that differs from loop->dt_s is an error on that key, and
/// `dt_s` becomes loop->dt_s. Without `loop` (a file loaded on its own) nothing changes.
void applyLoopPeriod(TomlReader& reader, const LoopPeriod* loop, double& dt_s);

}  // namespace auv::config
