// ReferenceParams.hpp — configuration of the reference generator (SPEC §2.2): a per-DOF square wave,
// hold-position, or a waypoint list, each shaped by the same ≥3rd-order linear low-pass filter.
#pragma once

#include <array>
#include <cstdint>

#include "core/Types.hpp"

namespace auv::core {

inline constexpr int kMaxWaypoints = 32;  //!< compile-time capacity of a waypoint list

enum class ReferenceMode : std::uint8_t {
  kHold,        //!< hold a fixed pose (hold_eta)
  kSquareWave,  //!< per-DOF square wave through the filter (the paper's "filtered squared signal")
  kWaypoints,   //!< piecewise-constant targets, each held for its dwell time, through the filter
};

struct SquareWaveParams {
  Vector6 amplitude = Vector6::Zero();     //!< half peak-to-peak [m, rad]
  Vector6 period_s = Vector6::Constant(1.0);  //!< full period [s], > 0
  Vector6 phase_s = Vector6::Zero();       //!< time shift [s]
  Vector6 offset = Vector6::Zero();        //!< level the wave is centred on [m, rad]
};

struct Waypoint {
  Vector6 eta = Vector6::Zero();  //!< target pose [m, rad]
  Scalar dwell_s = 0.0;           //!< how long this target is the filter input [s], > 0
};

struct WaypointListParams {
  std::array<Waypoint, kMaxWaypoints> points{};
  int count = 0;      //!< number of valid entries in points
  bool loop = false;  //!< start again after the last point (else hold the last one)
};

struct ReferenceFilterParams {
  /// Natural frequency of the critically damped 3rd-order filter per DOF [rad/s], > 0.
  /// H(s) = ω³ / (s + ω)³ : unit DC gain, no overshoot.
  Vector6 bandwidth_rad_s = Vector6::Constant(1.0);
};

struct ReferenceParams {
  ReferenceMode mode = ReferenceMode::kHold;
  Vector6 hold_eta = Vector6::Zero();  //!< [m, rad]
  SquareWaveParams square{};
  WaypointListParams waypoints{};
  ReferenceFilterParams filter{};
  Scalar dt_s = 0.001;  //!< step of the generator = control period [s]
};

}  // namespace auv::core
