// RedistributionCache.hpp — redistribute() (Redistribution.hpp) with the free-set factorisations kept
// between calls. Each pass of the redistributed pseudo-inverse solves a normal-matrix system whose matrix
// depends only on the free set (B, W fixed), not on the wrench: its Cholesky factor and conditioning test
// (SpdSolve.hpp) are most of the stage's cost and come out the same every tick the same thrusters saturate.
// This class computes them once per free set, with the same arithmetic, and redoes only the two
// triangular solves; the result is the same, bit for bit, as redistribute() (RedistributionCacheTest).
//
// Cost and bound: a pass with a cached free set costs the right-hand side, two triangular solves (≤ 2·8²/2
// steps) and the back-transformation instead of a Cholesky (≤ 8³/6) plus ‖L⁻¹‖_F² (≤ 8³/6) on top; a miss
// costs one factorisation as before. kEntries = kMaxThrusters entries (one call's passes all fit), each
// ~1 KiB, replaced round-robin. Fixed storage, no heap, bounded loops (as redistribute()).
#pragma once

#include <array>
#include <cstdint>

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"

namespace auv::core {

class RedistributionCache {
 public:
  /// Forgets every factorisation. Call whenever b or inv_sqrt_w (of the calls below) change.
  void clear();

  /// = redistribute(b, inv_sqrt_w, enabled, iterations, tau, f_u, lo, hi), bit for bit, provided b and
  /// inv_sqrt_w are the same as in every call since the last clear(). Loops as redistribute(): ≤ iterations
  /// passes, each ≤ kMaxThrusters entry tests and one free-set solve.
  [[nodiscard]] ThrusterVector redistribute(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                            ThrusterMask enabled, int iterations, const Vector6& tau,
                                            const ThrusterVector& f_u, const ThrusterVector& lo,
                                            const ThrusterVector& hi);

  /// = weightedFreeSolve(b, inv_sqrt_w, free, r) (Redistribution.hpp), bit for bit, under the same proviso.
  [[nodiscard]] ThrusterVector freeSolve(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w,
                                         ThrusterMask free, const Vector6& r);

  [[nodiscard]] int hits() const { return hits_; }      //!< free-set solves served from the cache
  [[nodiscard]] int misses() const { return misses_; }  //!< free-set solves that factorised

  static constexpr int kEntries = kMaxThrusters;

 private:
  using Matrix8 = Eigen::Matrix<Scalar, kMaxThrusters, kMaxThrusters>;

  struct Entry {
    EffectivenessMatrix cols = EffectivenessMatrix::Zero();  //!< B_s (≥ 6 free) or the packed free columns
    Matrix8 l = Matrix8::Zero();  //!< Cholesky factor (top-left 6×6 when ≥ 6 free)
    ThrusterVector in_set = ThrusterVector::Zero();
    std::array<int, kMaxThrusters> order{};  //!< free thrusters in index order (< 6 free)
    ThrusterMask free = 0U;
    int n_free = 0;
    bool valid = false;
    bool fast = false;  //!< the Cholesky path was accepted (else weightedFreeSolve's SVD decides)
  };

  Entry& entryFor(const EffectivenessMatrix& b, const ThrusterVector& inv_sqrt_w, ThrusterMask free);

  std::array<Entry, kEntries> entries_{};
  int next_ = 0;
  int hits_ = 0;
  int misses_ = 0;
};

}  // namespace auv::core
