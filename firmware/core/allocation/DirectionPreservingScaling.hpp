// DirectionPreservingScaling.hpp — the exact maximal direction-preserving scaling of allocation, an LP solved
// by vertex enumeration. Every f with B f = α τ_r is f = α f_u + N z, N a basis of null(B) over the enabled
// set (dimension k ≤ kMaxNullity = 2, WeightedPseudoInverse.hpp). Maximise α ∈ [0, 1] subject to
// lo ≤ α f_u + N z ≤ hi. In the (1 + k)-dimensional (α, z) space the optimum is a vertex; every
// (1 + k)-subset of the constraints is solved by Cramer's rule and the feasible vertex with the largest α
// (ties: smallest ‖z‖) is kept. α* = 1 means τ_r is attainable (B f = τ_r exactly even where redistribution
// failed); α* < 1 gives α*·τ_r, the longest wrench along τ_r the limits allow (docs/allocation.md §3).
#pragma once

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::core {

/// The scaled thrust [N] for f_u (the unconstrained solution of τ_r [N]), null basis columns 0 … nullity−1
/// and the box [lo, hi] [N] over `enabled`, clamped to the box, in f_out. False (f_out untouched) if no α
/// in [0, 1] is feasible (rate windows exclude every multiple of τ_r, α = 0 included).
/// Loops: ≤ 2·kMaxThrusters + 2 = 18 constraint rows; the vertex search visits every (1 + k)-subset of them
/// in lexicographic order, ≤ C(18, 3) = 816 3×3 Cramer solves for k = 2 (C(18, 2) = 153 for k = 1, 18 for
/// k = 0); pairs with parallel rows skip their inner loop, a vertex below the best α so far skips the
/// feasibility scan, and each scan is ≤ 18 + 1 row tests. No heap.
[[nodiscard]] bool maxDirectionPreservingScale(const ThrusterVector& f_u, const NullBasis& null_basis,
                                               int nullity, ThrusterMask enabled, const ThrusterVector& lo,
                                               const ThrusterVector& hi, ThrusterVector& f_out);

}  // namespace auv::core
