// WeightedPseudoInverse.cpp — see WeightedPseudoInverse.hpp.
#include "core/allocation/WeightedPseudoInverse.hpp"

#include <Eigen/SVD>

namespace auv::core {
namespace {

using Matrix8 = Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>;

}  // namespace

int weightedPseudoInverse(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w, ThrusterMask mask,
                          PseudoInverse& pinv) {
  EffectivenessMatrix bs = EffectivenessMatrix::Zero();  // B W^{-1/2} over the masked columns
  for (int i = 0; i < kMaxThrusters; ++i) {
    if (inMask(mask, i)) {
      bs.col(i) = b.col(i) * inv_sqrt_w(i);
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
  pinv = inv_sqrt_w.asDiagonal() * pinv;
  return r;
}

int weightedNullBasis(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w, ThrusterMask mask,
                      const PseudoInverse& pinv, NullBasis& basis) {
  // Null space of B over the set, in the scaled variable y = W^{1/2} f:
  // Π = E − W^{1/2} P B W^{-1/2} is the orthogonal projector onto it (E = diag(mask)).
  Matrix8 e = Matrix8::Zero();
  for (int i = 0; i < kMaxThrusters; ++i) {
    e(i, i) = inMask(mask, i) ? 1.0 : 0.0;
  }
  const ThrusterVector sqrt_w = inv_sqrt_w.cwiseInverse();
  // P·B by coefficients (lazyProduct): 8×6·6×8 is above Eigen's coefficient-product threshold and would go
  // through the blocked GEMM kernel, whose workspace has a malloc fallback (see weightedPseudoInverse).
  Matrix8 proj = e - sqrt_w.asDiagonal() * pinv.lazyProduct(b) * inv_sqrt_w.asDiagonal();
  const Matrix8 sym = 0.5 * (proj + proj.transpose());
  // Eigenvectors of the symmetric projector by the square Jacobi SVD (EffectivenessSvd), not
  // SelfAdjointEigenSolver: its Householder tridiagonalisation runs Eigen's general GEMV/symmetric-product
  // kernels on dynamic-size blocks, which link the same malloc fallback. For a symmetric positive
  // semi-definite matrix the singular values are the eigenvalues (here 0 or 1) and V's columns its
  // eigenvectors; any orthonormal basis of the eigenvalue-1 space serves the LP (‖z‖ is basis-invariant).
  const EffectivenessSvd eig(sym, Eigen::ComputeFullV);
  basis.setZero();
  int nullity = 0;
  for (int i = 0; i < kMaxThrusters && nullity < kMaxNullity; ++i) {  // singular values descending
    if (eig.singularValues()(i) > 0.5) {
      basis.col(nullity) = inv_sqrt_w.asDiagonal() * eig.matrixV().col(i);
      ++nullity;
    }
  }
  return nullity;
}

}  // namespace auv::core
