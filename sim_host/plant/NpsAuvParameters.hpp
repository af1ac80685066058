// NpsAuvParameters.hpp — every number of the NPS AUV II model in one place, each with its source, so the
// plant code (NpsAuvHull, NpsAuv, NpsAuvWrench) carries no bare literals.
//
// Sources:
//  - Healey, A. J. & Lienard, D. (1993). Multivariable sliding mode control for autonomous diving and
//    steering of unmanned underwater vehicles. IEEE J. Oceanic Eng. 18(3):327-339 (the coefficients).
//  - Fossen's MSS, cybergalactic/MSS `CRAFT/AUV/models/npsauv.m` @ 736a3d128ccd5ecb3736eba231bbf046de7bdafa
//    (file content b2fca185f357769b7e02ae444458a9cbc51389f1, 2025-06-05 "Corrected the sign of Cz"):
//    the values as coded, lines 106-113 (physical) and the derivative table that follows.
//  - Project digest: docs/nps-auv-model.md §2 (physical), §3 (derivatives), §5 (propulsion/cross-flow).
// The hydrodynamic derivatives are nondimensional (prime system, Fossen 2021 App. D.2) and identical in
// every code version (GNC-1994, MSS-legacy, MSS-now).
#pragma once

#include "core/Types.hpp"

