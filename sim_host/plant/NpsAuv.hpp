// NpsAuv.hpp — the NPS AUV II (Healey & Lienard 1993) as coded in Fossen's MSS npsauv.m @736a3d1:
// 17 states (ν, η, four fin angles, shaft speed), 5 commands, first-order actuators, optional current.
// This is the validation form of the plant (golden-tested against Octave); the closed loop drives the
// wrench form NpsAuvWrench, which shares the hull (NpsAuvHull).
#pragma once

#include "sim_host/plant/NpsAuvHull.hpp"
#include "sim_host/plant/NpsAuvTypes.hpp"

namespace auv::sim {

class NpsAuv {
 public:
  explicit NpsAuv(const NpsAuvConfig& config = {});

  /// ẋ = f(x, ui, current) exactly as npsauv.m (kMss) or with the documented fixes (kCorrected).
  /// Kept as coded in both variants (docs/nps-auv-model.md §5.1, §5.2, §6 item 3): the actuator state is
  /// clamped only where it is used (the state itself is not bounded), surge resistance is r2·Cd0·u_r² (wrong
  /// sign when backing), the propulsion terms use absolute u with the 1e-10 guard (finite at u = 0 without
  /// current, but they blow up near u = 0 with a current), sign(0) = 0. Attitude rates use
  /// core::eulerRateTransform, whose |cos θ| floor (1e-6) only differs from MSS Tzyx within ~1e-6 rad of
  /// θ = ±90°, where MSS itself errors or returns ~1e6-scale rates. O(1), no allocation.
  [[nodiscard]] State17 derivative(const State17& x, const Input5& ui, const NpsCurrent& current) const;

  [[nodiscard]] const Matrix6& massMatrix() const { return hull_.massMatrix(); }
  [[nodiscard]] const Matrix6& massMatrixInverse() const { return hull_.massMatrixInverse(); }
  [[nodiscard]] const NpsAuvHull& hull() const { return hull_; }

  /// Actuator limits used by sat(): 20° for the four fins [rad], 1500 rpm for the shaft.
  [[nodiscard]] const Input5& actuatorLimits() const { return limits_; }

 private:
  NpsAuvHull hull_;
  Input5 limits_;
};

}  // namespace auv::sim
