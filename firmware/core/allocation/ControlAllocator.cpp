// ControlAllocator.cpp — weighted pseudo-inverse allocation with redistribution and exact
// direction-preserving scaling. Algorithm of allocate(τ), every loop bounded, all storage fixed-size:
//
//  0. Box per thruster: [lo, hi] = [minThrust, maxThrust] ∩ [f_prev − rate·dt, f_prev + rate·dt]
//     (rate 0 = no window); disabled thrusters [0, 0].
//  1. Unconstrained: f_u = P τ, P = W^{-1/2}(B W^{-1/2})⁺ (= W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ at rank 6; the SVD form also
//     gives the least-squares minimum-norm solution when failures drop the rank), precomputed at init and
//     whenever the enabled set changes. τ_r = B f_u (= τ when τ is in the range of B).
//     f_u inside the box → done (exact, the weighted minimum-norm optimum).
//  2. Redistributed pseudo-inverse (RPI, ≤ max_redistribution_iterations ≤ kMaxThrusters passes): clamp
//     every free thruster outside its box to the violated bound, remove it from the free set, re-solve the
//     residual τ_r − B f_fixed with the weighted pseudo-inverse of the free columns, repeat (freeSolve:
//     Cholesky of the 6×6 or ≤ 5×5 normal matrix when it is well-conditioned, else the fixed 6×8 SVD).
//     Result clamped to the box. If it meets τ_r (scaled residual ≤ 1e-9·max(1, ‖Sτ‖)) → done (exact),
//     without the LP below.
//  3. Exact maximal direction-preserving scaling (an LP, solved exactly): every f with B f = α τ_r is
//     f = α f_u + N z, N a basis of null(B) over the enabled set (dimension k ≤ kMaxNullity = 2). Maximise
//     α ∈ [0, 1] subject to lo ≤ α f_u + N z ≤ hi. In the (1 + k)-dimensional (α, z) space the optimum is a
//     vertex; we enumerate all (1+k)-subsets of the ≤ 2·8 + 2 constraints (≤ C(18, 3) = 816 3×3 solves
//     by Cramer's rule; pairs with parallel rows skip their inner loop, a vertex below the best α so far
//     skips the feasibility scan), keep the feasible vertex with the largest α (ties: smallest ‖z‖). α* = 1
//     means τ_r is attainable and this gives B f = τ_r exactly even where RPI failed; α* < 1 gives α*·τ_r,
//     the longest wrench along τ_r the limits allow (what ArduPilot #34439 asks for). Infeasible (rate
//     windows exclude every multiple of τ_r, e.g. α = 0) → no candidate.
//  4. Choice (only when 2 did not meet τ): among {RPI result, scaled result (if any), plain clipping
//     clamp(f_u)} take the smallest direction error (WrenchDirection metric, moments divided by the
//     characteristic length), ties (≤ 1e-9 rad) broken by the smaller scaled residual. Clipping is a
//     candidate, so the result is never worse than clipping by that metric; the scaled candidate has zero
//     error whenever α* > 0, so it wins whenever clipping distorts.
// Deadband: the thrust curve is continuous through the deadband (ThrustCurve.cpp), so every thrust in the
// box has a command; nothing is dropped and `achieved` = B·thrust exactly. Non-finite τ → thrust pulled
// towards 0 as fast as the rate window allows, kFaultNonFiniteInput.
#include "core/allocation/ControlAllocator.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/allocation/ThrustCurve.hpp"
#include "core/allocation/WrenchDirection.hpp"

