// DirectionPreservingScaling.hpp — the exact maximal direction-preserving scaling of allocation, a small LP.
// Every f with B f = α τ_r is f = α f_u + N z, N a basis of null(B) over the enabled set (dimension
// k ≤ kMaxNullity = 2, WeightedPseudoInverse.hpp). Maximise α ∈ [0, 1] subject to lo ≤ α f_u + N z ≤ hi.
// The answer is defined by a vertex enumeration: every (1 + k)-subset of the normalised constraint rows is
// solved by Cramer's rule in lexicographic order and the feasible vertex with the largest α (ties within
// 1e-12 → smallest ‖z‖) is kept. α* = 1 means τ_r is attainable (B f = τ_r exactly even where
// redistribution failed); α* < 1 gives α*·τ_r, the longest wrench along τ_r the limits allow
// (docs/allocation.md §3).
//
// Cost and bound: the enumeration is computed without visiting every subset. A dual simplex with Bland's
// rule (≤ C(18, 3) = 816 pivots; warm-started from the previous tick's optimal basis it needs 0 to a few,
// ≤ 6 measured on slowly varying sequences, ≤ 16 cold) finds the optimum and its duals; a certificate built
// from them (DirectionPreservingScaling.cpp) names the few rows R that any vertex near the optimum can use,
// and the enumeration runs over the subsets of R only, which gives the same vertex, bit for bit, as the
// full enumeration. An infeasible box is proved so by a Farkas certificate. Where no certificate can be
// given (more than 14 rows through the optimum, a box at the edge of feasibility, a singular basis) the
// full enumeration runs (≤ 816 3×3 solves), so the result never depends on the path taken. About 5 000
// instructions per saturated BlueROV2 Heavy tick instead of about 72 000 (docs/allocation.md §3.1).
#pragma once

#include <array>
#include <cstdint>

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::core {

/// How the last call found its answer (for tests and profiling; the answer does not depend on it).
enum class ScalingPath : std::uint8_t {
  kNone,        //!< not called yet, or an empty/infeasible constant row returned before any search
  kCertified,   //!< dual simplex + certificate: enumeration over the certified rows only
  kEnumerated,  //!< full vertex enumeration (no certificate)
  kInfeasible,  //!< certified that the enumeration finds nothing (Farkas, or no regular vertex at all)
};

/// Warm start of the dual simplex across ticks: the optimal basis of the previous call. Any content is
/// safe (it is validated and replaced by the default start when unusable); the result never depends on it.
struct ScalingWarmStart {
  std::array<std::int8_t, 3> basis{-1, -1, -1};  //!< constraint-row indices, ≥ 18 for the pinned rows
  ScalingPath last_path = ScalingPath::kNone;
  int last_pivots = 0;         //!< dual-simplex pivots of the last call
  int last_subset_rows = 0;    //!< rows enumerated by the last call (|R|, or all rows)
  bool use_warm_start = true;  //!< false: always start from the default basis (tests, worst-case timing)
};

/// The scaled thrust [N] for f_u (the unconstrained solution of τ_r [N]), null basis columns 0 … nullity−1
/// and the box [lo, hi] [N] over `enabled`, clamped to the box, in f_out. False (f_out untouched) if no α
/// in [0, 1] is feasible (rate windows exclude every multiple of τ_r, α = 0 included). `warm` (optional)
/// carries the optimal basis from one call to the next.
/// Loops: ≤ 2·kMaxThrusters + 2 = 18 constraint rows; ≤ 816 dual-simplex pivots (Bland's rule: no basis
/// twice, C(18, 3) bases), each ≤ 18 row tests; the certificate ≤ 18·18 2-D clips; the enumeration over the
/// certified rows ≤ C(14, 3) = 364 subsets, or over all rows ≤ C(18, 3) = 816 3×3 Cramer solves for k = 2
/// (C(18, 2) = 153 for k = 1, 18 for k = 0), each with a feasibility scan of ≤ 18 + 1 row tests. No heap.
[[nodiscard]] bool maxDirectionPreservingScale(const ThrusterVector& f_u, const NullBasis& null_basis,
                                               int nullity, ThrusterMask enabled, const ThrusterVector& lo,
                                               const ThrusterVector& hi, ThrusterVector& f_out,
                                               ScalingWarmStart* warm = nullptr);

/// The same answer by the full vertex enumeration only (no simplex, no certificate): the reference the
/// fast path is proved against, and the fallback it uses. Same loops bound as above for the enumeration.
[[nodiscard]] bool maxDirectionPreservingScaleEnumerated(const ThrusterVector& f_u,
                                                         const NullBasis& null_basis, int nullity,
                                                         ThrusterMask enabled, const ThrusterVector& lo,
                                                         const ThrusterVector& hi, ThrusterVector& f_out);

}  // namespace auv::core
