// RedistributionCache.cpp — see RedistributionCache.hpp. The factorisation and the solves below are
// conditionedSpdSolve (SpdSolve.cpp) split in two, and freeSolve/redistribute are weightedFreeSolve/
// redistribute (Redistribution.cpp) with the factorisation looked up: the same operations in the same order
// on the same values, so the same bits.
#include "core/allocation/RedistributionCache.hpp"

#include <cmath>

#include "core/allocation/Redistribution.hpp"
#include "core/allocation/SpdSolve.hpp"

namespace auv::core {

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
    e.fast = spdFactorise<kDof>(g, g.trace(), 0, kFastSolveMinInvCond, l6);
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
    e.fast = spdFactorise<kMaxThrusters>(h, trace, kMaxThrusters - e.n_free, kFastSolveMinInvCond, e.l);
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
    if (!spdSolveFactorised<kDof>(l6, r, x)) {
      return weightedFreeSolve(b, inv_sqrt_w, free, r);
    }
    y = e.cols.transpose() * x;
  } else {
    ThrusterVector x = ThrusterVector::Zero();
    if (!spdSolveFactorised<kMaxThrusters>(e.l, e.cols.transpose() * r, x)) {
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
  return redistributeWith(b, enabled, iterations, tau, f_u, lo, hi, [&](ThrusterMask free, const Vector6& r) {
    return freeSolve(b, inv_sqrt_w, free, r);
  });
}

}  // namespace auv::core
