// ReferenceVertexScaling.hpp — test-only: the exact maximal direction-preserving scaling as it was solved
// before the dual simplex (firmware/core/allocation/DirectionPreservingScaling.cpp), kept verbatim as the
// reference the equivalence test compares with. Every (1 + k)-subset of the ≤ 18 normalised constraint rows
// is solved by Cramer's rule in lexicographic order (≤ C(18, 3) = 816 3×3 solves); the feasible vertex with
// the largest α (ties within 1e-12 → smallest ‖z‖) is kept.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/allocation/AllocationTypes.hpp"

namespace auv::core::test {

namespace reference_detail {

constexpr Scalar kVertexDetMin = 1e-10;  //!< |det| of normalised constraint rows below → skip [-]
constexpr Scalar kVertexFeasTol = 1e-9;  //!< constraint slack allowed at a vertex (normalised) [N]
constexpr Scalar kRowNormMin = 1e-12;    //!< constraint rows shorter than this are constant [-]
constexpr int kLpVars = 3;               //!< α plus up to kMaxNullity null-space coordinates
constexpr int kMaxLpRows = 2 * kMaxThrusters + 2;

using LpRow = Eigen::Matrix<Scalar, 1, kLpVars>;

/// Fixed storage for the constraints a·x ≤ b of the scaling LP, rows normalised to unit length.
struct LpConstraints {
  std::array<Vector3, kMaxLpRows> a{};  //!< unit normals (kLpVars = 3 components)
  std::array<Scalar, kMaxLpRows> b{};
  int rows = 0;
  bool infeasible = false;

  void add(const LpRow& row, Scalar rhs) {
    const Scalar n = row.norm();
    if (n <= kRowNormMin) {
      if (rhs < -kVertexFeasTol) {
        infeasible = true;  // 0 ≤ rhs violated whatever x is
      }
      return;
    }
    if (rows < kMaxLpRows) {
      a[static_cast<std::size_t>(rows)] = row.transpose() / n;
      b[static_cast<std::size_t>(rows)] = rhs / n;
      ++rows;
    }
  }

  /// a·x ≤ b + tol for every row. The row that rejected the previous vertex is tried first (neighbouring
  /// vertices tend to violate the same constraint); the answer does not depend on the order.
  [[nodiscard]] bool satisfied(const Vector3& x) {
    const auto last = static_cast<std::size_t>(last_violated);
    if (last_violated < rows && a[last].dot(x) > b[last] + kVertexFeasTol) {
      return false;
    }
    for (int j = 0; j < rows; ++j) {
      const auto idx = static_cast<std::size_t>(j);
      if (a[idx].dot(x) > b[idx] + kVertexFeasTol) {
        last_violated = j;
        return false;
      }
    }
    return true;
  }

  int last_violated = 0;  //!< row that rejected the last vertex tried
};

}  // namespace reference_detail

inline bool referenceMaxDirectionPreservingScale(const ThrusterVector& f_u, const NullBasis& null_basis,
                                                 int nullity, ThrusterMask enabled, const ThrusterVector& lo,
                                                 const ThrusterVector& hi, ThrusterVector& f_out) {
  const int m = 1 + nullity;  // LP variables: α, z_0 … z_{k−1}
  reference_detail::LpConstraints lp;
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (!inMask(enabled, i)) {
      continue;
    }
    reference_detail::LpRow row = reference_detail::LpRow::Zero();
    row(0) = f_u(i);
    for (int j = 0; j < nullity; ++j) {
      row(1 + j) = null_basis(i, j);
    }
    lp.add(row, hi(i));
    lp.add(-row, -lo(i));
  }
  lp.add(reference_detail::LpRow(1.0, 0.0, 0.0), 1.0);   // α ≤ 1
  lp.add(reference_detail::LpRow(-1.0, 0.0, 0.0), 0.0);  // α ≥ 0
  if (lp.infeasible) {
    return false;
  }
  bool found = false;
  Scalar best_alpha = 0.0;
  Scalar best_z = 0.0;
  Vector3 best_x = Vector3::Zero();
  // Keeps x if it beats the best so far (largest α, ties within 1e-12 → smallest ‖z‖) and is feasible;
  // the feasibility scan (all rows) is only paid for a vertex that would be kept.
  const auto consider = [&](const Vector3& x) {
    const Scalar z_norm = x.tail<2>().norm();
    const bool better =
        !found || x(0) > best_alpha + 1e-12 || (x(0) >= best_alpha - 1e-12 && z_norm < best_z);
    if (!better || !lp.satisfied(x)) {
      return;
    }
    found = true;
    best_alpha = x(0);
    best_z = z_norm;
    best_x = x;
  };
  // Vertex of rows a0, a1, a2 (unit normals; identity rows pin unused variables to 0 when m < 3) by
  // Cramer's rule in cross-product form: det = (a0×a1)·a2, x = (b0·a1×a2 + b1·a2×a0 + b2·a0×a1) / det.
  const auto solve = [&](const Vector3& a0, const Vector3& a1, const Vector3& a2, const Vector3& a01,
                         Scalar b0, Scalar b1, Scalar b2) {
    const Scalar det = a01.dot(a2);
    if (std::abs(det) < reference_detail::kVertexDetMin) {
      return;
    }
    // α alone first (x-components of the cross products): a vertex below the best α cannot be kept.
    const Scalar alpha =
        (b0 * (a1(1) * a2(2) - a1(2) * a2(1)) + b1 * (a2(1) * a0(2) - a2(2) * a0(1)) + b2 * a01(0)) / det;
    if (found && alpha < best_alpha - 1e-12) {
      return;
    }
    const Vector3 x = (b0 * a1.cross(a2) + b1 * a2.cross(a0) + b2 * a01) / det;
    if (x.allFinite()) {
      consider(x);
    }
  };
  const Vector3 e1 = Vector3::UnitY();
  const Vector3 e2 = Vector3::UnitZ();
  // All m-subsets of the rows in lexicographic order; m ≤ 3 and rows ≤ 18 bound this at C(18, 3) = 816.
  for (int c0 = 0; c0 < lp.rows; ++c0) {
    const auto i0 = static_cast<std::size_t>(c0);
    const Vector3& a0 = lp.a[i0];
    if (m == 1) {
      solve(a0, e1, e2, a0.cross(e1), lp.b[i0], 0.0, 0.0);
      continue;
    }
    for (int c1 = c0 + 1; c1 < lp.rows; ++c1) {
      const auto i1 = static_cast<std::size_t>(c1);
      const Vector3& a1 = lp.a[i1];
      const Vector3 a01 = a0.cross(a1);
      if (m == 2) {
        solve(a0, a1, e2, a01, lp.b[i0], lp.b[i1], 0.0);
        continue;
      }
      // |det| ≤ ‖a0×a1‖·‖a2‖ = ‖a0×a1‖ for unit rows: no third row can make a usable vertex.
      if (a01.norm() < reference_detail::kVertexDetMin) {
        continue;
      }
      for (int c2 = c1 + 1; c2 < lp.rows; ++c2) {
        const auto i2 = static_cast<std::size_t>(c2);
        solve(a0, a1, lp.a[i2], a01, lp.b[i0], lp.b[i1], lp.b[i2]);
      }
    }
  }
  if (!found) {
    return false;
  }
  ThrusterVector f = std::clamp(best_x(0), 0.0, 1.0) * f_u;
  for (int j = 0; j < nullity; ++j) {
    f += best_x(1 + j) * null_basis.col(j);
  }
  f_out = clampToBox(f, lo, hi);
  return true;
}

}  // namespace auv::core::test
