// Redistribution.cpp — see Redistribution.hpp.
#include "core/allocation/Redistribution.hpp"

#include <array>

#include "core/allocation/SpdSolve.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"

namespace auv::core {
namespace {

using Matrix8 = Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>;

}  // namespace

ThrusterVector weightedFreeSolve(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                 ThrusterMask free, const Vector6& r) {
  EffectivenessMatrix bs = EffectivenessMatrix::Zero();
  ThrusterVector in_set = ThrusterVector::Zero();
  int n_free = 0;
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (inMask(free, i)) {
      bs.col(i) = b.col(i) * inv_sqrt_w(i);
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
      if (inMask(free, i)) {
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
    static_cast<void>(weightedPseudoInverse(b, inv_sqrt_w, free, p_free));
    return p_free * r;  // rows of p_free outside the free set are zero
  }
  return inv_sqrt_w.cwiseProduct(y).cwiseProduct(in_set);
}

ThrusterVector redistribute(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                            ThrusterMask enabled, int iterations, const Vector6& tau,
                            const ThrusterVector& f_u, const ThrusterVector& lo, const ThrusterVector& hi) {
  return redistributeWith(b, enabled, iterations, tau, f_u, lo, hi, [&](ThrusterMask free, const Vector6& r) {
    return weightedFreeSolve(b, inv_sqrt_w, free, r);
  });
}

}  // namespace auv::core
