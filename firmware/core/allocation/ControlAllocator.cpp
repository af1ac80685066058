// ControlAllocator.cpp — weighted pseudo-inverse allocation with redistribution and exact
// direction-preserving scaling. This file holds the choice between the solvers; each solver is in its own
// file (WeightedPseudoInverse, Redistribution, DirectionPreservingScaling, SpdSolve). Algorithm of
// allocate(τ), every loop bounded, all storage fixed-size (docs/allocation.md §3):
//
//  0. Box per thruster: [lo, hi] = [minThrust, maxThrust] ∩ [f_prev − rate·dt, f_prev + rate·dt]
//     (rate 0 = no window); disabled thrusters [0, 0].
//  1. Unconstrained: f_u = P τ, P the weighted pseudo-inverse over the enabled set
//  (WeightedPseudoInverse.hpp),
//     precomputed at init and whenever the enabled set changes. τ_r = B f_u (= τ when τ is in the range of
//     B). f_u inside the box → done (exact, the weighted minimum-norm optimum).
//  2. Redistributed pseudo-inverse (Redistribution.hpp, ≤ max_redistribution_iterations ≤ kMaxThrusters
//     passes; RedistributionCache keeps each free set's factorisation between ticks, same bits). Result
//     clamped to the box. If it meets τ_r (scaled residual ≤ 1e-9·max(1, ‖Sτ‖)) → done
//     (exact), without the LP below.
//  3. Exact maximal direction-preserving scaling (DirectionPreservingScaling.hpp: the LP vertex search's
//     answer, found by a dual simplex warm-started from the previous tick's optimal basis and certified, the
//     full ≤ 816-solve search only where no certificate can be given): α*·τ_r with the largest α* ∈ [0, 1]
//     the box allows. Infeasible (rate windows exclude every multiple of τ_r, e.g. α = 0) → no candidate.
//  4. Choice (only when 2 did not meet τ): among {RPI result, scaled result (if any), plain clipping
//     clamp(f_u)} take the smallest direction error (WrenchDirection metric, moments divided by the
//     characteristic length), ties (≤ 1e-9 rad) broken by the smaller scaled residual. Clipping is a
//     candidate, so the result is never worse than clipping by that metric; the scaled candidate has zero
//     error whenever α* > 0, so it wins whenever clipping distorts.
// Deadband: the thrust curve is continuous through the deadband (ThrustCurve.cpp), so every thrust in the
// box has a command; nothing is dropped and `achieved` = B·thrust exactly. Non-finite τ → thrust pulled
// towards 0 as fast as the rate window allows, kFaultNonFiniteInput.
#include "core/allocation/ControlAllocator.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/allocation/DirectionPreservingScaling.hpp"
#include "core/allocation/Redistribution.hpp"
#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"
#include "core/allocation/WrenchDirection.hpp"

namespace auv::core {
namespace {

constexpr Scalar kResidualTolerance = 1e-9;  //!< wrench met: scaled residual ≤ this·max(1, ‖Sτ‖) [-]
constexpr Scalar kTieToleranceRad = 1e-9;    //!< direction errors this close count as equal [rad]

}  // namespace

bool ControlAllocator::init(const ThrusterLayout& layout, const AllocationParams& params) {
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

void ControlAllocator::rebuild() {
  rank_ = weightedPseudoInverse(b_, inv_sqrt_w_, enabled_, pinv_);
  nullity_ = weightedNullBasis(b_, inv_sqrt_w_, enabled_, pinv_, null_basis_);
  scaling_warm_.basis = {-1, -1, -1};  // another LP: the next scaling starts from its default basis
  rpi_cache_.clear();                  // B or the weights may have changed (init), or the enabled set
}

void ControlAllocator::setThrusterEnabled(int index, bool enabled) {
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

void ControlAllocator::setDisabledThrusters(ThrusterMask disabled) {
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

bool ControlAllocator::thrusterEnabled(int index) const {
  return initialised_ && index >= 0 && index < layout_.count && inMask(enabled_, index);
}

int ControlAllocator::activeCount() const {
  int n = 0;
  for (int i = 0; i < kMaxThrusters; ++i) {
    n += inMask(enabled_, i) ? 1 : 0;
  }
  return n;
}

void ControlAllocator::reset() {
  prev_n_.setZero();
}

ThrusterVector ControlAllocator::unconstrainedThrust(const Vector6& tau_body) const {
  return pinv_ * tau_body;
}

void ControlAllocator::thrustBounds(ThrusterVector& lower_n, ThrusterVector& upper_n) const {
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

Scalar ControlAllocator::residual(const Vector6& tau, const ThrusterVector& f) const {
  const Vector6 err = b_ * f - tau;
  return scaledWrenchNorm(err, length_m_);
}

AllocationResult ControlAllocator::allocate(const Vector6& tau_body) {
  AllocationResult res;
  if (!initialised_) {
    res.faults = kFaultNoThrusters;
    return res;
  }
  ThrusterVector lo;
  ThrusterVector hi;
  thrustBounds(lo, hi);
  ThrusterVector f = ThrusterVector::Zero();
  // The chosen candidate's B·f, direction error and residual, when the choice below computed them: every
  // candidate is already inside the box, so the final clamp leaves f's bits alone and recomputing them
  // would give the same values.
  bool chosen_known = false;
  Vector6 chosen_w = Vector6::Zero();
  Scalar chosen_err = 0.0;
  Scalar chosen_res = 0.0;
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
      const ThrusterVector f_rpi =
          rpi_cache_.redistribute(b_, inv_sqrt_w_, enabled_, iterations_, tau_r, f_u, lo, hi);
      if (residual(tau_r, f_rpi) <= tol) {
        f = f_rpi;  // met τ_r exactly: the vertex search is skipped
        res.method = AllocationMethod::kRedistributed;
      } else {
        // Candidates: RPI, plain clipping, exact maximal scaling. Smallest direction error wins.
        std::array<ThrusterVector, 3> cand{f_rpi, clampToBox(f_u, lo, hi), ThrusterVector::Zero()};
        const int n_cand =
            maxDirectionPreservingScale(f_u, null_basis_, nullity_, enabled_, lo, hi, cand[2], &scaling_warm_)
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
            chosen_w = w;
          }
        }
        chosen_known = true;
        chosen_err = best_err;
        chosen_res = best_res;
      }
      f = clampToBox(f, lo, hi);  // no limit is ever exceeded, whatever path produced f
    }
    res.achieved = chosen_known ? chosen_w : Vector6(b_ * f);
    const Scalar res_norm = chosen_known ? chosen_res : scaledWrenchNorm(res.achieved - tau, length_m_);
    if (res_norm > tol) {  // = residual(tau, f)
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
  res.direction_error_rad = chosen_known ? chosen_err : wrenchDirectionErrorRad(tau, res.achieved, length_m_);
  return res;
}

}  // namespace auv::core
