// AllocationTypes.hpp — the fixed-size vocabulary the allocation solvers share (ControlAllocator and the
// solvers it chooses between: WeightedPseudoInverse, Redistribution, DirectionPreservingScaling, SpdSolve).
#pragma once

#include "core/Types.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::core {

/// Largest null-space dimension of a rank-6 layout: kMaxThrusters − kDof (disabling thrusters never raises
/// it, since each removed column lowers the rank by at most one).
inline constexpr int kMaxNullity = kMaxThrusters - kDof;
static_assert(kMaxNullity >= 0 && kMaxNullity <= 2,
              "the exact scaling stage enumerates vertices in at most 1 + 2 dimensions");

/// P: body wrench [N, N m] → thrust [N] (rows outside the thruster set are zero).
using PseudoInverse = Eigen::Matrix<Scalar, kMaxThrusters, kDof>;
/// Columns span null(B) over the thruster set: thrust directions [N per unit] that produce no wrench.
using NullBasis = Eigen::Matrix<Scalar, kMaxThrusters, kMaxNullity == 0 ? 1 : kMaxNullity>;

/// True if thruster i is in the set. O(1).
[[nodiscard]] inline bool inMask(ThrusterMask mask, int i) {
  return ((mask >> static_cast<unsigned>(i)) & 1U) != 0U;
}

/// f clamped element-wise into [lo, hi] [N]. O(kMaxThrusters).
[[nodiscard]] inline ThrusterVector clampToBox(const ThrusterVector& f, const ThrusterVector& lo,
                                               const ThrusterVector& hi) {
  return f.cwiseMax(lo).cwiseMin(hi);
}

}  // namespace auv::core
