// DirectionPreservingScaling.cpp — see DirectionPreservingScaling.hpp.
//
// The LP in x = (α, z) ∈ R³ (z padded with zeros, the padding pinned by unit rows e1/e2 when k < 2):
// maximise α subject to a_j·x ≤ b_j, the rows normalised to unit length. Its answer is defined by the
// vertex enumeration E: the (1 + k)-subsets of the rows in lexicographic order, each solved by Cramer's rule
// (skipped when |det| < 1e-10), a vertex kept when it satisfies every row within τ = 1e-9 and beats the
// best so far (α larger by 1e-12, or α within 1e-12 and ‖z‖ smaller). E costs ≤ 816 3×3 solves; this file
// gets the same vertex from a handful:
//
//  1. Dual simplex, Bland's rule (violated row with the smallest index enters, ratio ties → smallest
//     index), started from a dual-feasible basis: the previous tick's optimal basis if it is still dual
//     feasible, else {α ≤ 1, two rows}. Bland's rule never repeats a basis, so ≤ C(18, 3) = 816 pivots.
//     Result: the optimal basis B, the vertex x*, the duals y ≥ 0 with Σ_B y_i a_i = e_α.
//  2. Certificate. For every x that satisfies all rows within τ: α* − α(x) = Σ_B y_i s_i(x) (s the slack),
//     so α(x) ≥ α* − 3G (G = 1e-9) bounds the slack of every row with y_i ≥ 1e-4 by
//     σ_i = (3G + τ Σ y) / y_i. Those rows S (plus the pinned rows) confine x to a neighbourhood of the
//     optimal face: of x* (|S| = 3), of a segment of the line S = 0 (|S| = 2) or of a polygon in the plane
//     S = 0 (|S| = 1). A row that is tight at such an x has slack ≤ that neighbourhood's radius somewhere on
//     the face; evaluating the slacks at the ends of the (enlarged) segment or at the corners of the
//     (enlarged) polygon gives the set R of rows any vertex with α ≥ α* − 3G can be made of.
//  3. E over the subsets of R only (R sorted, so the order is E's order restricted to R). Let A be the
//     largest α of a feasible R-vertex. If no feasible R-vertex has α in [A − 2G, A − G] (a gap much wider
//     than E's 1e-12 tie window), the vertices of E split into H (α > A − G, all in R) and the rest
//     (α < A − 2G): the first vertex of H replaces whatever E kept before it, and nothing outside H can
//     replace a vertex of H. So E over R keeps the same vertex as E over all rows, with the same
//     arithmetic: bit-identical. Otherwise (or when 1 or 2 fail: infeasible box, singular basis, an
//     unbounded face, |R| > 14) the full E runs.
//
// Cost and bound: 0 to a few pivots (≤ 816 by Bland's rule) of ≤ 18 row tests each, one certificate (≤ 18 row
// tests for a vertex or a segment, ≤ 18·18 2-D clips for a polygon) and ≤ C(|R|, 3) subsets, |R| ≤ 14
// (usually 3–5), instead of 816 Cramer solves; the full enumeration remains the bounded worst case. All loops
// have fixed bounds; no heap; plain scalar arithmetic in a fixed order.
#include "core/allocation/DirectionPreservingScaling.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace auv::core {
namespace {

constexpr Scalar kVertexDetMin = 1e-10;  //!< |det| of normalised constraint rows below → skip [-]
constexpr Scalar kVertexFeasTol = 1e-9;  //!< constraint slack allowed at a vertex (normalised) [N]
constexpr Scalar kRowNormMin = 1e-12;    //!< constraint rows shorter than this are constant [-]
constexpr int kLpVars = 3;               //!< α plus up to kMaxNullity null-space coordinates
constexpr int kMaxLpRows = 2 * kMaxThrusters + 2;
constexpr int kPinned1 = kMaxLpRows;      //!< basis index of the pinned row e1 (z_0 = 0 when k = 0)
constexpr int kPinned2 = kMaxLpRows + 1;  //!< basis index of the pinned row e2 (z_1 = 0 when k < 2)
constexpr int kMaxPivots = 816;           //!< C(18, 3): Bland's rule visits no basis twice
constexpr Scalar kEnterTol = 1e-11;       //!< simplex: a row violated by more than this enters [-]
constexpr Scalar kRatioMin = 1e-9;        //!< simplex: smaller |λ| is no pivot (keeps the basis regular)
constexpr Scalar kBasisDetMin = 1e-12;    //!< simplex: |det| of a usable basis [-]
constexpr Scalar kGap = 1e-9;             //!< G of the certificate (≫ the 1e-12 tie window) [-]
constexpr Scalar kDualMin = 1e-4;         //!< duals below count as 0 for the neighbourhood bound [-]
constexpr Scalar kDualRoundoff = 1e-12;   //!< a dual this far below 0 is rounding (bounded in the proof)
constexpr Scalar kSlop = 1e-9;            //!< rounding allowance added to every certificate radius [-]
constexpr Scalar kIdentitySlop = 1e-11;   //!< rounding of Σ y_i a_i = e_α over the LP's extent [-]
constexpr int kMaxCertRows = 14;          //!< |R| above → full enumeration (C(14, 3) = 364 subsets)
constexpr int kMaxCertVertices = 64;      //!< feasible vertices kept from R; more → full enumeration
constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

using LpRow = Eigen::Matrix<Scalar, 1, kLpVars>;
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
using RowList = std::array<int, kMaxLpRows>;
using Basis = std::array<int, 3>;

/// Fixed storage for the constraints a·x ≤ b of the scaling LP, rows normalised to unit length.
struct LpConstraints {
  std::array<Vector3, kMaxLpRows> a{};  //!< unit normals (kLpVars = 3 components)
  std::array<Scalar, kMaxLpRows> b{};
  int rows = 0;
  int alpha_max_row = -1;  //!< index of the row α ≤ 1
  bool infeasible = false;

