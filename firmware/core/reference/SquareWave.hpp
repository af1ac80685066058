// SquareWave.hpp — the unfiltered per-DOF square wave of the paper's "filtered squared signal with
// different frequency and amplitude for each DOF" (paper §5, docs/reference-trajectory.md §2); the filter
// input in kSquareWave.
//
// level_i(t) = offset_i + amplitude_i · s((t + phase_s_i) / period_i), with the unit wave
//   s(c) = +1 for frac(c) ∈ [0, ½),  −1 for frac(c) ∈ [½, 1),   frac(c) = c − ⌊c⌋.
// This is sign(sin(2π c)) everywhere except exactly on an edge, where sin = 0: there the wave already
// takes its next value (right-continuous, as a zero-order hold sees it). So at t = 0 with zero phase the
// level is offset + amplitude (sign(0) = +1 at the rising edge), and exactly at a falling edge it is
// offset − amplitude. Using frac() instead of sin() also makes the edges land where they should in
// floating point (sin(π) ≈ 1.2e-16 ≠ 0). Amplitude 0 gives the constant offset.
#pragma once

#include "core/Types.hpp"
#include "core/reference/ReferenceParams.hpp"

namespace auv::core {

/// A period ≤ 0 (or NaN) is clamped up to this (config validation is the loader's job; the core only
/// guarantees finite output). [s]
inline constexpr Scalar kMinSquareWavePeriod_s = 1e-3;

class SquareWave {
 public:
  /// Stores the parameters, periods clamped to ≥ kMinSquareWavePeriod_s. O(kDof).
  void init(const SquareWaveParams& params);

  /// Levels of all six DOFs at time t [m, rad]. O(kDof), no loops beyond the DOF count.
  [[nodiscard]] Vector6 level(Scalar t_s) const;

  /// Parameters in effect (periods clamped).
  [[nodiscard]] const SquareWaveParams& params() const { return params_; }

  /// The unit wave s(c) of the header comment: +1 on [0, ½) of each cycle, −1 on [½, 1). O(1).
  [[nodiscard]] static Scalar unitWave(Scalar cycles);

 private:
  SquareWaveParams params_{};
};

}  // namespace auv::core
