// NpsAuvWrench.hpp — the NPS AUV II "controlled by forces and moments" (the seed paper's simulation,
// docs/nps-auv-model.md §7): 12 states (η, ν), a generalized force τ ∈ R⁶ at CO applied directly to the same
// hull as NpsAuv (same M, X_h..N_h, cross-flow, restoring, same variant switch), without the fin/propeller
// model.
//
// Hull resistance: in npsauv.m the only surge resistance lives inside the propulsion term
// (r2·u_r²·Xprop = thrust − r2·Cd0·u_r²). Dropping tau_control would leave surge undamped, so this
// form keeps X_res = −r2·Cd0·u_r·|u_r| = −55.425·u_r·|u_r| [N] (equals MSS's zero-thrust resistance for
// u_r > 0, and opposes motion when backing; docs/nps-auv-model.md §7). The epsilon terms (Zqn, Mqn, Kpn, …)
// vanish at the self-propulsion point and are not kept. Steady surge under τ_X: u = sqrt(τ_X/55.425).
//
// ν̇ = Dnu_c + M⁻¹(τ + X_res + hull terms) is affine in τ with slope M⁻¹, so a computed-torque law is
// τ = M·(ν̇_des − nuDot(η, ν, 0, c)).
#pragma once

#include "sim_host/plant/NpsAuvHull.hpp"
#include "sim_host/plant/NpsAuvTypes.hpp"
#include "sim_host/plant/PlantState.hpp"

namespace auv::sim {

class NpsAuvWrench {
 public:
  /// `mismatch` perturbs the hull (NpsAuvHull) and scales the surge resistance by its damping factor.
  explicit NpsAuvWrench(const NpsAuvConfig& config = {}, const PlantMismatch& mismatch = {});

  /// Rigid-body + added mass M at CO (constant, symmetric positive definite). [kg, kg m, kg m²]
  [[nodiscard]] const Matrix6& massMatrix() const { return hull_.massMatrix(); }
  [[nodiscard]] const Matrix6& massMatrixInverse() const { return hull_.massMatrixInverse(); }

  /// ν̇ for pose η, body velocity ν (absolute), wrench τ at CO [N, N m] and current c. O(1).
  [[nodiscard]] Vector6 nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                              const NpsCurrent& current) const;

  /// η̇ = J(η)·ν. T(θ) uses core::eulerRateTransform, which floors |cos θ| at core::kMinCosPitch (1e-6,
  /// sign kept) so the Euler singularity at θ = ±90° gives large but finite rates instead of inf/NaN.
  [[nodiscard]] Vector6 etaDot(const Vector6& eta, const Vector6& nu) const;

  /// Full state derivative for an integrator: [η̇; ν̇], the same bits as etaDot and nuDot, with the
  /// attitude's sines and cosines evaluated once for both (J(η) and the restoring forces).
  [[nodiscard]] State12 derivative(const State12& x, const Vector6& tau, const NpsCurrent& current) const;

  /// Surge resistance X_res(u_r) = −r2·Cd0·u_r·|u_r| [N].
  [[nodiscard]] Scalar surgeResistance(Scalar u_r_mps) const;

  /// r2·Cd0 = 55.42508125 [N s²/m²] (× the mismatch's damping factor).
  [[nodiscard]] Scalar surgeResistanceCoefficient() const { return resistance_coefficient_; }

  [[nodiscard]] const NpsAuvHull& hull() const { return hull_; }

 private:
  /// nuDot with roll and pitch given by their sines and cosines.
  [[nodiscard]] Vector6 nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                              const NpsCurrent& current, const core::EulerTrig& trig) const;

  NpsAuvHull hull_;
  Scalar resistance_coefficient_;
};

}  // namespace auv::sim