  /// Appends the normalised row; returns its index, −1 if it is constant (or storage is full).
  int add(const LpRow& row, Scalar rhs) {
    const Scalar n = row.norm();
    if (n <= kRowNormMin) {
      if (rhs < -kVertexFeasTol) {
        infeasible = true;  // 0 ≤ rhs violated whatever x is
      }
      return -1;
    }
    if (rows < kMaxLpRows) {
      a[static_cast<std::size_t>(rows)] = row.transpose() / n;
      b[static_cast<std::size_t>(rows)] = rhs / n;
      ++rows;
      return rows - 1;
    }
    return -1;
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

  /// Row r of a basis (pinned rows included) and its right-hand side.
  [[nodiscard]] Vector3 row(int r) const {
    if (r == kPinned1) {
      return Vector3::UnitY();
    }
    if (r == kPinned2) {
      return Vector3::UnitZ();
    }
    return a[static_cast<std::size_t>(r)];
  }
  [[nodiscard]] Scalar rhs(int r) const { return r >= kMaxLpRows ? 0.0 : b[static_cast<std::size_t>(r)]; }

  int last_violated = 0;  //!< row that rejected the last vertex tried
};

void buildLp(const ThrusterVector& f_u, const NullBasis& null_basis, int nullity, ThrusterMask enabled,
             const ThrusterVector& lo, const ThrusterVector& hi, LpConstraints& lp) {
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (!inMask(enabled, i)) {
      continue;
    }
    LpRow row = LpRow::Zero();
    row(0) = f_u(i);
    for (int j = 0; j < nullity; ++j) {
      row(1 + j) = null_basis(i, j);
    }
    static_cast<void>(lp.add(row, hi(i)));
    static_cast<void>(lp.add(-row, -lo(i)));
  }
  lp.alpha_max_row = lp.add(LpRow(1.0, 0.0, 0.0), 1.0);   // α ≤ 1
  static_cast<void>(lp.add(LpRow(-1.0, 0.0, 0.0), 0.0));  // α ≥ 0
}

/// Calls solve(a0, a1, a2, a0×a1, b0, b1, b2) for every m-subset of the rows idx[0 … n−1] in lexicographic
/// order (pinned rows e1, e2 completing it when m < 3), skipping pairs of parallel rows when m = 3:
/// ≤ C(18, 3) = 816 calls.
template <class Solve>
void forEachSubset(const LpConstraints& lp, int m, const RowList& idx, int n, Solve&& solve) {
  const Vector3 e1 = Vector3::UnitY();
  const Vector3 e2 = Vector3::UnitZ();
  for (int p0 = 0; p0 < n; ++p0) {
    const auto i0 = static_cast<std::size_t>(idx[static_cast<std::size_t>(p0)]);
    const Vector3& a0 = lp.a[i0];
    if (m == 1) {
      solve(a0, e1, e2, a0.cross(e1), lp.b[i0], 0.0, 0.0);
      continue;
    }
    for (int p1 = p0 + 1; p1 < n; ++p1) {
      const auto i1 = static_cast<std::size_t>(idx[static_cast<std::size_t>(p1)]);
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
      for (int p2 = p1 + 1; p2 < n; ++p2) {
        const auto i2 = static_cast<std::size_t>(idx[static_cast<std::size_t>(p2)]);
        solve(a0, a1, lp.a[i2], a01, lp.b[i0], lp.b[i1], lp.b[i2]);
      }
    }
  }
}

struct VertexChoice {
  bool found = false;
  Scalar best_alpha = 0.0;
  Scalar best_z = 0.0;
  Vector3 best_x = Vector3::Zero();
};

/// The enumeration E over the rows idx[0 … n−1]: the feasible vertex with the largest α (ties within 1e-12
/// → smallest ‖z‖), in E's order and arithmetic.
VertexChoice enumerateVertices(LpConstraints& lp, int m, const RowList& idx, int n) {
  VertexChoice v;
  // Keeps x if it beats the best so far (largest α, ties within 1e-12 → smallest ‖z‖) and is feasible;
  // the feasibility scan (all rows) is only paid for a vertex that would be kept.
  const auto consider = [&](const Vector3& x) {
    const Scalar z_norm = x.tail<2>().norm();
    const bool better =
        !v.found || x(0) > v.best_alpha + 1e-12 || (x(0) >= v.best_alpha - 1e-12 && z_norm < v.best_z);
    if (!better || !lp.satisfied(x)) {
      return;
    }
    v.found = true;
    v.best_alpha = x(0);
    v.best_z = z_norm;
    v.best_x = x;
  };
  // Vertex of rows a0, a1, a2 (unit normals; identity rows pin unused variables to 0 when m < 3) by
  // Cramer's rule in cross-product form: det = (a0×a1)·a2, x = (b0·a1×a2 + b1·a2×a0 + b2·a0×a1) / det.
  forEachSubset(
      lp, m, idx, n,
      [&](const Vector3& a0, const Vector3& a1, const Vector3& a2, const Vector3& a01, Scalar b0, Scalar b1,
          Scalar b2) {
        const Scalar det = a01.dot(a2);
        if (std::abs(det) < kVertexDetMin) {
          return;
        }
        // α alone first (x-components of the cross products): a vertex below the best α cannot be
        // kept.
        const Scalar alpha =
            (b0 * (a1(1) * a2(2) - a1(2) * a2(1)) + b1 * (a2(1) * a0(2) - a2(2) * a0(1)) + b2 * a01(0)) / det;
        if (v.found && alpha < v.best_alpha - 1e-12) {
          return;
        }
        const Vector3 x = (b0 * a1.cross(a2) + b1 * a2.cross(a0) + b2 * a01) / det;
        if (x.allFinite()) {
          consider(x);
        }
      });
  return v;
}

/// Step 3 over the subsets of idx[0 … n−1] (≤ C(14, 3) = 364): every vertex and its feasibility computed
/// once, with E's arithmetic, the feasible ones kept (≤ 64, else false); then the gap test (the largest
/// feasible α A ≥ alpha_star − G, no feasible α in [A − 2G, A − G]) and E's choice replayed over the feasible
/// vertices in order (an infeasible vertex is never kept by E). False when the gap test fails or no vertex is
/// feasible.
bool certifiedChoice(LpConstraints& lp, int m, const RowList& idx, int n, Scalar alpha_star,
                     VertexChoice& v) {
  std::array<Vector3, kMaxCertVertices> feasible{};
  int n_feasible = 0;
  bool overflow = false;
  Scalar a_max = -kInf;
  forEachSubset(lp, m, idx, n,
                [&](const Vector3& a0, const Vector3& a1, const Vector3& a2, const Vector3& a01, Scalar b0,
                    Scalar b1, Scalar b2) {
                  const Scalar det = a01.dot(a2);
                  if (std::abs(det) < kVertexDetMin) {
                    return;
                  }
                  const Vector3 x = (b0 * a1.cross(a2) + b1 * a2.cross(a0) + b2 * a01) / det;
                  if (x.allFinite() && lp.satisfied(x)) {
                    if (n_feasible == kMaxCertVertices) {
                      overflow = true;
                      return;
                    }
                    feasible[static_cast<std::size_t>(n_feasible++)] = x;
                    a_max = std::max(a_max, x(0));
                  }
                });
  if (overflow || n_feasible == 0 || !(a_max >= alpha_star - kGap)) {
    return false;
  }
  for (int c = 0; c < n_feasible; ++c) {
    const Scalar alpha = feasible[static_cast<std::size_t>(c)](0);
    if (alpha >= a_max - 2.0 * kGap && alpha <= a_max - kGap) {
      return false;
    }
  }
  v = VertexChoice{};
  for (int c = 0; c < n_feasible; ++c) {
    const Vector3& x = feasible[static_cast<std::size_t>(c)];
    const Scalar z_norm = x.tail<2>().norm();
    if (!v.found || x(0) > v.best_alpha + 1e-12 || (x(0) >= v.best_alpha - 1e-12 && z_norm < v.best_z)) {
      v.found = true;
      v.best_alpha = x(0);
      v.best_z = z_norm;
      v.best_x = x;
    }
  }
  return true;
}

struct SimplexResult {
  Basis basis{};
  std::array<Vector3, 3> cof{};  //!< columns of det·A_B⁻¹
  Scalar det = 0.0;
  Vector3 x = Vector3::Zero();
  std::array<Scalar, 3> y{};  //!< duals of the basis rows (pinned rows: free, 0 here)
  int pivots = 0;
};

[[nodiscard]] bool isPinned(int r) {
  return r >= kMaxLpRows;
}

/// Basis inverse (cofactor columns), vertex and duals of `basis`; false if it is (nearly) singular.
bool evaluateBasis(const LpConstraints& lp, const Basis& basis, SimplexResult& s) {
  const Vector3 r0 = lp.row(basis[0]);
  const Vector3 r1 = lp.row(basis[1]);
  const Vector3 r2 = lp.row(basis[2]);
  s.basis = basis;
  s.cof = {r1.cross(r2), r2.cross(r0), r0.cross(r1)};
  s.det = r0.dot(s.cof[0]);
  if (!(std::abs(s.det) >= kBasisDetMin)) {
    return false;
  }
  s.x = (lp.rhs(basis[0]) * s.cof[0] + lp.rhs(basis[1]) * s.cof[1] + lp.rhs(basis[2]) * s.cof[2]) / s.det;
  for (std::size_t i = 0; i < 3; ++i) {
    s.y[i] = isPinned(basis[i]) ? 0.0 : s.cof[i](0) / s.det;  // y = A_B⁻ᵀ e_α
  }
  return s.x.allFinite();
}

/// A usable start: right pinned rows for m, distinct in-range rows, regular, dual feasible (y ≥ 0 up to
/// rounding).
bool startUsable(const LpConstraints& lp, int m, const Basis& basis, SimplexResult& s) {
  int pinned = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int r = basis[i];
    if (r < 0 || (r >= lp.rows && !isPinned(r)) || r > kPinned2) {
      return false;
    }
    if (isPinned(r)) {
      ++pinned;
      if ((m == 3) || (m == 2 && r != kPinned2)) {
        return false;
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (basis[j] == r) {
        return false;
      }
    }
  }
  if (pinned != 3 - m || !evaluateBasis(lp, basis, s)) {
    return false;
  }
  return std::all_of(s.y.begin(), s.y.end(), [](Scalar y) { return y >= -kDualRoundoff; });
}

/// {α ≤ 1, the rows with the longest z-part and the largest z-area with it}: dual feasible (y = e_α).
bool defaultStart(const LpConstraints& lp, int m, SimplexResult& s) {
  Basis basis{lp.alpha_max_row, kPinned1, kPinned2};
  if (m >= 2) {
    int best = -1;
    Scalar best_len = 0.0;
    for (int j = 0; j < lp.rows; ++j) {
      const Vector3& a = lp.a[static_cast<std::size_t>(j)];
      const Scalar len = a(1) * a(1) + a(2) * a(2);
      if (len > best_len) {
        best_len = len;
        best = j;
      }
    }
    basis[1] = best;
    if (m == 3 && best >= 0) {
      const Vector3& a1 = lp.a[static_cast<std::size_t>(best)];
      int best2 = -1;
      Scalar best_area = 0.0;
      for (int j = 0; j < lp.rows; ++j) {
        const Vector3& a = lp.a[static_cast<std::size_t>(j)];
        const Scalar area = std::abs(a1(1) * a(2) - a1(2) * a(1));
        if (area > best_area) {
          best_area = area;
          best2 = j;
        }
      }
      basis[2] = best2;
    }
  }
  return lp.alpha_max_row >= 0 && startUsable(lp, m, basis, s);
}

enum class SimplexEnd : std::uint8_t { kOptimal, kInfeasible, kFailed };

/// Farkas test of step 1's infeasible end (row `enter` violated, no basis row can leave). With λ the
/// coefficients of a_enter = Σ λ_i a_i + ρ over the basis, every x that satisfies all rows within τ has
/// a_i·x ≤ b_i + τ and a_i·x ≥ −b_ī − τ (ī the row's mirror: the thruster's other bound, α's other limit),
/// so a_enter·x ≥ Σ_{λ<0} λ_i (b_i + τ) − Σ_{λ>0} λ_i (b_ī + τ) − ‖ρ‖·‖x‖, with ‖x‖ ≤ ‖A_B⁻¹‖·‖(bounds of
/// a_i·x)‖. If that exceeds b_enter + τ (with a rounding margin), no x — vertex or not — satisfies every
/// row within τ, which is exactly when the enumeration finds nothing. O(1).
bool farkasInfeasible(const LpConstraints& lp, const SimplexResult& s, int enter) {
  const auto je = static_cast<std::size_t>(enter);
  Vector3 rho = lp.a[je];
  Scalar low = 0.0;
  Scalar bound_sq = 0.0;
  Scalar rounding = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int r = s.basis[i];
    const Scalar lambda = s.cof[i].dot(lp.a[je]) / s.det;
    rho -= lambda * lp.row(r);
    if (isPinned(r)) {
      continue;  // a pinned row gives a_i·x = 0 exactly
    }
    const auto ri = static_cast<std::size_t>(r);
    const auto mi = static_cast<std::size_t>(r ^ 1);  // rows come in (a, −a) pairs: 2t, 2t + 1
    low += lambda <= 0.0 ? lambda * (lp.b[ri] + kVertexFeasTol) : -lambda * (lp.b[mi] + kVertexFeasTol);
    const Scalar bound = std::max(std::abs(lp.b[ri]), std::abs(lp.b[mi])) + kVertexFeasTol;
    bound_sq += bound * bound;
    rounding += std::abs(lambda) * bound;
  }
  const Scalar inv_norm =
      std::sqrt(s.cof[0].squaredNorm() + s.cof[1].squaredNorm() + s.cof[2].squaredNorm()) / std::abs(s.det);
  const Scalar x_bound = inv_norm * std::sqrt(bound_sq);
  return low - rho.norm() * x_bound > lp.b[je] + kVertexFeasTol + kSlop + 1e-12 * rounding;
}

