// ThrusterEffectiveness.hpp — the geometry half of allocation (docs/allocation.md §2): thruster positions and
// unit directions in the body frame → effectiveness matrix B (wrench = B · thrust), and its rank over a
// subset of thrusters. Kept apart from the solver (ControlAllocator) like PX4's ActuatorEffectiveness.
#pragma once

#include <Eigen/SVD>
#include <cstdint>

#include "core/Types.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::core {

/// Bit i set ⇔ thruster i takes part. kMaxThrusters ≤ 32 (static_assert in the .cpp).
using ThrusterMask = std::uint32_t;

/// Mask with the first `count` bits set (count clamped to [0, kMaxThrusters]). O(1).
[[nodiscard]] ThrusterMask firstThrustersMask(int count);

/// Column i = [d_i; r_i × d_i] for i < layout.count (d_i = direction, r_i = position_m; thrust along d_i
/// [N] → [X Y Z] [N] and [K M N] [N m]); columns ≥ count are zero. direction_sign is not part of B: it acts
/// in the thrust curve (B maps thrust along `direction`). O(kMaxThrusters).
[[nodiscard]] EffectivenessMatrix buildEffectiveness(const ThrusterLayout& layout);

/// Every SVD of B in the core (rank here, pseudo-inverse in ControlAllocator) decomposes B zero-padded to
/// a square 8×8 ([B; 0], two zero rows) with Eigen::NoQRPreconditioner: pure two-sided Jacobi rotations on
/// fixed-size storage. Why not JacobiSVD<6×8> directly: a non-square JacobiSVD first runs a QR
/// preconditioner whose block-Householder update reaches Eigen's level-3 product kernel
/// (product_triangular_matrix_matrix), and that kernel's blocking workspace falls back to malloc/free when
/// the block does not fit its stack limit — a heap reference in the core that the bare-metal image's link
/// fence rejects (docs/m7-image.md). The host never took that branch at run time (NoHeapTest), but the
/// reference was linked in. The padded matrix has the same non-zero singular values and, for them, the same
/// singular vectors (U's first six rows, V); the two extra singular values are 0 to rounding (~1e-34, far
/// below the rank threshold) and sort last.
/// Rounding differs from the 6×8 decomposition by a few ulps (different rotation sequence).
using SquareEffectivenessMatrix = Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>;
using EffectivenessSvd = Eigen::JacobiSVD<SquareEffectivenessMatrix, Eigen::NoQRPreconditioner>;
static_assert(kMaxThrusters >= kDof, "B is padded with rows to a square kMaxThrusters × kMaxThrusters");

/// [B; 0]: B (6×8) on top of kMaxThrusters − kDof zero rows. O(1).
[[nodiscard]] inline SquareEffectivenessMatrix padToSquare(const EffectivenessMatrix& b) {
  SquareEffectivenessMatrix s = SquareEffectivenessMatrix::Zero();
  s.topRows<kDof>() = b;
  return s;
}

/// Rank of B restricted to the columns in `mask`, by the fixed-size square Jacobi SVD above (no heap) with
/// relative singular-value threshold kEffectivenessRankTolerance. O(1) (fixed 8×8 decomposition).
[[nodiscard]] int effectivenessRank(const EffectivenessMatrix& b, ThrusterMask mask);

/// Singular values below this fraction of the largest one count as zero [-].
inline constexpr Scalar kEffectivenessRankTolerance = 1e-9;

/// Geometry check: 1 ≤ count ≤ kMaxThrusters, finite positions, ‖direction‖ = 1 within 1e-6, and every used
/// thruster's curve valid (thrustCurveValid). O(kMaxThrusters).
[[nodiscard]] bool layoutValid(const ThrusterLayout& layout);

/// RMS distance of the used thrusters from the origin [m] (0 for an empty layout). O(kMaxThrusters).
[[nodiscard]] Scalar rmsLeverArm(const ThrusterLayout& layout);

}  // namespace auv::core
