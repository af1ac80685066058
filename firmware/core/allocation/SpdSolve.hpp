// SpdSolve.hpp — the small symmetric positive definite solve of the redistribution stage: Cholesky M = L Lᵀ
// without pivoting (backward stable for SPD), with a cheap conditioning test so the caller can fall back to
// the SVD when the normal matrix is too ill-conditioned to trust (Redistribution.cpp).
#pragma once

#include <Eigen/Core>

#include "core/Types.hpp"

namespace auv::core {

/// Solves M x = rhs for symmetric positive definite M (N×N, N = kDof or kMaxThrusters; explicit
/// instantiations in SpdSolve.cpp). The last `pad` diagonal entries of M are decoupled unit pivots that do
/// not belong to the system proper (a smaller system packed into the fixed size); proper_trace is tr M of
/// the proper block. Refuses (false, x unspecified) if M is not positive definite (a pivot ≤ 0 or NaN), if
/// the proper block is too ill-conditioned — it must satisfy
///   λ_min/λ_max ≥ 1/(‖L⁻¹‖_F²·tr M) > min_inv_cond   (λ_min = 1/‖L⁻¹‖₂² ≥ 1/‖L⁻¹‖_F², λ_max ≤ tr M)
/// — or if x is not finite.
/// Loops: factorisation, ‖L⁻¹‖_F² and the two triangular solves are each at most N³ inner steps (N ≤ 8:
/// ≤ 512); no iteration, no data-dependent bound. O(N³) flops, no heap.
template <int N>
[[nodiscard]] bool conditionedSpdSolve(const Eigen::Matrix<Scalar, N, N>& m,
                                       const Eigen::Matrix<Scalar, N, 1>& rhs, Scalar proper_trace, int pad,
                                       Scalar min_inv_cond, Eigen::Matrix<Scalar, N, 1>& x);

/// conditionedSpdSolve in two halves, for a caller that keeps the factor (RedistributionCache): the
/// Cholesky factor l of M and the conditioning test (true iff both pass), then the two triangular solves
/// with l (false if x is not finite). conditionedSpdSolve is exactly spdFactorise && spdSolveFactorised.
/// Loops: ≤ N³ and ≤ N² inner steps. No heap.
template <int N>
[[nodiscard]] bool spdFactorise(const Eigen::Matrix<Scalar, N, N>& m, Scalar proper_trace, int pad,
                                Scalar min_inv_cond, Eigen::Matrix<Scalar, N, N>& l);
template <int N>
[[nodiscard]] bool spdSolveFactorised(const Eigen::Matrix<Scalar, N, N>& l,
                                      const Eigen::Matrix<Scalar, N, 1>& rhs, Eigen::Matrix<Scalar, N, 1>& x);

extern template bool spdFactorise<kDof>(const Eigen::Matrix<Scalar, kDof, kDof>&, Scalar, int, Scalar,
                                        Eigen::Matrix<Scalar, kDof, kDof>&);
extern template bool spdFactorise<kMaxThrusters>(const Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&,
                                                 Scalar, int, Scalar,
                                                 Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&);
extern template bool spdSolveFactorised<kDof>(const Eigen::Matrix<Scalar, kDof, kDof>&,
                                              const Eigen::Matrix<Scalar, kDof, 1>&,
                                              Eigen::Matrix<Scalar, kDof, 1>&);
extern template bool spdSolveFactorised<kMaxThrusters>(
    const Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&,
    const Eigen::Matrix<Scalar, kMaxThrusters, 1>&, Eigen::Matrix<Scalar, kMaxThrusters, 1>&);
extern template bool conditionedSpdSolve<kDof>(const Eigen::Matrix<Scalar, kDof, kDof>&,
                                               const Eigen::Matrix<Scalar, kDof, 1>&, Scalar, int, Scalar,
                                               Eigen::Matrix<Scalar, kDof, 1>&);
extern template bool conditionedSpdSolve<kMaxThrusters>(
    const Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&,
    const Eigen::Matrix<Scalar, kMaxThrusters, 1>&, Scalar, int, Scalar,
    Eigen::Matrix<Scalar, kMaxThrusters, 1>&);

}  // namespace auv::core
