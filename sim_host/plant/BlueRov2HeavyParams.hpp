// BlueRov2HeavyParams.hpp — the rigid-body, added-mass, damping and hydrostatic parameters of the
// BlueROV2 Heavy (8 × T200) as identified by von Benzon et al. 2022 (JMSE 10(12):1898, Table A1), so that
// the plant model (BlueRov2Heavy) and a config loader share one set of named, sourced numbers.
//
// Source of every number below: docs/bluerov2-heavy.md §2, read from ViktorNfa/bluerov2_dynamics
// @aafc093b (`fossen/BlueROV2_wrench.py` for the signs), cross-checked with AndreasKing-Goks/0_THESIS
// `RESULTS/Util/BlueROV2_param.m` @a3a33472. Hydrodynamic derivatives use Fossen's sign convention:
// added-mass and damping derivatives are NEGATIVE (a force opposing the motion).
#pragma once

#include "core/Types.hpp"

namespace auv::sim {

using core::Scalar;
using core::Vector3;
using core::Vector6;

namespace bluerov2heavy {

// --- Environment of the identification (fresh-water tank) -----------------------------------------
inline constexpr Scalar kWaterDensity_kg_m3 = 1000.0;  //!< ρ [kg/m³], von Benzon 2022 Table A1
inline constexpr Scalar kGravity_m_s2 = 9.82;          //!< g [m/s²], von Benzon 2022 Table A1

// --- Rigid body ---------------------------------------------------------------------------------------
inline constexpr Scalar kMass_kg = 13.5;               //!< m [kg], von Benzon 2022 Table A1
inline constexpr Scalar kDisplacedVolume_m3 = 0.0134;  //!< ∇ [m³], von Benzon 2022 Table A1
inline constexpr Scalar kIxx_kg_m2 = 0.26;             //!< I_x [kg m²], von Benzon 2022 Table A1
inline constexpr Scalar kIyy_kg_m2 = 0.23;             //!< I_y [kg m²], von Benzon 2022 Table A1
inline constexpr Scalar kIzz_kg_m2 = 0.37;             //!< I_z [kg m²], von Benzon 2022 Table A1
/// W = m g = 132.57 N; B = ρ g ∇ = 131.588 N (the vehicle is ≈ 0.98 N heavy). [N]
inline constexpr Scalar kWeight_n = kMass_kg * kGravity_m_s2;
inline constexpr Scalar kBuoyancy_n = kWaterDensity_kg_m3 * kGravity_m_s2 * kDisplacedVolume_m3;
/// Centre of buoyancy relative to CO (body FRD): r_b = (0, 0, −0.01) m, i.e. 1 cm above CO. CG at CO.
inline constexpr Scalar kCbX_m = 0.0;
inline constexpr Scalar kCbY_m = 0.0;
inline constexpr Scalar kCbZ_m = -0.01;

// --- Added mass (Fossen sign, negative) ---------------------------------------------------------------
inline constexpr Scalar kXudot_kg = -6.36;      //!< X_u̇ [kg], von Benzon 2022 Table A1
inline constexpr Scalar kYvdot_kg = -7.12;      //!< Y_v̇ [kg]
inline constexpr Scalar kZwdot_kg = -18.68;     //!< Z_ẇ [kg]
inline constexpr Scalar kKpdot_kg_m2 = -0.189;  //!< K_ṗ [kg m²]
inline constexpr Scalar kMqdot_kg_m2 = -0.135;  //!< M_q̇ [kg m²]
inline constexpr Scalar kNrdot_kg_m2 = -0.222;  //!< N_ṙ [kg m²]

// --- Linear damping (Fossen sign, negative) -----------------------------------------------------------
inline constexpr Scalar kXu_n_s_m = -13.7;  //!< X_u [N s/m], von Benzon 2022 Table A1
inline constexpr Scalar kYv_n_s_m = 0.0;    //!< Y_v [N s/m]
inline constexpr Scalar kZw_n_s_m = -33.0;  //!< Z_w [N s/m]
inline constexpr Scalar kKp_n_m_s = 0.0;    //!< K_p [N m s/rad]
inline constexpr Scalar kMq_n_m_s = -0.8;   //!< M_q [N m s/rad]
inline constexpr Scalar kNr_n_m_s = 0.0;    //!< N_r [N m s/rad]

// --- Quadratic damping (Fossen sign, negative) --------------------------------------------------------
inline constexpr Scalar kXuu_n_s2_m2 = -141.0;  //!< X_|u|u [N s²/m²], von Benzon 2022 Table A1
inline constexpr Scalar kYvv_n_s2_m2 = -217.0;  //!< Y_|v|v [N s²/m²]
inline constexpr Scalar kZww_n_s2_m2 = -190.0;  //!< Z_|w|w [N s²/m²]
inline constexpr Scalar kKpp_n_m_s2 = -1.19;    //!< K_|p|p [N m s²/rad²]
inline constexpr Scalar kMqq_n_m_s2 = -0.47;    //!< M_|q|q [N m s²/rad²]
inline constexpr Scalar kNrr_n_m_s2 = -1.5;     //!< N_|r|r [N m s²/rad²]

}  // namespace bluerov2heavy

/// Parameters of the BlueRov2Heavy plant. Defaults are von Benzon et al. 2022 (constants above).
/// The CG is at CO (r_g = 0), which the model's C_RB form relies on.
struct BlueRov2HeavyParams {
  Scalar mass_kg = bluerov2heavy::kMass_kg;  //!< m [kg]
  Vector3 inertia_kg_m2{bluerov2heavy::kIxx_kg_m2, bluerov2heavy::kIyy_kg_m2,
                        bluerov2heavy::kIzz_kg_m2};  //!< diag(I_x, I_y, I_z) about CO [kg m²]
  /// [X_u̇ Y_v̇ Z_ẇ K_ṗ M_q̇ N_ṙ], Fossen sign (≤ 0) [kg, kg m²]
  Vector6 added_mass{(Vector6() << bluerov2heavy::kXudot_kg, bluerov2heavy::kYvdot_kg,
                      bluerov2heavy::kZwdot_kg, bluerov2heavy::kKpdot_kg_m2, bluerov2heavy::kMqdot_kg_m2,
                      bluerov2heavy::kNrdot_kg_m2)
                         .finished()};
  /// [X_u Y_v Z_w K_p M_q N_r], Fossen sign (≤ 0) [N s/m, N m s/rad]
  Vector6 linear_damping{(Vector6() << bluerov2heavy::kXu_n_s_m, bluerov2heavy::kYv_n_s_m,
                          bluerov2heavy::kZw_n_s_m, bluerov2heavy::kKp_n_m_s, bluerov2heavy::kMq_n_m_s,
                          bluerov2heavy::kNr_n_m_s)
                             .finished()};
  /// [X_|u|u Y_|v|v Z_|w|w K_|p|p M_|q|q N_|r|r], Fossen sign (≤ 0) [N s²/m², N m s²/rad²]
  Vector6 quadratic_damping{(Vector6() << bluerov2heavy::kXuu_n_s2_m2, bluerov2heavy::kYvv_n_s2_m2,
                             bluerov2heavy::kZww_n_s2_m2, bluerov2heavy::kKpp_n_m_s2,
                             bluerov2heavy::kMqq_n_m_s2, bluerov2heavy::kNrr_n_m_s2)
                                .finished()};
  Scalar weight_n = bluerov2heavy::kWeight_n;                                         //!< W [N]
  Scalar buoyancy_n = bluerov2heavy::kBuoyancy_n;                                     //!< B [N]
  Vector3 cb_m{bluerov2heavy::kCbX_m, bluerov2heavy::kCbY_m, bluerov2heavy::kCbZ_m};  //!< r_b [m], FRD
};

}  // namespace auv::sim
