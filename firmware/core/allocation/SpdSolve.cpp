// SpdSolve.cpp — see SpdSolve.hpp.
#include "core/allocation/SpdSolve.hpp"

#include <cmath>

namespace auv::core {

static_assert(kMaxThrusters != kDof, "the two explicit instantiations below must differ");

template <int N>
bool spdFactorise(const Eigen::Matrix<Scalar, N, N>& m, Scalar proper_trace, int pad, Scalar min_inv_cond,
                  Eigen::Matrix<Scalar, N, N>& l) {
  // Cholesky, column by column: N columns × ≤ N rows × ≤ N terms.
  l.setZero();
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
  return std::isfinite(inv_norm2) && inv_norm2 * proper_trace * min_inv_cond < 1.0;
}

template <int N>
bool spdSolveFactorised(const Eigen::Matrix<Scalar, N, N>& l, const Eigen::Matrix<Scalar, N, 1>& rhs,
                        Eigen::Matrix<Scalar, N, 1>& x) {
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

template <int N>
bool conditionedSpdSolve(const Eigen::Matrix<Scalar, N, N>& m, const Eigen::Matrix<Scalar, N, 1>& rhs,
                         Scalar proper_trace, int pad, Scalar min_inv_cond, Eigen::Matrix<Scalar, N, 1>& x) {
  Eigen::Matrix<Scalar, N, N> l;
  return spdFactorise<N>(m, proper_trace, pad, min_inv_cond, l) && spdSolveFactorised<N>(l, rhs, x);
}

template bool spdFactorise<kDof>(const Eigen::Matrix<Scalar, kDof, kDof>&, Scalar, int, Scalar,
                                 Eigen::Matrix<Scalar, kDof, kDof>&);
template bool spdFactorise<kMaxThrusters>(const Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&, Scalar,
                                          int, Scalar, Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&);
template bool spdSolveFactorised<kDof>(const Eigen::Matrix<Scalar, kDof, kDof>&,
                                       const Eigen::Matrix<Scalar, kDof, 1>&,
                                       Eigen::Matrix<Scalar, kDof, 1>&);
template bool spdSolveFactorised<kMaxThrusters>(const Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&,
                                                const Eigen::Matrix<Scalar, kMaxThrusters, 1>&,
                                                Eigen::Matrix<Scalar, kMaxThrusters, 1>&);
template bool conditionedSpdSolve<kDof>(const Eigen::Matrix<Scalar, kDof, kDof>&,
                                        const Eigen::Matrix<Scalar, kDof, 1>&, Scalar, int, Scalar,
                                        Eigen::Matrix<Scalar, kDof, 1>&);
template bool conditionedSpdSolve<kMaxThrusters>(const Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>&,
                                                 const Eigen::Matrix<Scalar, kMaxThrusters, 1>&, Scalar, int,
                                                 Scalar, Eigen::Matrix<Scalar, kMaxThrusters, 1>&);

}  // namespace auv::core
