// ReferenceParams.hpp — configuration of the reference generator (docs/reference-trajectory.md §2): a per-DOF
// square wave, hold-position, or a waypoint list, each shaped by the same ≥3rd-order linear low-pass filter.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>

#include "core/Types.hpp"

namespace auv::core {

inline constexpr int kMaxWaypoints = 32;  //!< compile-time capacity of a waypoint list

enum class ReferenceMode : std::uint8_t {
  kHold,        //!< hold a fixed pose (hold_eta)
  kSquareWave,  //!< per-DOF square wave through the filter (the paper's "filtered squared signal")
  kWaypoints,   //!< piecewise-constant targets, each held for its dwell time, through the filter
};

struct SquareWaveParams {
  Vector6 amplitude = Vector6::Zero();        //!< half peak-to-peak [m, rad]
  Vector6 period_s = Vector6::Constant(1.0);  //!< full period [s], > 0
  Vector6 phase_s = Vector6::Zero();          //!< time shift [s]
  Vector6 offset = Vector6::Zero();           //!< level the wave is centred on [m, rad]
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

/// Our default "paper" trajectory: the paper (§5) only says "filtered squared signal with different
/// frequency and amplitude for each particular DOF" and its Figures 3–8 are not legible, so these
/// numbers are ours, chosen for the NPS AUV II (L = 5.3 m, m = 5443 kg, Healey & Lienard 1993):
///
// clang-format off
/// | DOF | amplitude | period | Δu at an edge | peak η̇d  | peak η̈d   | M_ii·η̈d (M_ii: docs/nps-auv-model.md §4) |
/// |-----|-----------|--------|---------------|----------|-----------|------------------------------------------|
/// | x   | 2 m       | 60 s   | 4 m           | 0.54 m/s | 0.23 m/s² | 6023 kg     → 1.39 kN        |
/// | y   | 1.5 m     | 80 s   | 3 m           | 0.41 m/s | 0.17 m/s² | 9640 kg     → 1.67 kN        |
/// | z   | 1 m       | 50 s   | 2 m           | 0.27 m/s | 0.12 m/s² | 23755 kg    → 2.74 kN        |
/// | φ   | 5°        | 40 s   | 10°           | 1.35 °/s | 0.58 °/s² | 4181 kg m²  → 42 N m         |
/// | θ   | 4°        | 70 s   | 8°            | 1.08 °/s | 0.46 °/s² | 50022 kg m² → 0.40 kN m      |
/// | ψ   | 10°       | 90 s   | 20°           | 2.71 °/s | 1.15 °/s² | 20874 kg m² → 0.42 kN m      |
// clang-format on
///
/// Filter: ω = 0.5 rad/s on every DOF (10–90 % rise 8.4 s). For a step Δu through ω³/(s+ω)³ the peaks
/// are |ẏ|max = 2e⁻²·ω·Δu = 0.2707·ω·Δu (at ωt = 2) and |ÿ|max = 0.2306·ω²·Δu (at ωt = 2 − √2), and
/// η⃛d jumps by ω³·Δu at each edge; the figures above are for the full peak-to-peak edge Δu = 2·amplitude
/// (the first edge at t = 0 from rest at the offset is only one amplitude).
/// Why these: every DOF has its own period and amplitude (the paper's wording): no two periods and no
/// two amplitudes of the same unit are equal; pitch gets the smallest angle because a pitch change also
/// moves the hull through heave. The shortest half period (φ, 20 s = 10/ω) lets each edge settle to
/// < 0.3 % before the next one, so the reference shows plateaus like a filtered square wave. Peak
/// speeds stay below the NPS AUV's ≈ 1.5 m/s cruise speed, and the peak inertial forces (mass + added
/// mass, above) are ≤ 2.7 kN, about 5 % of the vehicle's 53.4 kN weight — modest for a 5.4 t vehicle whose
/// paper gain Kv = 220 is small, while still exercising all six DOFs. Angles stay far from the θ = ±90° Euler
/// singularity. Offsets and phases are zero: the square waves are centred on η = 0 (the simulator's start
/// pose); set offset to the start pose for a vehicle that starts elsewhere.
[[nodiscard]] inline ReferenceParams paperSquareWaveDefaults() {
  constexpr Scalar kDegToRad = std::numbers::pi_v<Scalar> / 180.0;
  ReferenceParams p{};
  p.mode = ReferenceMode::kSquareWave;
  // [m m m rad rad rad]
  p.square.amplitude << 2.0, 1.5, 1.0, 5.0 * kDegToRad, 4.0 * kDegToRad, 10.0 * kDegToRad;
  p.square.period_s << 60.0, 80.0, 50.0, 40.0, 70.0, 90.0;  // [s]
  p.square.phase_s = Vector6::Zero();                       // [s]
  p.square.offset = Vector6::Zero();                        // [m, rad]
  p.filter.bandwidth_rad_s = Vector6::Constant(0.5);        // [rad/s]
  p.dt_s = 0.001;                                           // 1 kHz loop
  return p;
}

}  // namespace auv::core
