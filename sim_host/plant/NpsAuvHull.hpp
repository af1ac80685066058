// NpsAuvHull.hpp — the NPS AUV II hull shared by both plant forms: constant mass matrix M (and M⁻¹),
// hydrodynamic + rigid-body Coriolis terms X_h..N_h, strip-theory cross-flow drag and restoring forces,
// written in the operation order of MSS npsauv.m so the kMss variant matches it to round-off.
// Control forces (fins/propeller, or an external wrench) are added by NpsAuv / NpsAuvWrench.
#pragma once

#include "core/Kinematics.hpp"
#include "core/Types.hpp"
#include "sim_host/plant/NpsAuvTypes.hpp"
#include "sim_host/plant/PlantMismatch.hpp"

namespace auv::sim {

using core::Matrix6;
using core::Vector3;
using core::Vector6;

class NpsAuvHull {
 public:
  /// Prime-system scale factors (Fossen 2021 App. D.2) and the masses, computed once as MSS does.
  struct Scaling {
    Scalar mass_kg{};  //!< [kg] W/g = 5443.425…
    Scalar m_prime{};  //!< [-] mass/r3
    Scalar r2{};       //!< [kg/m] ρ/2·L²
    Scalar r3{};       //!< [kg] ρ/2·L³
    Scalar r4{};       //!< [kg m] ρ/2·L⁴
    Scalar r5{};       //!< [kg m²] ρ/2·L⁵
  };

  /// The three hull contributions to the generalized force at CO, kept apart so callers can add them in
  /// MSS's order (tau_control + tau_hydrodynamic + tau_crossflow + tau_hydrostatic). [N, N m]
  struct Terms {
    Vector6 hydrodynamic;  //!< X_h..N_h (hydrodynamic derivatives + rigid-body Coriolis with ν_r)
    Vector6 crossflow;     //!< ρ/2·[0 −Cy −Cz 0 −Cm −Cn]
    Vector6 hydrostatic;   //!< −g(η)
  };

  /// Body-frame current and its time derivative term Dnu_c (docs/nps-auv-model.md §1).
  struct BodyCurrent {
    Vector3 velocity_mps;  //!< [m/s] (u_c, v_c, w_c)
    Vector6 nu_c_dot;      //!< [m/s², rad/s²] Dnu_c = [v_c·r, −u_c·r, 0, 0, 0, 0]
  };

  /// The mass properties the hull uses: the constants of NpsAuvParameters.hpp with a PlantMismatch applied
  /// (docs/campaign.md §2). [kg, kg m², m, N]
  struct MassProperties {
    Scalar ix_kgm2{}, iy_kgm2{}, iz_kgm2{};     //!< [kg m²] I_x, I_y, I_z
    Scalar ixy_kgm2{}, iyz_kgm2{}, ixz_kgm2{};  //!< [kg m²] products of inertia (nominal)
    Scalar xg_m{}, yg_m{}, zg_m{};              //!< [m] CG w.r.t. CO
    Scalar weight_n{}, buoyancy_n{};            //!< [N] W, B
  };

  /// `mismatch` (default: none) perturbs mass, inertia, added mass, damping and CG once, here.
  explicit NpsAuvHull(const NpsAuvConfig& config, const PlantMismatch& mismatch = {});

  [[nodiscard]] const Matrix6& massMatrix() const { return mass_; }
  [[nodiscard]] const Matrix6& massMatrixInverse() const { return mass_inverse_; }
  [[nodiscard]] const Scaling& scaling() const { return scaling_; }
  [[nodiscard]] const NpsAuvConfig& config() const { return config_; }
  [[nodiscard]] const MassProperties& massProperties() const { return props_; }
  /// The PlantMismatch damping factor (1 nominal): NpsAuvWrench scales its surge resistance by it too.
  [[nodiscard]] Scalar dampingScale() const { return damping_scale_; }

  /// Hull terms for relative linear velocity and absolute angular rate nu_r = [u_r v_r w_r p q r]
  /// ([m/s], [rad/s]) and roll/pitch [rad]. O(1) (11 cross-flow stations).
  [[nodiscard]] Terms terms(const Vector6& nu_r, Scalar roll_rad, Scalar pitch_rad) const;
  /// The same with roll and pitch given by their sines and cosines (the yaw entries are not used): the
  /// plant's RK4 stage evaluates them once for these terms and for η̇ = J(η)ν. O(1).
  [[nodiscard]] Terms terms(const Vector6& nu_r, const core::EulerTrig& trig) const;

  /// Current in BODY: u_c = Vc cos(βVc − ψ), v_c = Vc sin(βVc − ψ), w_c as given; and Dnu_c for rate r.
  [[nodiscard]] static BodyCurrent bodyCurrent(const NpsCurrent& current, Scalar yaw_rad,
                                               Scalar yaw_rate_radps);

  /// MATLAB/Octave sign(): −1, 0 (for ±0) or +1.
  [[nodiscard]] static Scalar matlabSign(Scalar x);

 private:
  /// kUnitDamping: damping_scale_ is 1 (nominal), taken as the constant 1.
  template <bool kUnitDamping>
  [[nodiscard]] Vector6 hydrodynamic(const Vector6& nu_r) const;
  template <bool kUnitDamping>
  [[nodiscard]] Vector6 crossflow(const Vector6& nu_r) const;
  [[nodiscard]] Vector6 hydrostatic(const core::EulerTrig& trig) const;

  NpsAuvConfig config_;
  Scaling scaling_;
  MassProperties props_;
  Scalar damping_scale_;
  Matrix6 mass_;
  Matrix6 mass_inverse_;
};

}  // namespace auv::sim
