// ReferenceGenerator.hpp — the desired trajectory ηd, η̇d, η̈d for the controller
// (docs/reference-trajectory.md, paper §5): a per-DOF square wave, a hold pose or a waypoint list, each fed
// through the same per-DOF critically damped third-order filter (ThirdOrderFilter) whose states are the
// outputs. The three signals are therefore exact, mutually consistent and continuous (only η⃛d jumps at an
// edge); nothing is differentiated numerically.
//
// Time is an integer tick count k; t_k = k·dt (no accumulated floating-point drift). step() returns the
// sample x_k for t_k and then advances x_{k+1} = Φ x_k + Γ u(t_k), with the input held over the step.
// Angles are not wrapped here (the controller wraps the error). Configuration is validated by the config
// loader; the core only clamps what could otherwise produce NaN: dt and ω (ThirdOrderFilter), periods
// (SquareWave), waypoint count and dwell (WaypointSchedule). No heap, no exceptions, no OS calls.
#pragma once

#include <array>
#include <cstdint>

#include "core/Types.hpp"
#include "core/reference/ReferenceParams.hpp"
#include "core/reference/ReferenceSample.hpp"
#include "core/reference/SquareWave.hpp"
#include "core/reference/ThirdOrderFilter.hpp"
#include "core/reference/WaypointSchedule.hpp"

namespace auv::core {

class ReferenceGenerator {
 public:
  /// Stores the parameters (clamped as described above), resets time to 0 and puts every filter at rest
  /// at initial_eta (ηd = initial_eta, η̇d = η̈d = 0). An empty waypoint list holds initial_eta.
  /// O(kDof + kMaxWaypoints).
  void init(const ReferenceParams& params, const Vector6& initial_eta);

  /// Returns the sample for timeS(), then advances the filters by one dt with the current input held.
  /// O(kDof) plus O(count) in waypoint mode; no allocation.
  [[nodiscard]] ReferenceSample step();

  /// Switches to hold mode with target eta (params().mode becomes kHold, params().hold_eta = eta).
  /// The filter states are untouched, so ηd, η̇d, η̈d continue smoothly from where they are. O(1).
  void holdAt(const Vector6& eta);

  /// Time of the next sample returned by step() [s].
  [[nodiscard]] Scalar timeS() const { return static_cast<Scalar>(tick_) * params_.dt_s; }

  /// Number of samples returned since init().
  [[nodiscard]] std::uint64_t tick() const { return tick_; }

  /// Parameters in effect: after clamping, and with mode/hold_eta as changed by holdAt().
  [[nodiscard]] const ReferenceParams& params() const { return params_; }

  /// The filter input (square-wave level, hold pose or active waypoint) that the next step() holds
  /// over [timeS(), timeS() + dt) [m, rad]. O(kDof) or O(count).
  [[nodiscard]] Vector6 input() const;

  /// The sample the next step() will return, without advancing. O(kDof).
  [[nodiscard]] ReferenceSample peek() const;

 private:
  ReferenceParams params_{};
  Vector6 initial_eta_ = Vector6::Zero();
  SquareWave square_{};
  WaypointSchedule waypoints_{};
  std::array<ThirdOrderFilter, kDof> filters_{};
  std::uint64_t tick_ = 0;
};

}  // namespace auv::core
