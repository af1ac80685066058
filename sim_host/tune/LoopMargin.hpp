// LoopMargin.hpp — the one-DOF loop of the NN controller as docs/nn-controller.md §11.1 linearises it, and
// the numbers the gain design of docs/gain-design.md needs from it: the crossover |L(jω_c)| = 1 and the phase
// margin there. Pure functions, O(1) except the crossover's bisection (a fixed 200 halvings).
//
//   L(s) = K_P·(1 + ω_I/s)·(s + Λ) / (s²·(1 + sT)) · e^(−sτ_d)
//
// K_P = (S_i/M_ii)·Kv is the plant-referred proportional gain [rad/s], ω_I = k_I/Kv the NN's integral
// corner [rad/s] (0 for PD), Λ the filtered-error corner [1/s], T the first-order thruster lag [s] and τ_d
// the loop delay [s] (one control period).
#pragma once

namespace auv::tune {

/// The loop's parameters (docs/nn-controller.md §11.1). All ≥ 0; k_p_rad_s > 0.
struct LoopParams {
  double k_p_rad_s = 0.0;      //!< K_P = (S_i/M_ii)·Kv [rad/s]
  double lambda_per_s = 0.0;   //!< Λ [1/s]
  double omega_i_rad_s = 0.0;  //!< ω_I = k_I/Kv [rad/s]; 0 = PD
  double lag_s = 0.0;          //!< T, first-order thruster lag [s]
  double delay_s = 0.0;        //!< τ_d, one control period [s]
};

/// |L(jω)| without K_P (the delay has unit magnitude): √(1 + ω_I²/ω²)·√(ω² + Λ²) / (ω²·√(1 + ω²T²)).
/// Strictly decreasing in ω > 0. O(1).
[[nodiscard]] double loopGainPerKp(const LoopParams& loop, double omega_rad_s);

/// The crossover ω_c > 0 with |L(jω_c)| = 1 [rad/s], by bisection on log ω over [1e-6, 1e6] rad/s (|L| is
/// strictly decreasing, so it is unique). O(1): 200 halvings.
[[nodiscard]] double crossover_rad_s(const LoopParams& loop);

/// φ_m = 90° − atan(ω_c T) − atan(Λ/ω_c) − atan(ω_I/ω_c) − ω_c τ_d [deg] at the crossover omega_c_rad_s.
[[nodiscard]] double phaseMargin_deg(const LoopParams& loop, double omega_c_rad_s);

/// K_P that puts the crossover at omega_c_rad_s: 1/loopGainPerKp(ω_c) [rad/s].
[[nodiscard]] double kpForCrossover_rad_s(const LoopParams& loop_without_kp, double omega_c_rad_s);

/// Hard bound 1 of docs/nn-controller.md §11.1: T·(Λ + ω_I) [-]; the NN loop can be stabilised only if < 1.
[[nodiscard]] double lagBound(const LoopParams& loop);

/// Hard bound 2 of docs/nn-controller.md §11.1: the largest phase margin a PD loop with this Λ and T can
/// have at any gain, asin((1 − ΛT)/(1 + ΛT)) [deg] (delay neglected); 90° for T = 0.
[[nodiscard]] double pdMarginCeiling_deg(const LoopParams& loop);

}  // namespace auv::tune
