// BlueRov2Heavy.hpp — 6-DOF rigid-body + hydrodynamic model of the BlueROV2 Heavy (von Benzon et al.
// 2022), the second, real vehicle of the plant simulator (docs/simulator.md §1, docs/bluerov2-heavy.md §2).
// Same call shape as the NPS AUV model so the closed loop treats both alike.
//
// Equations of motion (Fossen 2021, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed.,
// Ch. 3, 6 and §10.3; body frame at CO, CG at CO):
//   M_RB ν̇ + C_RB(ν) ν + M_A ν̇_r + C_A(ν_r) ν_r + D(ν_r) ν_r + g(η) = τ,   η̇ = J(η) ν
// with ν_r = ν − ν_c, ν_c = [R(Θ)ᵀ v_c^n; 0] for an irrotational, constant NED current v_c^n.
// For such a current ν̇_c = [−ω × v_c^b; 0] and M_RB ν̇ + C_RB(ν) ν ≡ M_RB ν̇_r + C_RB(ν_r) ν_r
// (Fossen 2021 §10.3; it holds here for the standard C_RB form because with r_g = 0 the
// product C_RB(ν)ν = [m ω×v; ω×I ω] differs from C_RB(ν_r)ν_r by exactly m ω×v_c = −M_RB,11 v̇_c).
// The model therefore integrates the relative form
//   ν̇ = ν̇_c + M⁻¹ (τ − C(ν_r) ν_r − D(ν_r) ν_r − g(η)),   M = M_RB + M_A,  C = C_RB + C_A,
// i.e. C_RB is evaluated at ν_r (the same choice as MSS's npsauv/remus100 and its `Dnu_c` term, but with the
// full 3-D current rotated by R(Θ)ᵀ instead of yaw only). Without current ν_r = ν and both forms coincide.
// τ is the control wrench at CO [X Y Z (N), K M N (N m)].
#pragma once

#include "core/Kinematics.hpp"
#include "core/Types.hpp"
#include "sim_host/plant/BlueRov2HeavyParams.hpp"
#include "sim_host/plant/PlantState.hpp"

namespace auv::sim {

using core::Matrix3;
using core::Matrix6;

class BlueRov2Heavy {
 public:
  /// Model with the von Benzon et al. 2022 parameters.
  BlueRov2Heavy();
  explicit BlueRov2Heavy(const BlueRov2HeavyParams& params);

  [[nodiscard]] const BlueRov2HeavyParams& params() const { return params_; }

  /// M = M_RB + M_A = diag(m − X_u̇, m − Y_v̇, m − Z_ẇ, I_x − K_ṗ, I_y − M_q̇, I_z − N_ṙ) (constant, SPD).
  [[nodiscard]] const Matrix6& massMatrix() const { return mass_; }
  /// M⁻¹ (diagonal, precomputed).
  [[nodiscard]] const Matrix6& massMatrixInverse() const { return mass_inverse_; }

  /// Rigid-body Coriolis/centripetal matrix, Fossen's standard form for r_g = 0:
  /// C_RB(ν) = [0, −m S(ν₁); −m S(ν₁), −S(I_b ν₂)]. Skew-symmetric.
  [[nodiscard]] Matrix6 rigidBodyCoriolis(const Vector6& nu) const;
  /// Added-mass Coriolis matrix for diagonal M_A = −diag(X_u̇ … N_ṙ):
  /// C_A(ν) = [0, −S(A₁₁ ν₁); −S(A₁₁ ν₁), −S(A₂₂ ν₂)] (Fossen 2021 Ch. 6). Skew-symmetric.
  [[nodiscard]] Matrix6 addedMassCoriolis(const Vector6& nu) const;
  /// C(ν) = C_RB(ν) + C_A(ν).
  [[nodiscard]] Matrix6 coriolis(const Vector6& nu) const;

  /// D(ν_r) = −diag(X_u + X_|u|u |u_r|, …, N_r + N_|r|r |r|) (positive semi-definite).
  [[nodiscard]] Matrix6 damping(const Vector6& nu_r) const;

  /// Fossen gvect: g(η) for W, B, r_g = 0, r_b; η = [x y z φ θ ψ]. τ_hydrostatic = −g(η).
  [[nodiscard]] Vector6 restoring(const Vector6& eta) const;

  /// Body-frame current ν_c = [R(Θ)ᵀ v_c^n; 0, 0, 0] [m/s].
  [[nodiscard]] Vector6 bodyCurrent(const Vector6& eta, const Vector3& current_ned_m_s) const;

  /// ν̇ for pose η, velocity ν, control wrench τ at CO and a constant NED current [m/s]. Affine in τ with
  /// slope M⁻¹. O(1), no allocation.
  [[nodiscard]] Vector6 nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                              const Vector3& current_ned_m_s) const;

  /// η̇ = J(η) ν (core::jacobian; T_zyx guarded at θ = ±90°).
  [[nodiscard]] Vector6 etaDot(const Vector6& eta, const Vector6& nu) const;

  /// [η̇; ν̇] for x = [η; ν]: the same bits as etaDot and nuDot, with the attitude's sines and cosines
  /// evaluated once for J(η), the body current and the restoring forces. O(1), no allocation.
  [[nodiscard]] State12 derivative(const State12& x, const Vector6& tau,
                                   const Vector3& current_ned_m_s) const;

 private:
  [[nodiscard]] Vector6 restoring(const core::EulerTrig& trig) const;
  /// nuDot for the pose whose sines and cosines are `trig` and whose rotation is r = R(Θ).
  [[nodiscard]] Vector6 nuDot(const Vector6& nu, const Vector6& tau, const Vector3& current_ned_m_s,
                              const core::EulerTrig& trig, const Matrix3& r) const;

  BlueRov2HeavyParams params_;
  Matrix6 mass_;
  Matrix6 mass_inverse_;
  Vector3 added_mass_linear_kg_;      //!< diag(A₁₁) = −[X_u̇ Y_v̇ Z_ẇ] [kg]
  Vector3 added_mass_angular_kg_m2_;  //!< diag(A₂₂) = −[K_ṗ M_q̇ N_ṙ] [kg m²]
};

}  // namespace auv::sim
