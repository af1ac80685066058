// ReferenceAllocator.hpp — test-only: ControlAllocator as it was before the dual-simplex scaling and the
// redistribution cache (the former ControlAllocator.hpp/.cpp verbatim, renamed, with the former vertex
// enumeration of ReferenceVertexScaling.hpp), for ControlAllocatorEquivalenceTest.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "ReferenceVertexScaling.hpp"
#include "core/Types.hpp"
#include "core/allocation/AllocationResult.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/Redistribution.hpp"
#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "core/allocation/ThrusterParams.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"
#include "core/allocation/WrenchDirection.hpp"

namespace auv::core::test {

namespace reference_allocator_detail {
constexpr Scalar kResidualTolerance = 1e-9;
constexpr Scalar kTieToleranceRad = 1e-9;
}  // namespace reference_allocator_detail
using reference_allocator_detail::kResidualTolerance;
using reference_allocator_detail::kTieToleranceRad;

class ReferenceAllocator {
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
  int nullity_ = 0;
  int rank_ = 0;
  int iterations_ = 0;
  Scalar length_m_ = 1.0;
  bool initialised_ = false;
};

inline bool ReferenceAllocator::init(const ThrusterLayout& layout, const AllocationParams& params) {
  initialised_ = false;
  if (!layoutValid(layout)) {
    return false;
  }
  if (!std::isfinite(params.dt_s) || params.dt_s <= 0.0 || !std::isfinite(params.characteristic_length_m) ||
      params.characteristic_length_m < 0.0) {
    return false;
  }
  for (int i = 0; i < layout.count; ++i) {
    const Scalar w = params.weights(i);
    if (!std::isfinite(w) || w <= 0.0) {
      return false;
    }
  }
  layout_ = layout;
  params_ = params;
  b_ = buildEffectiveness(layout_);
  enabled_ = firstThrustersMask(layout_.count);
  if (effectivenessRank(b_, enabled_) < kDof) {
    return false;
  }
  iterations_ = std::clamp(params.max_redistribution_iterations, 1, kMaxThrusters);
  length_m_ = params.characteristic_length_m > 0.0 ? params.characteristic_length_m : rmsLeverArm(layout_);
  if (!(length_m_ > 0.0)) {
    length_m_ = 1.0;
  }
  inv_sqrt_w_.setOnes();
  min_n_.setZero();
  max_n_.setZero();
  step_n_.setZero();
  for (int i = 0; i < layout_.count; ++i) {
    const ThrusterParams& t = layout_.thrusters[static_cast<std::size_t>(i)];
    inv_sqrt_w_(i) = 1.0 / std::sqrt(params.weights(i));
    min_n_(i) = minThrust(t);
    max_n_(i) = maxThrust(t);
    step_n_(i) = t.rate_limit_n_per_s * params.dt_s;
  }
  rebuild();
  reset();
  initialised_ = true;
  return true;
}

inline void ReferenceAllocator::rebuild() {
  rank_ = weightedPseudoInverse(b_, inv_sqrt_w_, enabled_, pinv_);
  nullity_ = weightedNullBasis(b_, inv_sqrt_w_, enabled_, pinv_, null_basis_);
}

inline void ReferenceAllocator::setThrusterEnabled(int index, bool enabled) {
  if (!initialised_ || index < 0 || index >= layout_.count) {
    return;
  }
  const ThrusterMask b = ThrusterMask{1U} << static_cast<unsigned>(index);
  const ThrusterMask next = enabled ? (enabled_ | b) : (enabled_ & ~b);
  if (next == enabled_) {
    return;
  }
  enabled_ = next;
  prev_n_(index) = 0.0;
  rebuild();
}

inline void ReferenceAllocator::setDisabledThrusters(ThrusterMask disabled) {
  if (!initialised_) {
    return;
  }
  const ThrusterMask next = firstThrustersMask(layout_.count) & ~disabled;
  if (next == enabled_) {
    return;
  }
  for (int i = 0; i < layout_.count; ++i) {
    if (inMask(enabled_ & ~next, i)) {
      prev_n_(i) = 0.0;  // a thruster taken out restarts from 0 when it comes back
    }
  }
  enabled_ = next;
  rebuild();
}

inline bool ReferenceAllocator::thrusterEnabled(int index) const {
  return initialised_ && index >= 0 && index < layout_.count && inMask(enabled_, index);
}

inline int ReferenceAllocator::activeCount() const {
  int n = 0;
  for (int i = 0; i < kMaxThrusters; ++i) {
    n += inMask(enabled_, i) ? 1 : 0;
  }
  return n;
}

inline void ReferenceAllocator::reset() {
  prev_n_.setZero();
}

inline ThrusterVector ReferenceAllocator::unconstrainedThrust(const Vector6& tau_body) const {
  return pinv_ * tau_body;
}

inline void ReferenceAllocator::thrustBounds(ThrusterVector& lower_n, ThrusterVector& upper_n) const {
  lower_n.setZero();
  upper_n.setZero();
  for (int i = 0; i < layout_.count; ++i) {
    if (!inMask(enabled_, i)) {
      continue;
    }
    lower_n(i) = min_n_(i);
    upper_n(i) = max_n_(i);
    if (step_n_(i) > 0.0) {
      lower_n(i) = std::max(lower_n(i), prev_n_(i) - step_n_(i));
      upper_n(i) = std::min(upper_n(i), prev_n_(i) + step_n_(i));
    }
  }
}

inline Scalar ReferenceAllocator::residual(const Vector6& tau, const ThrusterVector& f) const {
  const Vector6 err = b_ * f - tau;
  return scaledWrenchNorm(err, length_m_);
}

inline AllocationResult ReferenceAllocator::allocate(const Vector6& tau_body) {
  AllocationResult res;
  if (!initialised_) {
    res.faults = kFaultNoThrusters;
    return res;
  }
  ThrusterVector lo;
  ThrusterVector hi;
  thrustBounds(lo, hi);
  ThrusterVector f = ThrusterVector::Zero();
  const bool tau_finite = tau_body.allFinite();
  const Vector6 tau = tau_finite ? tau_body : Vector6::Zero();
  if (enabled_ == 0U) {
    res.faults |= kFaultNoThrusters;
  } else if (!tau_finite) {
    res.faults |= kFaultNonFiniteInput;
    f = clampToBox(ThrusterVector::Zero(), lo, hi);
  } else {
    const Scalar tol = kResidualTolerance * std::max(1.0, scaledWrenchNorm(tau, length_m_));
    const ThrusterVector f_u = pinv_ * tau;
    const bool inside = (f_u.array() >= lo.array()).all() && (f_u.array() <= hi.array()).all();
    if (inside) {
      f = f_u;  // already inside the box: nothing below is needed
      res.method = AllocationMethod::kUnconstrained;
    } else {
      res.saturated = true;
      const Vector6 tau_r = b_ * f_u;
      const ThrusterVector f_rpi = redistribute(b_, inv_sqrt_w_, enabled_, iterations_, tau_r, f_u, lo, hi);
      if (residual(tau_r, f_rpi) <= tol) {
        f = f_rpi;  // met τ_r exactly: the vertex search is skipped
        res.method = AllocationMethod::kRedistributed;
      } else {
        // Candidates: RPI, plain clipping, exact maximal scaling. Smallest direction error wins.
        std::array<ThrusterVector, 3> cand{f_rpi, clampToBox(f_u, lo, hi), ThrusterVector::Zero()};
        const int n_cand =
            test::referenceMaxDirectionPreservingScale(f_u, null_basis_, nullity_, enabled_, lo, hi, cand[2])
                ? 3
                : 2;
        constexpr std::array<AllocationMethod, 3> kCandMethod{
            AllocationMethod::kRedistributedBest, AllocationMethod::kClipped, AllocationMethod::kScaled};
        Scalar best_err = 0.0;
        Scalar best_res = 0.0;
        for (int c = 0; c < n_cand; ++c) {
          const ThrusterVector& fc = cand[static_cast<std::size_t>(c)];
          const Vector6 w = b_ * fc;
          const Scalar err = wrenchDirectionErrorRad(tau, w, length_m_);
          const Scalar rs = scaledWrenchNorm(w - tau, length_m_);  // = residual(tau, fc)
          if (c == 0 || err < best_err - kTieToleranceRad ||
              (err <= best_err + kTieToleranceRad && rs < best_res)) {
            best_err = err;
            best_res = rs;
            f = fc;
            res.method = kCandMethod[static_cast<std::size_t>(c)];
          }
        }
      }
      f = clampToBox(f, lo, hi);  // no limit is ever exceeded, whatever path produced f
    }
    res.achieved = b_ * f;
    if (scaledWrenchNorm(res.achieved - tau, length_m_) > tol) {  // = residual(tau, f)
      res.faults |= kFaultAllocationInfeasible;
    }
  }
  prev_n_ = f;
  res.thrust_n = f;
  for (int i = 0; i < layout_.count; ++i) {
    res.command(i) =
        inMask(enabled_, i) ? thrustToCommand(layout_.thrusters[static_cast<std::size_t>(i)], f(i)) : 0.0;
  }
  if (!tau_finite || enabled_ == 0U) {
    res.achieved = b_ * f;
  }
  res.direction_error_rad = wrenchDirectionErrorRad(tau, res.achieved, length_m_);
  return res;
}

}  // namespace auv::core::test