namespace auv::core {
namespace {

constexpr Scalar kResidualTolerance = 1e-9;  //!< wrench met: scaled residual ≤ this·max(1, ‖Sτ‖) [-]
constexpr Scalar kTieToleranceRad = 1e-9;    //!< direction errors this close count as equal [rad]
constexpr Scalar kVertexDetMin = 1e-10;      //!< |det| of normalised constraint rows below → skip [-]
constexpr Scalar kVertexFeasTol = 1e-9;      //!< constraint slack allowed at a vertex (normalised) [N]
constexpr Scalar kFastSolveMinInvCond = 1e-6;  //!< normal-equation solve only above this 1/cond(G) [-]
constexpr Scalar kRowNormMin = 1e-12;          //!< constraint rows shorter than this are constant [-]
constexpr int kLpVars = 3;                     //!< α plus up to kMaxNullity null-space coordinates
constexpr int kMaxLpRows = 2 * kMaxThrusters + 2;

using LpRow = Eigen::Matrix<Scalar, 1, kLpVars>;
using Matrix8 = Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>;

bool bit(ThrusterMask mask, int i) {
  return ((mask >> static_cast<unsigned>(i)) & 1U) != 0U;
}

ThrusterVector clampToBox(const ThrusterVector& f, const ThrusterVector& lo, const ThrusterVector& hi) {
  return f.cwiseMax(lo).cwiseMin(hi);
}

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

/// Solves M x = rhs for symmetric positive definite M by Cholesky M = L Lᵀ (no pivoting: backward stable
/// for SPD; N ≤ 8, O(N³) flops, bounded loops). `pad` trailing-decoupled unit diagonal entries of M do not
/// belong to the system proper. Refuses (false) unless the proper block satisfies
/// λ_min/λ_max ≥ 1/(‖L⁻¹‖_F²·tr M) > min_inv_cond (λ_min = 1/‖L⁻¹‖₂² ≥ 1/‖L⁻¹‖_F², λ_max ≤ tr M).
template <int N>
bool conditionedSpdSolve(const Eigen::Matrix<Scalar, N, N>& m, const Eigen::Matrix<Scalar, N, 1>& rhs,
                         Scalar proper_trace, int pad, Scalar min_inv_cond, Eigen::Matrix<Scalar, N, 1>& x) {
  Eigen::Matrix<Scalar, N, N> l = Eigen::Matrix<Scalar, N, N>::Zero();
  for (int j = 0; j < N; ++j) {
    Scalar d = m(j, j);
    for (int k = 0; k < j; ++k) {
      d -= l(j, k) * l(j, k);
    }
    if (!(d > 0.0)) {
      return false;  // not positive definite (or NaN)
    }
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      Scalar v = m(i, j);
      for (int k = 0; k < j; ++k) {
        v -= l(i, k) * l(j, k);
      }
      l(i, j) = v / l(j, j);
    }
  }
  // ‖L⁻¹‖_F² column by column (L⁻¹ lower triangular).
  Scalar inv_norm2 = 0.0;
  for (int j = 0; j < N; ++j) {
    Eigen::Matrix<Scalar, N, 1> col = Eigen::Matrix<Scalar, N, 1>::Zero();
    col(j) = 1.0 / l(j, j);
    for (int i = j + 1; i < N; ++i) {
      Scalar v = 0.0;
      for (int k = j; k < i; ++k) {
        v -= l(i, k) * col(k);
      }
      col(i) = v / l(i, i);
    }
    inv_norm2 += col.squaredNorm();
  }
  inv_norm2 -= static_cast<Scalar>(pad);  // the decoupled unit pivots contribute exactly 1 each
  if (!std::isfinite(inv_norm2) || !(inv_norm2 * proper_trace * min_inv_cond < 1.0)) {
    return false;
  }
  Eigen::Matrix<Scalar, N, 1> z = rhs;  // L z = rhs, then Lᵀ x = z
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < i; ++k) {
      z(i) -= l(i, k) * z(k);
    }
    z(i) /= l(i, i);
  }
  for (int i = N - 1; i >= 0; --i) {
    for (int k = i + 1; k < N; ++k) {
      z(i) -= l(k, i) * z(k);
    }
    z(i) /= l(i, i);
  }
  x = z;
  return x.allFinite();
}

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

void ControlAllocator::weightedPseudoInverse(ThrusterMask mask, PseudoInverse& pinv, int* rank) const {
  EffectivenessMatrix bs = EffectivenessMatrix::Zero();  // B W^{-1/2} over the masked columns
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (bit(mask, i)) {
      bs.col(i) = b_.col(i) * inv_sqrt_w_(i);
    }
  }
  // Square Jacobi SVD of [B W^{-1/2}; 0] (EffectivenessSvd in ThrusterEffectiveness.hpp): a 6×8 JacobiSVD's
  // QR preconditioner links Eigen's blocked triangular product and its malloc/free fallback, which the
  // bare-metal image forbids (docs/m7-image.md). For σ_i > 0, u_i = [B W^{-1/2}; 0] v_i / σ_i has zero last
  // two rows, so the top kDof rows of U's first kDof columns are the 6×8 decomposition's U; P is unchanged
  // in exact arithmetic (rounding: a few ulps).
  const EffectivenessSvd svd(padToSquare(bs), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const EffectivenessSvd::SingularValuesType& sv = svd.singularValues();  // 8 values, B's first
  pinv.setZero();
  int r = 0;
  if (sv(0) > 0.0) {
    for (int i = 0; i < kDof; ++i) {
      if (sv(i) > kEffectivenessRankTolerance * sv(0)) {
        pinv.noalias() += (svd.matrixV().col(i) / sv(i)) * svd.matrixU().col(i).head<kDof>().transpose();
        ++r;
      }
    }
  }
  pinv = inv_sqrt_w_.asDiagonal() * pinv;
  if (rank != nullptr) {
    *rank = r;
  }
}