/// True when no vertex can pass the enumeration's |det| ≥ 1e-10 test: the rows' z-parts all lie within ε
/// of one line (m = 3; then |det| ≤ 3ε for every triple: the parts off the line are parallel, so only the
/// three terms with one of them survive) or are all within ε of 0 (m = 2, |det| ≤ 2ε), with 3ε ≤ 1e-11.
/// It happens when the null basis restricted to the enabled rows is rank-deficient. O(rows).
bool noVertexPossible(const LpConstraints& lp, int m) {
  if (m == 1) {
    return false;
  }
  Scalar u1 = 1.0;
  Scalar u2 = 0.0;
  Scalar longest = 0.0;
  for (int j = 0; j < lp.rows; ++j) {
    const Vector3& a = lp.a[static_cast<std::size_t>(j)];
    const Scalar len = std::sqrt(a(1) * a(1) + a(2) * a(2));
    if (len > longest) {
      longest = len;
      u1 = a(1) / len;
      u2 = a(2) / len;
    }
  }
  Scalar eps = 0.0;
  for (int j = 0; j < lp.rows; ++j) {
    const Vector3& a = lp.a[static_cast<std::size_t>(j)];
    eps = std::max(eps, m == 3 ? std::abs(a(1) * u2 - a(2) * u1) : std::abs(a(1)));
  }
  return 3.0 * eps <= 1e-11;
}

