// WeightedPseudoInverse.hpp — the unconstrained solver of allocation and its null space: for the thrusters
// in a set (mask) and weights W = diag(w) (cost Σ w_i f_i²),
//   P = W^{-1/2} (B W^{-1/2})⁺   (= W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ at rank 6; the SVD form also gives the least-squares
//                                 minimum-norm solution when failures drop the rank)
// and a basis N of null(B) over the set (every thrust change that produces no wrench). Both are computed at
// init and whenever the thruster set changes; the redistribution stage falls back to P of a free set when
// its fast normal-equation solve refuses (Redistribution.cpp).
#pragma once

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::core {

/// P over the columns in mask; rows outside the mask are zero (to SVD rounding, ~1e-22). inv_sqrt_w =
/// w^{-1/2} per thruster [1/√-]. Returns rank(B over mask) (singular values above
/// kEffectivenessRankTolerance·σ_max). Loops: one fixed 8×8 two-sided Jacobi SVD (EffectivenessSvd,
/// ThrusterEffectiveness.hpp: sweeps of the 28 index pairs until every off-diagonal pair is below
/// 2·eps·max|diagonal| — quadratic convergence, a handful of sweeps; Eigen 3.4 has no sweep cap, so the sweep
/// count is the one loop in allocation bounded by convergence rather than by a constant) and ≤ kDof rank-1
/// updates. No heap.
[[nodiscard]] int weightedPseudoInverse(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                        ThrusterMask mask, PseudoInverse& pinv);

/// Basis of null(B) over mask, built from that set's P (pinv): columns W^{-1/2}·v for the orthonormal
/// eigenvectors v of the projector Π = E − W^{1/2} P B W^{-1/2} (E = diag(mask)) with eigenvalue 1, so
/// Nᵀ W N = I. Returns the nullity k ≤ kMaxNullity (columns ≥ k are zero). Loops: one fixed 8×8 Jacobi SVD
/// (as above) and ≤ kMaxThrusters singular values scanned. No heap.
/// Exact only if b's columns outside mask are zero. ControlAllocator passes its full B (a disabled
/// thruster's column is kept), so with a thruster disabled Π has a non-zero column there, is no projector,
/// and the basis can hold a direction outside null(B) (measured: 7 of 8 BlueROV2 Heavy thrusters → k = 2,
/// not 1). The LP then scales a candidate that is not exactly along τ; the choice stage measures every
/// candidate's real direction error, so limits still hold and the result is never worse than clipping.
/// Left as it was: passing b·E instead would change allocation results after a thruster failure.
[[nodiscard]] int weightedNullBasis(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                    ThrusterMask mask, const PseudoInverse& pinv, NullBasis& basis);

}  // namespace auv::core
