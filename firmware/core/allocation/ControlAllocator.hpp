// ControlAllocator.hpp — the solver half of thruster allocation (docs/allocation.md §3): body wrench τ →
// per-thruster thrust within asymmetric and rate limits → ESC commands. Geometry comes from
// ThrusterEffectiveness, curves from ThrustCurve; the solvers are one per file (WeightedPseudoInverse,
// Redistribution, DirectionPreservingScaling, SpdSolve) and this class holds their state and the choice
// between them. Fixed-size, no heap, bounded loops; the algorithm is described in the .cpp.
#pragma once

#include <cstdint>

#include "core/Types.hpp"
#include "core/allocation/AllocationResult.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/DirectionPreservingScaling.hpp"
#include "core/allocation/RedistributionCache.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::core {

class ControlAllocator {
 public:
  using PseudoInverse = ::auv::core::PseudoInverse;
  using NullBasis = ::auv::core::NullBasis;

  /// Validates layout (layoutValid) and params (weights finite > 0, dt > 0, characteristic length ≥ 0),
  /// builds B, enables all thrusters, clears the rate memory. false (allocator unusable) if anything is
  /// invalid or rank(B) < 6. Not real-time (fixed-size SVD/eigen decompositions, still no heap).
  [[nodiscard]] bool init(const ThrusterLayout& layout, const AllocationParams& params);

  /// One tick: bounded, no heap. Never exceeds [minThrust, maxThrust] nor the rate window.
  [[nodiscard]] AllocationResult allocate(const Vector6& tau_body);

  /// Run-time failure handling: rebuilds the pseudo-inverse and null basis for the changed enabled set in
  /// fixed storage (no heap). A disabled thruster gets thrust 0 and command 0 at once (rate limit not
  /// applied to a failed unit) and restarts from 0 when re-enabled. Out-of-range index: ignored.
  void setThrusterEnabled(int index, bool enabled);
  /// The same for a whole set (e.g. an ESC fault report): bit i set = thruster i out, cleared = in. One
  /// rebuild when the set changes, none otherwise; bits beyond the layout are ignored.
  void setDisabledThrusters(ThrusterMask disabled);
  [[nodiscard]] bool thrusterEnabled(int index) const;

  [[nodiscard]] const EffectivenessMatrix& effectiveness() const { return b_; }
  [[nodiscard]] int activeCount() const;
  [[nodiscard]] int activeRank() const { return rank_; }  //!< rank of B over the enabled thrusters
  [[nodiscard]] bool initialised() const { return initialised_; }

  /// Clears the rate-limit memory (previous thrust := 0).
  void reset();

  /// Weighted minimum-norm solution f = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹τ over the enabled set, no limits (least-squares
  /// minimum-norm if the enabled set has rank < 6). O(1).
  [[nodiscard]] ThrusterVector unconstrainedThrust(const Vector6& tau_body) const;

  /// Limits that apply to the next allocate(): asymmetric range ∩ rate window around the previous thrust;
  /// [0, 0] for disabled thrusters and unused slots. [N]
  void thrustBounds(ThrusterVector& lower_n, ThrusterVector& upper_n) const;

  /// Lever arm used by the direction metric (AllocationParams::characteristic_length_m or the RMS lever
  /// arm of the layout). [m]
  [[nodiscard]] Scalar characteristicLength() const { return length_m_; }

 private:
  /// P and the null basis for the current enabled set (WeightedPseudoInverse.hpp).
  void rebuild();
  [[nodiscard]] Scalar residual(const Vector6& tau, const ThrusterVector& f) const;

  ThrusterLayout layout_{};
  AllocationParams params_{};
  EffectivenessMatrix b_ = EffectivenessMatrix::Zero();
  PseudoInverse pinv_ = PseudoInverse::Zero();
  NullBasis null_basis_ = NullBasis::Zero();
  ThrusterVector inv_sqrt_w_ = ThrusterVector::Ones();
  ThrusterVector min_n_ = ThrusterVector::Zero();   //!< static lower limit along direction [N]
  ThrusterVector max_n_ = ThrusterVector::Zero();   //!< static upper limit along direction [N]
  ThrusterVector step_n_ = ThrusterVector::Zero();  //!< rate·dt per tick, 0 = unlimited [N]
  ThrusterVector prev_n_ = ThrusterVector::Zero();  //!< rate-limit memory [N]
  ThrusterMask enabled_ = 0U;
  ScalingWarmStart scaling_warm_{};  //!< optimal LP basis of the last scaling (speed only, not the result)
  RedistributionCache rpi_cache_{};  //!< free-set factorisations of the redistribution (speed only)
  int nullity_ = 0;
  int rank_ = 0;
  int iterations_ = 0;
  Scalar length_m_ = 1.0;
  bool initialised_ = false;
};

}  // namespace auv::core
