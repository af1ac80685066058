// LoopTimer.hpp — the free-running loop's pacing (docs/architecture.md §6.1, docs/realtime-and-can.md §2):
// absolute deadlines t_k = t_0 + k·period, so wake-up errors never accumulate; a deadline that has already
// passed when the previous iteration ends is skipped (the loop does not run twice to catch up) and counted as
// an overrun. Pure arithmetic on times passed in (the clock is the caller's), so it is testable without
// sleeping.
#pragma once

#include <cstdint>

namespace auv::runtime {

class LoopTimer {
 public:
  /// First deadline = start_ns + period_ns. period_ns > 0.
  LoopTimer(std::uint64_t start_ns, std::uint64_t period_ns)
      : period_ns_(period_ns), next_ns_(start_ns + period_ns) {}

  /// The deadline to sleep until next [ns].
  [[nodiscard]] std::uint64_t deadline() const { return next_ns_; }

  /// Call after an iteration that ended at end_ns: advances to the next deadline that is still in the
  /// future, counting every skipped one as an overrun. Returns the number skipped now. O(1).
  std::uint64_t advance(std::uint64_t end_ns) {
    next_ns_ += period_ns_;
    std::uint64_t skipped = 0U;
    if (end_ns >= next_ns_) {
      skipped = (end_ns - next_ns_) / period_ns_ + 1U;
      next_ns_ += skipped * period_ns_;
    }
    overruns_ += skipped;
    return skipped;
  }

  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }
  [[nodiscard]] std::uint64_t periodNs() const { return period_ns_; }

 private:
  std::uint64_t period_ns_;
  std::uint64_t next_ns_;
  std::uint64_t overruns_ = 0U;
};

}  // namespace auv::runtime
