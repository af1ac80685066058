// RedistributionCache.cpp — see RedistributionCache.hpp. The factorisation and the solves below are
// conditionedSpdSolve (SpdSolve.cpp) split in two, and freeSolve/redistribute are weightedFreeSolve/
// redistribute (Redistribution.cpp) with the factorisation looked up: the same operations in the same order
// on the same values, so the same bits.
#include "core/allocation/RedistributionCache.hpp"

#include <cmath>

#include "core/allocation/Redistribution.hpp"

namespace auv::core {
namespace {

/// conditionedSpdSolve's Cholesky and conditioning test: true (l the factor) if M is positive definite
/// and 1/(‖L⁻¹‖_F²·tr M) > min_inv_cond. ≤ N³ inner steps each.
template <int N>
bool factorise(const Eigen::Matrix<Scalar, N, N>& m, Scalar proper_trace, int pad, Scalar min_inv_cond,
               Eigen::Matrix<Scalar, N, N>& l) {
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
  inv_norm2 -= static_cast<Scalar>(pad);
  return std::isfinite(inv_norm2) && inv_norm2 * proper_trace * min_inv_cond < 1.0;
}

/// conditionedSpdSolve's two triangular solves with the factor l: L z = rhs, Lᵀ x = z; false if x is not
/// finite. ≤ N² steps.
template <int N>
bool solveFactorised(const Eigen::Matrix<Scalar, N, N>& l, const Eigen::Matrix<Scalar, N, 1>& rhs,
                     Eigen::Matrix<Scalar, N, 1>& x) {
  Eigen::Matrix<Scalar, N, 1> z = rhs;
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

void RedistributionCache::clear() {
  for (Entry& e : entries_) {
    e.valid = false;
  }
  next_ = 0;
}

RedistributionCache::Entry& RedistributionCache::entryFor(const EffectivenessMatrix& b,
                                                          const ThrusterVector& inv_sqrt_w,
                                                          ThrusterMask free) {
  for (Entry& e : entries_) {  // ≤ kEntries
    if (e.valid && e.free == free) {
      ++hits_;
      return e;
    }
  }
  ++misses_;
  Entry& e = entries_[static_cast<std::size_t>(next_)];
  next_ = (next_ + 1) % kEntries;
  e = Entry{};
  e.valid = true;
  e.free = free;
  // As weightedFreeSolve: the scaled free columns, then the normal matrix of the branch.
  EffectivenessMatrix bs = EffectivenessMatrix::Zero();
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (inMask(free, i)) {
      bs.col(i) = b.col(i) * inv_sqrt_w(i);
      e.in_set(i) = 1.0;
      ++e.n_free;
    }
  }
  if (e.n_free >= kDof) {
    const Matrix6 g = bs.lazyProduct(bs.transpose());
    Matrix6 l6 = Matrix6::Zero();
    e.fast = factorise<kDof>(g, g.trace(), 0, kFastSolveMinInvCond, l6);
    e.l.topLeftCorner<kDof, kDof>() = l6;
    e.cols = bs;
  } else if (e.n_free > 0) {
    int k = 0;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (inMask(free, i)) {
        e.order[static_cast<std::size_t>(k++)] = i;
      }
    }
    EffectivenessMatrix packed = EffectivenessMatrix::Zero();
    for (int j = 0; j < e.n_free; ++j) {
      packed.col(j) = bs.col(e.order[static_cast<std::size_t>(j)]);
    }
    Matrix8 h = packed.transpose().lazyProduct(packed);
    const Scalar trace = h.trace();
    for (int j = e.n_free; j < kMaxThrusters; ++j) {
      h(j, j) = 1.0;
    }
    e.fast = factorise<kMaxThrusters>(h, trace, kMaxThrusters - e.n_free, kFastSolveMinInvCond, e.l);
    e.cols = packed;
  }
  return e;
}

ThrusterVector RedistributionCache::freeSolve(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                              ThrusterMask free, const Vector6& r) {
  const Entry& e = entryFor(b, inv_sqrt_w, free);
  if (!e.fast) {
    return weightedFreeSolve(b, inv_sqrt_w, free, r);  // refused Cholesky or empty set: the SVD path
  }
  ThrusterVector y = ThrusterVector::Zero();
  if (e.n_free >= kDof) {
    const Matrix6 l6 = e.l.topLeftCorner<kDof, kDof>();
    Vector6 x = Vector6::Zero();
    if (!solveFactorised<kDof>(l6, r, x)) {
      return weightedFreeSolve(b, inv_sqrt_w, free, r);
    }
    y = e.cols.transpose() * x;
  } else {
    ThrusterVector x = ThrusterVector::Zero();
    if (!solveFactorised<kMaxThrusters>(e.l, e.cols.transpose() * r, x)) {
      return weightedFreeSolve(b, inv_sqrt_w, free, r);
    }
    for (int j = 0; j < e.n_free; ++j) {
      y(e.order[static_cast<std::size_t>(j)]) = x(j);
    }
  }
  return inv_sqrt_w.cwiseProduct(y).cwiseProduct(e.in_set);
}

ThrusterVector RedistributionCache::redistribute(const EffectivenessMatrix& b,
                                                 const ThrusterVector& inv_sqrt_w, ThrusterMask enabled,
                                                 int iterations, const Vector6& tau,
                                                 const ThrusterVector& f_u, const ThrusterVector& lo,
                                                 const ThrusterVector& hi) {
  ThrusterVector f = f_u;
  ThrusterVector fixed = ThrusterVector::Zero();
  ThrusterMask free = enabled;
  for (int it = 0; it < iterations; ++it) {
    bool violated = false;
    for (int i = 0; i < kMaxThrusters; ++i) {
      if (!inMask(free, i)) {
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
    const Vector6 r = tau - b * fixed;
    f = fixed + freeSolve(b, inv_sqrt_w, free, r);
  }
  return clampToBox(f, lo, hi);
}

}  // namespace auv::core
