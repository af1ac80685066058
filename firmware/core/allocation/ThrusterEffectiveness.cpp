// ThrusterEffectiveness.cpp — B = [d_i; r_i × d_i] from the layout, its masked rank, layout checks.
#include "core/allocation/ThrusterEffectiveness.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "core/allocation/ThrustCurve.hpp"

namespace auv::core {
namespace {
static_assert(kMaxThrusters <= 32, "ThrusterMask is a 32-bit mask");
constexpr Scalar kUnitDirectionTolerance = 1e-6;  //!< |‖d‖ − 1| allowed [-]
}  // namespace

ThrusterMask firstThrustersMask(int count) {
  const int n = std::clamp(count, 0, kMaxThrusters);
  return n >= 32 ? ~ThrusterMask{0U} : ((ThrusterMask{1U} << static_cast<unsigned>(n)) - 1U);
}

EffectivenessMatrix buildEffectiveness(const ThrusterLayout& layout) {
  EffectivenessMatrix b = EffectivenessMatrix::Zero();
  const int n = std::clamp(layout.count, 0, kMaxThrusters);
  for (int i = 0; i < n; ++i) {
    const ThrusterParams& t = layout.thrusters[static_cast<std::size_t>(i)];
    b.block<3, 1>(0, i) = t.direction;
    b.block<3, 1>(3, i) = t.position_m.cross(t.direction);
  }
  return b;
}

int effectivenessRank(const EffectivenessMatrix& b, ThrusterMask mask) {
  EffectivenessMatrix masked = EffectivenessMatrix::Zero();
  for (int i = 0; i < kMaxThrusters; ++i) {
    if ((mask >> static_cast<unsigned>(i)) & 1U) {
      masked.col(i) = b.col(i);
    }
  }
  // Fixed-size square Jacobi SVD of [B; 0] (EffectivenessSvd, ThrusterEffectiveness.hpp: no QR
  // preconditioner, so no blocked product and no heap fallback linked in). Singular values only; the first
  // kDof are B's.
  const EffectivenessSvd svd(padToSquare(masked));
  const EffectivenessSvd::SingularValuesType& sv = svd.singularValues();  // 8 values, B's first
  const Scalar largest = sv(0);
  if (!(largest > 0.0)) {
    return 0;
  }
  int rank = 0;
  for (int i = 0; i < kDof; ++i) {
    if (sv(i) > kEffectivenessRankTolerance * largest) {
      ++rank;
    }
  }
  return rank;
}

bool layoutValid(const ThrusterLayout& layout) {
  if (layout.count < 1 || layout.count > kMaxThrusters) {
    return false;
  }
  for (int i = 0; i < layout.count; ++i) {
    const ThrusterParams& t = layout.thrusters[static_cast<std::size_t>(i)];
    if (!t.position_m.allFinite() || !t.direction.allFinite()) {
      return false;
    }
    if (std::abs(t.direction.norm() - 1.0) > kUnitDirectionTolerance || !thrustCurveValid(t)) {
      return false;
    }
  }
  return true;
}

Scalar rmsLeverArm(const ThrusterLayout& layout) {
  const int n = std::clamp(layout.count, 0, kMaxThrusters);
  if (n == 0) {
    return 0.0;
  }
  Scalar sum_m2 = 0.0;
  for (int i = 0; i < n; ++i) {
    sum_m2 += layout.thrusters[static_cast<std::size_t>(i)].position_m.squaredNorm();
  }
  return std::sqrt(sum_m2 / static_cast<Scalar>(n));
}

}  // namespace auv::core
