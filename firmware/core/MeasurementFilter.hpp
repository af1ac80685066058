// MeasurementFilter.hpp — an optional first-order low-pass on the navigation solution before the law
// (docs/nn-controller.md §12): y[k] = y[k−1] + α·(x[k] − y[k−1]), α = 1 − e^(−ω_f·dt), per state of η and ν,
// the exact zero-order-hold discretisation of ẏ = ω_f·(x − y). Roll and yaw are filtered on the wrapped
// difference and the output is wrapped to (−π, π] (they go round; the ±π crossing is not a jump). A cutoff
// of 0 passes that state through unchanged, so with every cutoff 0 (the default) the core sees exactly the
// measurement. Its price is phase: atan(ω_c/ω_f) at the loop's crossover ω_c.
// A non-finite sample is passed through unfiltered and leaves the state alone: the law's non-finite-input
// fault sees it that tick, and the filter does not carry NaN into the ticks after. The first finite sample
// after init() starts the state (no transient from zero). No heap, no loops beyond the 6 states.
#pragma once

#include "core/Measurement.hpp"
#include "core/Types.hpp"

namespace auv::core {

class MeasurementFilter {
 public:
  /// eta_cutoff_rad_s, nu_cutoff_rad_s: ω_f per state [rad/s], 0 = off; dt_s: control period [s]. Clears
  /// the state. O(1).
  void init(const Vector6& eta_cutoff_rad_s, const Vector6& nu_cutoff_rad_s, Scalar dt_s);

  /// The filtered measurement of this tick. O(1).
  [[nodiscard]] const Measurement& apply(const Measurement& m);

  /// True if any cutoff is non-zero.
  [[nodiscard]] bool active() const { return active_; }

 private:
  Vector6 alpha_eta_ = Vector6::Ones();  //!< 1 − e^(−ω_f dt) per η state; 1 = pass through
  Vector6 alpha_nu_ = Vector6::Ones();   //!< per ν state
  Measurement state_{};
  bool started_ = false;
  bool active_ = false;
};

}  // namespace auv::core
