// ThrusterParams.hpp — one thruster's geometry, limits and thrust curve, and a layout of up to
// kMaxThrusters of them (docs/allocation.md §2). Geometry only: the solver lives in ControlAllocator.
#pragma once

#include <array>
#include <cstdint>

#include "core/Types.hpp"

namespace auv::core {

enum class ThrustCurveKind : std::uint8_t {
  kQuadratic,  //!< T = k_fwd·s² for c > 0, −k_rev·s² for c < 0, s the deadband-rescaled |c|
               //!< (propeller T = k|n|n, c = n/n_max); see ThrustCurve.cpp
  kT200,       //!< Blue Robotics T200 polynomial, von Benzon et al. 2022 (docs/allocation.md §6),
               //!< monotone envelope (saturates at its peak, s = 0.9717); see ThrustCurve.cpp
};

struct ThrusterParams {
  Vector3 position_m = Vector3::Zero();  //!< thruster location in the body frame (FRD, about CO) [m]
  Vector3 direction = Vector3::UnitX();  //!< unit thrust direction for a positive command (body frame)
  Scalar direction_sign = 1.0;           //!< +1 or −1: propeller handedness / wiring (MOT_n_DIRECTION)
  Scalar max_forward_thrust_n = 0.0;     //!< thrust at command +1 [N], > 0
  Scalar max_reverse_thrust_n = 0.0;     //!< |thrust| at command −1 [N], > 0 (asymmetric)
  Scalar deadband_command = 0.0;         //!< |command| ≤ this gives no thrust [-], in [0, 1)
  Scalar rate_limit_n_per_s = 0.0;       //!< max |dT/dt| [N/s]; 0 = unlimited
  ThrustCurveKind curve = ThrustCurveKind::kQuadratic;
};

struct ThrusterLayout {
  std::array<ThrusterParams, kMaxThrusters> thrusters{};
  int count = 0;  //!< thrusters in use, 1 … kMaxThrusters
};

struct AllocationParams {
  ThrusterVector weights = ThrusterVector::Ones();  //!< W of the weighted pseudo-inverse (cost Σ w_i f_i²)
  int max_redistribution_iterations = kMaxThrusters;  //!< bound of the redistribution loop
  Scalar dt_s = 0.001;                                //!< control period for the rate limit [s]
  /// Lever arm that turns moments into forces for the wrench-direction metric (‖[F; M/L]‖): the angle
  /// between requested and achieved wrench is measured on [X Y Z K/L M/L N/L]. 0 → the RMS distance of the
  /// layout's thrusters from the origin (BlueROV2 Heavy, docs/bluerov2-heavy.md §2.5: 0.230 m). [m]
  Scalar characteristic_length_m = 0.0;
};

}  // namespace auv::core
