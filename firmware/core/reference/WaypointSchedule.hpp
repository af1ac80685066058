// WaypointSchedule.hpp — which waypoint is the filter input at a given time (docs/reference-trajectory.md §2,
// waypoints): points[0..count) in order, each for its dwell time; after the last one either hold it or start
// again.
#pragma once

#include <array>
#include <cstddef>

#include "core/Types.hpp"
#include "core/reference/ReferenceParams.hpp"

namespace auv::core {

class WaypointSchedule {
 public:
  /// Copies the list and precomputes the cumulative end time of each point. count is clamped to
  /// [0, kMaxWaypoints]; a dwell ≤ 0 (or NaN) counts as 0 s, i.e. that point is skipped. O(kMaxWaypoints).
  void init(const WaypointListParams& params);

  /// Index of the active point at time t (t measured from the start of the schedule), or −1 when the
  /// list is empty. Point i is active on [end_{i−1}, end_i). For t ≥ total: the last point, or, with
  /// loop and a positive total, t wrapped modulo the total. t < 0 → point 0. O(count) ≤ O(kMaxWaypoints).
  [[nodiscard]] int indexAt(Scalar t_s) const;

  /// The active point's pose, or `fallback` when the list is empty. O(count).
  [[nodiscard]] Vector6 targetAt(Scalar t_s, const Vector6& fallback) const;

  [[nodiscard]] int count() const { return count_; }
  [[nodiscard]] Scalar totalDwellS() const {
    return count_ > 0 ? end_s_[static_cast<std::size_t>(count_ - 1)] : 0.0;
  }

 private:
  WaypointListParams params_{};
  std::array<Scalar, kMaxWaypoints> end_s_{};  //!< cumulative end time of each point [s]
  int count_ = 0;
};

}  // namespace auv::core
