// Redistribution.hpp — the redistributed pseudo-inverse (RPI) stage of allocation: clamp every free thruster
// outside its box to the violated bound, take it out of the free set, re-solve the remaining wrench with the
// weighted pseudo-inverse of the free columns, repeat. Cheap and exact whenever it meets the wrench;
// ControlAllocator falls back to DirectionPreservingScaling when it does not.
#pragma once

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::core {

/// 1/cond bound of the normal-equation solve in weightedFreeSolve: below it the SVD decides [-].
inline constexpr Scalar kFastSolveMinInvCond = 1e-6;

/// Weighted minimum-norm least-squares f [N] over the free set for B f = r [N, N m] (entries outside the
/// set 0), i.e. P_free·r. In the scaled columns B_s = B_free W^{-1/2} (f = W^{-1/2} y), well-conditioned
/// free sets are solved through a normal matrix by Cholesky (conditionedSpdSolve, SpdSolve.hpp) instead of
/// the 8×8 SVD — the same P in exact arithmetic:
///   ≥ 6 free columns (rank 6): G = B_s B_sᵀ (6×6), y = B_sᵀ G⁻¹ r;
///   < 6 free columns (full column rank): H = B_sᵀ B_s (free block of an 8×8, identity elsewhere),
///   y = H⁻¹ B_sᵀ r.
/// Accepted only if 1/(‖M⁻¹‖_F·tr M) (≤ λ_min/λ_max of the normal matrix M) exceeds kFastSolveMinInvCond, so
/// the squared conditioning costs at most ~1e6·eps relative and the SVD's rank decision (σ ratio 1e-9) could
/// not differ; otherwise (near-singular or rank-deficient free sets) weightedPseudoInverse of the free set.
/// Loops: ≤ kMaxThrusters per pass over the thrusters, one Cholesky (≤ 8³ steps), else one 8×8 Jacobi SVD
/// (WeightedPseudoInverse.hpp). No heap.
[[nodiscard]] ThrusterVector weightedFreeSolve(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                               ThrusterMask free, const Vector6& r);

/// RPI for wrench tau [N, N m] from the unconstrained solution f_u [N] inside the box [lo, hi] [N], starting
/// with every thruster of `enabled` free. Returns the last iterate clamped to the box (it meets tau only if
/// no clamp was needed at the end; the caller checks the residual).
/// Loops: ≤ iterations passes (ControlAllocator clamps it to [1, kMaxThrusters]; a pass that fixes nobody
/// ends the loop, and each other pass fixes ≥ 1 of ≤ kMaxThrusters thrusters, so ≤ kMaxThrusters passes do
/// real work), each one weightedFreeSolve. No heap.
[[nodiscard]] ThrusterVector redistribute(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                          ThrusterMask enabled, int iterations, const Vector6& tau,
                                          const ThrusterVector& f_u, const ThrusterVector& lo,
                                          const ThrusterVector& hi);

/// The RPI passes of redistribute() with the free-set solve supplied: solve(free, r) must return
/// weightedFreeSolve(b, ·, free, r) (redistribute() calls it; RedistributionCache serves it from its
/// factorisations). One loop for both, so they cannot drift apart. Bounds as redistribute().
template <typename FreeSolve>
[[nodiscard]] ThrusterVector redistributeWith(const EffectivenessMatrix& b, ThrusterMask enabled,
                                              int iterations, const Vector6& tau, const ThrusterVector& f_u,
                                              const ThrusterVector& lo, const ThrusterVector& hi,
                                              FreeSolve&& solve) {
  ThrusterVector f = f_u;
  ThrusterVector fixed = ThrusterVector::Zero();
  ThrusterMask free = enabled;
  for (int it = 0; it < iterations; ++it) {
    bool violated = false;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (!inMask(free, i)) {
        continue;
      }
      if (f(i) > hi(i) || f(i) < lo(i)) {
        fixed(i) = f(i) > hi(i) ? hi(i) : lo(i);
        free &= ~(ThrusterMask{1U} << static_cast<unsigned>(i));
        violated = true;
      }
    }
    if (!violated) {
      break;  // f = fixed entries + free solution, all inside the box
    }
    if (free == 0U) {
      f = fixed;
      break;
    }
    const Vector6 r = tau - b * fixed;
    f = fixed + solve(free, r);
  }
  return clampToBox(f, lo, hi);
}

}  // namespace auv::core