void ControlAllocator::rebuild() {
  weightedPseudoInverse(enabled_, pinv_, &rank_);
  // Null space of B over the enabled set, in the scaled variable y = W^{1/2} f:
  // Π = E − W^{1/2} P B W^{-1/2} is the orthogonal projector onto it (E = diag(enabled)).
  Matrix8 e = Matrix8::Zero();
  for (int i = 0; i < kMaxThrusters; ++i) {
    e(i, i) = bit(enabled_, i) ? 1.0 : 0.0;
  }
  const ThrusterVector sqrt_w = inv_sqrt_w_.cwiseInverse();
  // P·B by coefficients (lazyProduct): 8×6·6×8 is above Eigen's coefficient-product threshold and would go
  // through the blocked GEMM kernel, whose workspace has a malloc fallback (see weightedPseudoInverse).
  Matrix8 proj = e - sqrt_w.asDiagonal() * pinv_.lazyProduct(b_) * inv_sqrt_w_.asDiagonal();
  const Matrix8 sym = 0.5 * (proj + proj.transpose());
  // Eigenvectors of the symmetric projector by the square Jacobi SVD (EffectivenessSvd), not
  // SelfAdjointEigenSolver: its Householder tridiagonalisation runs Eigen's general GEMV/symmetric-product
  // kernels on dynamic-size blocks, which link the same malloc fallback. For a symmetric positive
  // semi-definite matrix the singular values are the eigenvalues (here 0 or 1) and V's columns its
  // eigenvectors; any orthonormal basis of the eigenvalue-1 space serves the LP (‖z‖ is basis-invariant).
  const EffectivenessSvd eig(sym, Eigen::ComputeFullV);
  null_basis_.setZero();
  nullity_ = 0;
  for (int i = 0; i < kMaxThrusters && nullity_ < kMaxNullity; ++i) {  // singular values descending
    if (eig.singularValues()(i) > 0.5) {
      null_basis_.col(nullity_) = inv_sqrt_w_.asDiagonal() * eig.matrixV().col(i);
      ++nullity_;
    }
  }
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
    if (bit(enabled_ & ~next, i)) {
      prev_n_(i) = 0.0;  // a thruster taken out restarts from 0 when it comes back
    }
  }
  enabled_ = next;
  rebuild();
}

bool ControlAllocator::thrusterEnabled(int index) const {
  return initialised_ && index >= 0 && index < layout_.count && bit(enabled_, index);
}