/// Dual simplex with Bland's rule from the dual-feasible basis in s. kOptimal at an optimal basis (every
/// row within kEnterTol, y ≥ 0); kInfeasible when the dual is unbounded and farkasInfeasible() proves that
/// no point satisfies the rows within τ; kFailed otherwise (a near-infeasible box, a singular pivot, the
/// pivot bound). ≤ kMaxPivots = C(18, 3) = 816 pivots, each ≤ 18 + 3 row products.
SimplexEnd dualSimplex(const LpConstraints& lp, SimplexResult& s) {
  for (int pivot = 0; pivot <= kMaxPivots; ++pivot) {
    s.pivots = pivot;
    int enter = -1;
    for (int j = 0; j < lp.rows; ++j) {
      if (j == s.basis[0] || j == s.basis[1] || j == s.basis[2]) {
        continue;
      }
      const auto jj = static_cast<std::size_t>(j);
      if (lp.a[jj].dot(s.x) > lp.b[jj] + kEnterTol) {
        enter = j;  // Bland: the violated row with the smallest index
        break;
      }
    }
    if (enter < 0) {
      return SimplexEnd::kOptimal;
    }
    if (pivot == kMaxPivots) {
      return SimplexEnd::kFailed;
    }
    const Vector3& a_enter = lp.a[static_cast<std::size_t>(enter)];
    int leave = -1;
    Scalar best_ratio = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      if (isPinned(s.basis[i])) {
        continue;  // equality rows never leave
      }
      const Scalar lambda = s.cof[i].dot(a_enter) / s.det;
      if (!(lambda > kRatioMin)) {
        continue;
      }
      const Scalar ratio = std::max(s.y[i], 0.0) / lambda;
      if (leave < 0 || ratio < best_ratio ||
          (ratio == best_ratio && s.basis[i] < s.basis[static_cast<std::size_t>(leave)])) {
        leave = static_cast<int>(i);
        best_ratio = ratio;
      }
    }
    if (leave < 0) {  // no dual step bounds the objective: no x satisfies every row
      return farkasInfeasible(lp, s, enter) ? SimplexEnd::kInfeasible : SimplexEnd::kFailed;
    }
    Basis next = s.basis;
    next[static_cast<std::size_t>(leave)] = enter;
    if (!evaluateBasis(lp, next, s)) {
      return SimplexEnd::kFailed;
    }
  }
  return SimplexEnd::kFailed;
}