namespace auv::sim::npsauv {

using core::Scalar;

// ---- Physical parameters (MSS-now npsauv.m; docs/nps-auv-model.md §2) --------------------------------
inline constexpr Scalar kLength_m = 5.3;           //!< [m] hull length L
inline constexpr Scalar kGravity_mps2 = 9.81;      //!< [m/s²] g (legacy 9.8)
inline constexpr Scalar kRho_kgpm3 = 1025.0;       //!< [kg/m³] sea water (legacy 1000)
inline constexpr Scalar kWeight_N = 53400.0;       //!< [N] W
inline constexpr Scalar kBuoyancy_N = 53400.0;     //!< [N] B (neutrally buoyant)
inline constexpr Scalar kXg_m = 0.0;               //!< [m] CG w.r.t. CO
inline constexpr Scalar kYg_m = 0.0;               //!< [m]
inline constexpr Scalar kZg_m = 0.061;             //!< [m] CG below CO: roll/pitch restoring
inline constexpr Scalar kXb_m = 0.0;               //!< [m] CB w.r.t. CO (CB at CO)
inline constexpr Scalar kYb_m = 0.0;               //!< [m]
inline constexpr Scalar kZb_m = 0.0;               //!< [m]
inline constexpr Scalar kIx_kgm2 = 2038.0;         //!< [kg m²]
inline constexpr Scalar kIy_kgm2 = 13587.0;        //!< [kg m²]
inline constexpr Scalar kIz_kgm2 = 13587.0;        //!< [kg m²]
inline constexpr Scalar kIxy_kgm2 = -13.58;        //!< [kg m²] (enters I_g as −Ixy = +13.58)
inline constexpr Scalar kIyz_kgm2 = -13.58;        //!< [kg m²]
inline constexpr Scalar kIxz_kgm2 = -13.58;        //!< [kg m²]
inline constexpr Scalar kCdy = 0.5;                //!< [-] cross-flow drag coefficient, sway
inline constexpr Scalar kCdz = 0.6;                //!< [-] cross-flow drag coefficient, heave
inline constexpr Scalar kHx_m = 0.53;              //!< [m] average strip height (sway drag area/length)
inline constexpr Scalar kBx_m = 0.53;              //!< [m] average strip width (heave drag area/length)
inline constexpr Scalar kCd0 = 0.00385;            //!< [-] propulsion/resistance coefficient (§5.2)
inline constexpr Scalar kFinLimit_deg = 20.0;      //!< [deg] |δr|,|δs|,|δbp|,|δbs| ≤ 20° (deg2rad(20))
inline constexpr Scalar kShaftLimit_rpm = 1500.0;  //!< [rpm] |n| ≤ 1500
inline constexpr Scalar kActuatorTau_s = 0.1;      //!< [s] T_actuator, all five channels
inline constexpr Scalar kEpsProp = 1e-10;          //!< [m/s] eps_prop: avoids u = 0 in prop (as coded)
inline constexpr Scalar kEpsDrag = 1e-6;           //!< [m/s] epsilon_drag: avoids Ucf = 0 (as coded)
inline constexpr int kCrossflowStrips = 10;        //!< dxL = L/10; −L/2:dxL:L/2 gives 11 stations
inline constexpr Scalar kPropRatio = 0.012;        //!< [m/rad] prop = 0.012·n_p/u (self-propulsion u/n)
inline constexpr Scalar kThrustCoef = 0.008;       //!< [-] Ct = 0.008·L²·|prop|·prop/2

// ---- Surge (X) derivatives (Healey & Lienard 1993; npsauv.m) ---------------------------------------
inline constexpr Scalar kXpp = 7.0e-3;
inline constexpr Scalar kXqq = -1.5e-2;
inline constexpr Scalar kXrr = 4.0e-3;
inline constexpr Scalar kXpr = 7.5e-4;
inline constexpr Scalar kXudot = -7.6e-3;
inline constexpr Scalar kXwq = -2.0e-1;
inline constexpr Scalar kXvp = -3.0e-3;
inline constexpr Scalar kXvr = 2.0e-2;
inline constexpr Scalar kXqds = 2.5e-2;
inline constexpr Scalar kXqdb2 = -1.3e-3;
inline constexpr Scalar kXrdr = -1.0e-3;
inline constexpr Scalar kXvv = 5.3e-2;
inline constexpr Scalar kXww = 1.7e-1;
inline constexpr Scalar kXvdr = 1.7e-3;
inline constexpr Scalar kXwds = 4.6e-2;
inline constexpr Scalar kXwdb2 = 0.5e-2;
inline constexpr Scalar kXdsds = -1.0e-2;
inline constexpr Scalar kXdrdr = -1.0e-2;
inline constexpr Scalar kXqdsn = 2.0e-3;
inline constexpr Scalar kXwdsn = 3.5e-3;
inline constexpr Scalar kXdsdsn = -1.6e-3;

// ---- Sway (Y) --------------------------------------------------------------------------------------
inline constexpr Scalar kYpdot = 1.2e-4;
inline constexpr Scalar kYrdot = 1.2e-3;
inline constexpr Scalar kYpq = 4.0e-3;
inline constexpr Scalar kYqr = -6.5e-3;
inline constexpr Scalar kYvdot = -5.5e-2;
inline constexpr Scalar kYp = 3.0e-3;
inline constexpr Scalar kYr = 3.0e-2;
inline constexpr Scalar kYvq = 2.4e-2;
inline constexpr Scalar kYwp = 2.3e-1;
inline constexpr Scalar kYwr = -1.9e-2;
inline constexpr Scalar kYv = -1.0e-1;
inline constexpr Scalar kYvw = 6.8e-2;
inline constexpr Scalar kYdr = 2.7e-2;

// ---- Heave (Z) -------------------------------------------------------------------------------------
inline constexpr Scalar kZqdot = -6.8e-3;
inline constexpr Scalar kZpp = 1.3e-4;
inline constexpr Scalar kZpr = 6.7e-3;
inline constexpr Scalar kZrr = -7.4e-3;
inline constexpr Scalar kZwdot = -2.4e-1;
inline constexpr Scalar kZq = -1.4e-1;
inline constexpr Scalar kZvp = -4.8e-2;
inline constexpr Scalar kZvr = 4.5e-2;
inline constexpr Scalar kZw = -3.0e-1;
inline constexpr Scalar kZvv = -6.8e-2;
inline constexpr Scalar kZds = -7.3e-2;
inline constexpr Scalar kZdb2 = -1.3e-2;
inline constexpr Scalar kZqn = -2.9e-3;
inline constexpr Scalar kZwn = -5.1e-3;
inline constexpr Scalar kZdsn = -1.0e-2;

// ---- Roll (K) --------------------------------------------------------------------------------------
inline constexpr Scalar kKpdot = -1.0e-3;
inline constexpr Scalar kKrdot = -3.4e-5;
inline constexpr Scalar kKpq = -6.9e-5;
inline constexpr Scalar kKqr = 1.7e-2;
inline constexpr Scalar kKvdot = 1.2e-4;
inline constexpr Scalar kKp = -1.1e-2;
inline constexpr Scalar kKr = -8.4e-4;
inline constexpr Scalar kKvq = -5.1e-3;
inline constexpr Scalar kKwp = -1.3e-4;
inline constexpr Scalar kKwr = 1.4e-2;
inline constexpr Scalar kKv = 3.1e-3;
inline constexpr Scalar kKvw = -1.9e-1;
inline constexpr Scalar kKdb2 = 0.0;
inline constexpr Scalar kKpn = -5.7e-4;
inline constexpr Scalar kKprop = 0.0;

// ---- Pitch (M) -------------------------------------------------------------------------------------
inline constexpr Scalar kMqdot = -1.7e-2;
inline constexpr Scalar kMpp = 5.3e-5;
inline constexpr Scalar kMpr = 5.0e-3;
inline constexpr Scalar kMrr = 2.9e-3;
inline constexpr Scalar kMwdot = -6.8e-3;
inline constexpr Scalar kMuq = -6.8e-2;
inline constexpr Scalar kMvp = 1.2e-3;
inline constexpr Scalar kMvr = 1.7e-2;
inline constexpr Scalar kMuw = 1.0e-1;
inline constexpr Scalar kMvv = -2.6e-2;
inline constexpr Scalar kMds = -4.1e-2;
inline constexpr Scalar kMdb2 = 3.5e-3;
inline constexpr Scalar kMqn = -1.6e-3;
inline constexpr Scalar kMwn = -2.9e-3;
inline constexpr Scalar kMdsn = -5.2e-3;

// ---- Yaw (N) ---------------------------------------------------------------------------------------
inline constexpr Scalar kNpdot = -3.4e-5;
inline constexpr Scalar kNrdot = -3.4e-3;
inline constexpr Scalar kNpq = -2.1e-2;
inline constexpr Scalar kNqr = 2.7e-3;
inline constexpr Scalar kNvdot = 1.2e-3;
inline constexpr Scalar kNp = -8.4e-4;
inline constexpr Scalar kNr = -1.6e-2;
inline constexpr Scalar kNvq = -1.0e-2;
inline constexpr Scalar kNwp = -1.7e-2;
inline constexpr Scalar kNwr = 7.4e-3;
inline constexpr Scalar kNv = -7.4e-3;
inline constexpr Scalar kNvw = -2.7e-2;
inline constexpr Scalar kNdr = -1.3e-2;
inline constexpr Scalar kNprop = 0.0;

}  // namespace auv::sim::npsauv
