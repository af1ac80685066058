// LoopPeriod.cpp — see LoopPeriod.hpp.
#include "config/LoopPeriod.hpp"

namespace auv::config {

double periodOfRate(std::int64_t rate_hz) {
  return 1.0 / static_cast<double>(rate_hz);
}

void applyLoopPeriod(TomlReader& reader, const LoopPeriod* loop, double& dt_s) {
  if (loop == nullptr) {
    return;
  }
  if (reader.has("dt_s") && dt_s != loop->dt_s) {
    reader.error("dt_s", "must equal the loop period 1/rate_hz = " + formatNumber(loop->dt_s) + " s (" +
                             loop->origin + "), got " + formatNumber(dt_s) + reader.lineOf("dt_s") +
                             "; the loop rate is stated once, in the firmware file: remove dt_s here");
  }
  dt_s = loop->dt_s;
}

}  // namespace auv::config