/// Step 2: the rows R (ascending) that a vertex with α ≥ α* − 3G can be made of, from the optimal basis.
/// Returns |R|, or −1 when no certificate can be given. ≤ 18 row tests for a vertex or a segment, ≤ 18·18
/// 2-D clips and 36·18 corner tests for a polygon.
int certifiedRows(const LpConstraints& lp, const SimplexResult& s, RowList& rows_out) {
  std::array<Scalar, kMaxLpRows> slack{};
  for (int j = 0; j < lp.rows; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    slack[jj] = lp.b[jj] - lp.a[jj].dot(s.x);
  }
  // α* − α(x) = Σ y_i s_i(x). A dual that rounding left slightly negative (≥ −1e-12) adds at most
  // |y_i|·max s_i, and s_i ≤ b_i + b_ī + 2τ over the τ-feasible points (ī the mirror row).
  Scalar y_sum = 0.0;
  Scalar negative_term = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(s.y[i] >= -kDualRoundoff)) {
      return -1;
    }
    if (s.y[i] >= 0.0) {
      y_sum += s.y[i];
    } else {
      const auto r = static_cast<std::size_t>(s.basis[i]);
      negative_term -= s.y[i] * (lp.b[r] + lp.b[r ^ 1U] + 2.0 * kVertexFeasTol);
    }
  }
  const Scalar numerator = 3.0 * kGap + kVertexFeasTol * y_sum + negative_term + kIdentitySlop;
  // S: pinned rows (exact, bound 0) and rows with a usable dual (bound σ_i, at least τ).
  std::array<Vector3, 3> s_row{};
  std::array<Scalar, 3> s_bound{};
  int n_s = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const int r = s.basis[i];
    if (isPinned(r)) {
      s_row[static_cast<std::size_t>(n_s)] = lp.row(r);
      s_bound[static_cast<std::size_t>(n_s)] = 0.0;
      ++n_s;
    } else if (s.y[i] >= kDualMin) {
      s_row[static_cast<std::size_t>(n_s)] = lp.row(r);
      s_bound[static_cast<std::size_t>(n_s)] =
          std::max(numerator / s.y[i], kVertexFeasTol) + std::abs(slack[static_cast<std::size_t>(r)]);
      ++n_s;
    }
  }
  Scalar e_norm = 0.0;
  for (int i = 0; i < n_s; ++i) {
    e_norm += s_bound[static_cast<std::size_t>(i)] * s_bound[static_cast<std::size_t>(i)];
  }
  e_norm = std::sqrt(e_norm);
  std::array<Scalar, kMaxLpRows> min_slack{};  // least slack of each row over the enlarged face
  if (n_s == 3) {
    // A vertex: ‖x − x*‖ ≤ ‖A_B⁻¹‖_F·‖e‖.
    const Scalar inv_norm =
        std::sqrt(s.cof[0].squaredNorm() + s.cof[1].squaredNorm() + s.cof[2].squaredNorm()) / std::abs(s.det);
    const Scalar radius = inv_norm * e_norm;
    for (int j = 0; j < lp.rows; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      min_slack[jj] = slack[jj] - radius;
    }
  } else if (n_s == 2) {
    // A segment of the line x* + t·d: x = x* + t·d + w, ‖w‖ ≤ ‖e‖ / √(1 − |p·q|).
    Vector3 d = s_row[0].cross(s_row[1]);
    const Scalar d_norm = d.norm();
    if (!(d_norm >= 1e-6)) {
      return -1;
    }
    d /= d_norm;
    const Scalar radius = e_norm / std::sqrt(1.0 - std::abs(s_row[0].dot(s_row[1])));
    Scalar t_lo = -kInf;
    Scalar t_hi = kInf;
    for (int j = 0; j < lp.rows; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const Scalar g = lp.a[jj].dot(d);
      const Scalar lim = slack[jj] + kVertexFeasTol + radius + kSlop;  // t·g ≤ lim
      if (g > 1e-12) {
        t_hi = std::min(t_hi, lim / g);
      } else if (g < -1e-12) {
        t_lo = std::max(t_lo, lim / g);
      }
    }
    if (!std::isfinite(t_lo) || !std::isfinite(t_hi) || t_lo > t_hi) {
      return -1;
    }
    for (int j = 0; j < lp.rows; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const Scalar g = lp.a[jj].dot(d);
      min_slack[jj] = std::min(slack[jj] - t_lo * g, slack[jj] - t_hi * g) - radius;
    }
  } else if (n_s == 1) {
    // A polygon in the plane through x* normal to p: x = x* + u_1·d1 + u_2·d2 + w·p, |w| ≤ e.
    const Vector3& p = s_row[0];
    const Vector3 axis = (std::abs(p(0)) <= std::abs(p(1)) && std::abs(p(0)) <= std::abs(p(2)))
                             ? Vector3::UnitX()
                             : (std::abs(p(1)) <= std::abs(p(2)) ? Vector3::UnitY() : Vector3::UnitZ());
    Vector3 d1 = p.cross(axis);
    d1 /= d1.norm();
    const Vector3 d2 = p.cross(d1);
    const Scalar radius = s_bound[0];
    std::array<Vector2, kMaxLpRows> g{};
    std::array<Scalar, kMaxLpRows> lim{};  // g·u ≤ lim
    for (int j = 0; j < lp.rows; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      g[jj] = Vector2(lp.a[jj].dot(d1), lp.a[jj].dot(d2));
      lim[jj] = slack[jj] + kVertexFeasTol + radius + kSlop;
    }
    // Corners of the enlarged polygon: the ends of each edge, clipped by every other row.
    std::array<Vector2, 2 * kMaxLpRows> corner{};
    int n_corner = 0;
    for (int j = 0; j < lp.rows; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const Scalar gn2 = g[jj].squaredNorm();
      if (!(gn2 > 1e-18)) {
        continue;
      }
      const Vector2 u0 = g[jj] * (lim[jj] / gn2);
      const Vector2 q = Vector2(-g[jj](1), g[jj](0)) / std::sqrt(gn2);
      Scalar lo = -kInf;
      Scalar hi = kInf;
      bool empty = false;
      for (int k = 0; k < lp.rows; ++k) {
        if (k == j) {
          continue;
        }
        const auto kk = static_cast<std::size_t>(k);
        const Scalar h = g[kk].dot(q);
        const Scalar rhs = lim[kk] - g[kk].dot(u0);
        if (h > 1e-12) {
          hi = std::min(hi, rhs / h);
        } else if (h < -1e-12) {
          lo = std::max(lo, rhs / h);
        } else if (rhs < -kSlop) {
          empty = true;  // parallel and outside
        }
      }
      if (empty || lo > hi) {
        continue;
      }
      if (!std::isfinite(lo) || !std::isfinite(hi)) {
        return -1;  // unbounded face
      }
      corner[static_cast<std::size_t>(n_corner++)] = u0 + lo * q;
      corner[static_cast<std::size_t>(n_corner++)] = u0 + hi * q;
    }
    if (n_corner == 0) {
      return -1;
    }
    for (int j = 0; j < lp.rows; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      Scalar least = kInf;
      for (int c = 0; c < n_corner; ++c) {
        least = std::min(least, slack[jj] - g[jj].dot(corner[static_cast<std::size_t>(c)]));
      }
      min_slack[jj] = least - radius;
    }
  } else {
    return -1;
  }
  int n = 0;
  for (int j = 0; j < lp.rows; ++j) {
    const bool basic = j == s.basis[0] || j == s.basis[1] || j == s.basis[2];
    if (basic || !(min_slack[static_cast<std::size_t>(j)] > kSlop)) {  // NaN → in R
      if (n == kMaxCertRows) {
        return -1;
      }
      rows_out[static_cast<std::size_t>(n++)] = j;
    }
  }
  return n;
}

