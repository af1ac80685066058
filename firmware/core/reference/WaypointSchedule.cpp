// WaypointSchedule.cpp — cumulative dwell times and the active-point lookup.
#include "core/reference/WaypointSchedule.hpp"

#include <cmath>
#include <cstddef>

namespace auv::core {

void WaypointSchedule::init(const WaypointListParams& params) {
  params_ = params;
  count_ = params.count < 0 ? 0 : (params.count > kMaxWaypoints ? kMaxWaypoints : params.count);
  params_.count = count_;
  Scalar end_s = 0.0;
  for (std::size_t i = 0; i < end_s_.size(); ++i) {
    if (static_cast<int>(i) < count_) {
      Scalar& dwell_s = params_.points[i].dwell_s;
      if (!(dwell_s > 0.0)) {  // also catches NaN
        dwell_s = 0.0;
      }
      end_s += dwell_s;
    }
    end_s_[i] = end_s;
  }
}

int WaypointSchedule::indexAt(Scalar t_s) const {
  if (count_ <= 0) {
    return -1;
  }
  const Scalar total_s = totalDwellS();
  Scalar t = t_s;
  if (t >= total_s) {
    if (!params_.loop || !(total_s > 0.0)) {
      return count_ - 1;
    }
    t -= total_s * std::floor(t / total_s);
  }
  for (int i = 0; i < count_; ++i) {
    if (t < end_s_[static_cast<std::size_t>(i)]) {
      return i;
    }
  }
  return count_ - 1;  // only reachable through rounding of the wrap (t == total)
}

Vector6 WaypointSchedule::targetAt(Scalar t_s, const Vector6& fallback) const {
  const int index = indexAt(t_s);
  return index < 0 ? fallback : params_.points[static_cast<std::size_t>(index)].eta;
}

}  // namespace auv::core