int ControlAllocator::activeCount() const {
  int n = 0;
  for (int i = 0; i < kMaxThrusters; ++i) {
    n += bit(enabled_, i) ? 1 : 0;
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
    if (!bit(enabled_, i)) {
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

/// Weighted minimum-norm least-squares f over the free set for B f = r (entries outside the set 0), i.e.
/// P_free·r. In the scaled columns B_s = B_free W^{-1/2} (f = W^{-1/2} y), well-conditioned free sets are
/// solved through a normal matrix with LDLT instead of the 6×8 SVD — the same P in exact arithmetic:
///   ≥ 6 free columns (rank 6): G = B_s B_sᵀ (6×6), y = B_sᵀ G⁻¹ r;
///   < 6 free columns (full column rank): H = B_sᵀ B_s (free block of an 8×8, identity elsewhere),
///   y = H⁻¹ B_sᵀ r.
/// Accepted only if 1/(‖M⁻¹‖_F·tr M) (≤ λ_min/λ_max of the normal matrix M) exceeds kFastSolveMinInvCond, so
/// the squared conditioning costs at most ~1e6·eps relative and the SVD's rank decision (σ ratio 1e-9) could
/// not differ; otherwise (near-singular or rank-deficient free sets) the SVD pseudo-inverse as before.
ThrusterVector ControlAllocator::freeSolve(ThrusterMask free, const Vector6& r) const {
  EffectivenessMatrix bs = EffectivenessMatrix::Zero();
  ThrusterVector in_set = ThrusterVector::Zero();
  int n_free = 0;
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (bit(free, i)) {
      bs.col(i) = b_.col(i) * inv_sqrt_w_(i);
      in_set(i) = 1.0;
      ++n_free;
    }
  }
  ThrusterVector y = ThrusterVector::Zero();
  bool solved = false;
  if (n_free >= kDof) {
    const Matrix6 g = bs.lazyProduct(bs.transpose());  // coefficient-wise: no GEMM blocking
    Vector6 x = Vector6::Zero();
    if (conditionedSpdSolve<kDof>(g, r, g.trace(), 0, kFastSolveMinInvCond, x)) {
      y = bs.transpose() * x;
      solved = true;
    }
  } else if (n_free > 0) {
    // Free columns first, then unit pivots for the rest: the padding stays decoupled at the end.
    std::array<int, kMaxThrusters> order{};
    int k = 0;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (bit(free, i)) {
        order[static_cast<std::size_t>(k++)] = i;
      }
    }
    EffectivenessMatrix packed = EffectivenessMatrix::Zero();
    for (int j = 0; j < n_free; ++j) {
      packed.col(j) = bs.col(order[static_cast<std::size_t>(j)]);
    }
    Matrix8 h = packed.transpose().lazyProduct(packed);
    const Scalar trace = h.trace();
    for (int j = n_free; j < kMaxThrusters; ++j) {
      h(j, j) = 1.0;
    }
    ThrusterVector x = ThrusterVector::Zero();
    if (conditionedSpdSolve<kMaxThrusters>(h, packed.transpose() * r, trace, kMaxThrusters - n_free,
                                           kFastSolveMinInvCond, x)) {
      for (int j = 0; j < n_free; ++j) {
        y(order[static_cast<std::size_t>(j)]) = x(j);
      }
      solved = true;
    }
  }
  if (!solved) {
    PseudoInverse p_free;
    weightedPseudoInverse(free, p_free, nullptr);
    return p_free * r;  // rows of p_free outside the free set are zero
  }
  return inv_sqrt_w_.cwiseProduct(y).cwiseProduct(in_set);
}

ThrusterVector ControlAllocator::redistribute(const Vector6& tau, const ThrusterVector& f_u,
                                              const ThrusterVector& lo, const ThrusterVector& hi) const {
  ThrusterVector f = f_u;
  ThrusterVector fixed = ThrusterVector::Zero();
  ThrusterMask free = enabled_;
  for (int it = 0; it < iterations_; ++it) {
    bool violated = false;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (!bit(free, i)) {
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
    const Vector6 r = tau - b_ * fixed;
    f = fixed + freeSolve(free, r);
  }
  return clampToBox(f, lo, hi);
}

bool ControlAllocator::maxScale(const ThrusterVector& f_u, const ThrusterVector& lo, const ThrusterVector& hi,
                                ThrusterVector& f_out) const {
  const int m = 1 + nullity_;  // LP variables: α, z_0 … z_{k−1}
  LpConstraints lp;
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (!bit(enabled_, i)) {
      continue;
    }
    LpRow row = LpRow::Zero();
    row(0) = f_u(i);
    for (int j = 0; j < nullity_; ++j) {
      row(1 + j) = null_basis_(i, j);
    }
    lp.add(row, hi(i));
    lp.add(-row, -lo(i));
  }
  lp.add(LpRow(1.0, 0.0, 0.0), 1.0);   // α ≤ 1
  lp.add(LpRow(-1.0, 0.0, 0.0), 0.0);  // α ≥ 0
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
    if (std::abs(det) < kVertexDetMin) {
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
      if (a01.norm() < kVertexDetMin) {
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
  for (int j = 0; j < nullity_; ++j) {
    f += best_x(1 + j) * null_basis_.col(j);
  }
  f_out = clampToBox(f, lo, hi);
  return true;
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
      const ThrusterVector f_rpi = redistribute(tau_r, f_u, lo, hi);
      if (residual(tau_r, f_rpi) <= tol) {
        f = f_rpi;  // met τ_r exactly: the vertex search is skipped
        res.method = AllocationMethod::kRedistributed;
      } else {
        // Candidates: RPI, plain clipping, exact maximal scaling. Smallest direction error wins.
        std::array<ThrusterVector, 3> cand{f_rpi, clampToBox(f_u, lo, hi), ThrusterVector::Zero()};
        const int n_cand = maxScale(f_u, lo, hi, cand[2]) ? 3 : 2;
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
        bit(enabled_, i) ? thrustToCommand(layout_.thrusters[static_cast<std::size_t>(i)], f(i)) : 0.0;
  }
  if (!tau_finite || enabled_ == 0U) {
    res.achieved = b_ * f;
  }
  res.direction_error_rad = wrenchDirectionErrorRad(tau, res.achieved, length_m_);
  return res;
}

}  // namespace auv::core