bool finish(const VertexChoice& v, const ThrusterVector& f_u, const NullBasis& null_basis, int nullity,
            const ThrusterVector& lo, const ThrusterVector& hi, ThrusterVector& f_out) {
  if (!v.found) {
    return false;
  }
  ThrusterVector f = std::clamp(v.best_x(0), 0.0, 1.0) * f_u;
  for (int j = 0; j < nullity; ++j) {
    f += v.best_x(1 + j) * null_basis.col(j);
  }
  f_out = clampToBox(f, lo, hi);
  return true;
}

RowList allRows(const LpConstraints& lp) {
  RowList idx{};
  for (int j = 0; j < lp.rows; ++j) {
    idx[static_cast<std::size_t>(j)] = j;
  }
  return idx;
}

}  // namespace

bool maxDirectionPreservingScaleEnumerated(const ThrusterVector& f_u, const NullBasis& null_basis,
                                           int nullity, ThrusterMask enabled, const ThrusterVector& lo,
                                           const ThrusterVector& hi, ThrusterVector& f_out) {
  LpConstraints lp;
  buildLp(f_u, null_basis, nullity, enabled, lo, hi, lp);
  if (lp.infeasible) {
    return false;
  }
  const VertexChoice v = enumerateVertices(lp, 1 + nullity, allRows(lp), lp.rows);
  return finish(v, f_u, null_basis, nullity, lo, hi, f_out);
}

bool maxDirectionPreservingScale(const ThrusterVector& f_u, const NullBasis& null_basis, int nullity,
                                 ThrusterMask enabled, const ThrusterVector& lo, const ThrusterVector& hi,
                                 ThrusterVector& f_out, ScalingWarmStart* warm) {
  const int m = 1 + nullity;  // LP variables: α, z_0 … z_{k−1}
  LpConstraints lp;
  buildLp(f_u, null_basis, nullity, enabled, lo, hi, lp);
  if (warm != nullptr) {
    warm->last_path = ScalingPath::kNone;
    warm->last_pivots = 0;
    warm->last_subset_rows = 0;
  }
  if (lp.infeasible) {
    return false;
  }
  SimplexResult s;
  bool started = false;
  if (warm != nullptr && warm->use_warm_start) {
    const Basis prev{warm->basis[0], warm->basis[1], warm->basis[2]};
    started = startUsable(lp, m, prev, s);
  }
  if (!started) {
    started = defaultStart(lp, m, s);
  }
  if (!started && noVertexPossible(lp, m)) {
    if (warm != nullptr) {
      warm->last_path = ScalingPath::kInfeasible;
    }
    return false;  // the enumeration would find no vertex with |det| ≥ 1e-10
  }
  VertexChoice v;
  bool certified = false;
  const SimplexEnd end = started ? dualSimplex(lp, s) : SimplexEnd::kFailed;
  if (end == SimplexEnd::kInfeasible) {
    if (warm != nullptr) {
      warm->last_path = ScalingPath::kInfeasible;
      warm->last_pivots = s.pivots;
    }
    return false;  // certified: no vertex satisfies the rows within τ, as the enumeration would find
  }
  if (end == SimplexEnd::kOptimal) {
    if (warm != nullptr) {
      warm->last_pivots = s.pivots;
      for (std::size_t i = 0; i < 3; ++i) {
        warm->basis[i] = static_cast<std::int8_t>(s.basis[i]);
      }
    }
    RowList rows{};
    const int n = certifiedRows(lp, s, rows);
    if (n > 0 && certifiedChoice(lp, m, rows, n, s.x(0), v)) {
      certified = true;
      if (warm != nullptr) {
        warm->last_subset_rows = n;
      }
    }
  } else if (warm != nullptr) {
    warm->last_pivots = s.pivots;
  }
  if (!certified) {
    v = enumerateVertices(lp, m, allRows(lp), lp.rows);
    if (warm != nullptr) {
      warm->last_subset_rows = lp.rows;
    }
  }
  if (warm != nullptr) {
    warm->last_path = certified ? ScalingPath::kCertified : ScalingPath::kEnumerated;
  }
  return finish(v, f_u, null_basis, nullity, lo, hi, f_out);
}

}  // namespace auv::core
