// LoopMargin.hpp — the one-DOF loop of the NN controller as docs/nn-controller.md §11.1 linearises it, and
// the numbers the gain design of docs/gain-design.md needs from it: the crossover |L(jω_c)| = 1 and the phase
// margin there. Pure functions, O(1) except the crossover's bisection (a fixed 200 halvings).
//
//   L(s) = K_P·(1 + ω_I/s)·(s·F_ν(s) + Λ·F_η(s)) / (s²·(1 + sT)) · e^(−sτ_d)
//
// K_P = (S_i/M_ii)·Kv is the plant-referred proportional gain [rad/s], ω_I = k_I/Kv the NN's integral
// corner [rad/s] (0 for PD), Λ the filtered-error corner [1/s], T the first-order thruster lag [s] and τ_d
// the loop delay [s] (one control period). F_η, F_ν = 1/(1 + s/ω_f) are the core's optional measurement
// low-pass on η and ν (firmware/core/MeasurementFilter.hpp; 1 when off). With one cutoff on both the lead
// term is (s + Λ)/(1 + s/ω_f): the filter costs atan(ω/ω_f) of phase and divides |L| by √(1 + (ω/ω_f)²)
// (docs/gain-design.md §3).
#pragma once

namespace auv::tune {

/// The loop's parameters (docs/nn-controller.md §11.1). All ≥ 0; k_p_rad_s > 0.
struct LoopParams {
  double k_p_rad_s = 0.0;         //!< K_P = (S_i/M_ii)·Kv [rad/s]
  double lambda_per_s = 0.0;      //!< Λ [1/s]
  double omega_i_rad_s = 0.0;     //!< ω_I = k_I/Kv [rad/s]; 0 = PD
  double lag_s = 0.0;             //!< T, first-order thruster lag [s]
  double delay_s = 0.0;           //!< τ_d, one control period [s]
  double eta_cutoff_rad_s = 0.0;  //!< ω_f of the η measurement filter [rad/s]; 0 = off
  double nu_cutoff_rad_s = 0.0;   //!< ω_f of the ν measurement filter [rad/s]; 0 = off
};

/// |L(jω)| without K_P (the delay has unit magnitude): √(1 + ω_I²/ω²)·|jω·F_ν + Λ·F_η| / (ω²·√(1 + ω²T²)),
/// without a filter √(1 + ω_I²/ω²)·√(ω² + Λ²) / (ω²·√(1 + ω²T²)). Strictly decreasing in ω > 0 when the
/// η and ν cutoffs are equal (or off). O(1).
[[nodiscard]] double loopGainPerKp(const LoopParams& loop, double omega_rad_s);

/// The crossover ω_c > 0 with |L(jω_c)| = 1 [rad/s], by bisection on log ω over [1e-6, 1e6] rad/s (|L| is
/// strictly decreasing, so it is unique). O(1): 200 halvings.
[[nodiscard]] double crossover_rad_s(const LoopParams& loop);

/// φ_m = 90° − atan(ω_c T) − atan(Λ/ω_c) − atan(ω_I/ω_c) − ω_c τ_d [deg] at the crossover omega_c_rad_s,
/// less atan(ω_c/ω_f) with one filter cutoff on η and ν (in general arg(jω·F_ν + Λ·F_η) replaces
/// 90° − atan(Λ/ω_c)).
[[nodiscard]] double phaseMargin_deg(const LoopParams& loop, double omega_c_rad_s);

/// K_P that puts the crossover at omega_c_rad_s: 1/loopGainPerKp(ω_c) [rad/s].
[[nodiscard]] double kpForCrossover_rad_s(const LoopParams& loop_without_kp, double omega_c_rad_s);

/// The lag the hard bounds see: T, plus 1/ω_f when η and ν have the same filter cutoff ω_f > 0 [s]. Two
/// first-order lags take at least the phase of one lag of their summed time constants (atan is
/// subadditive on [0, ∞)), so the bounds below stay necessary conditions with it. With different η and ν
/// cutoffs it is T alone (the bounds are then those of the thruster; the margin still has the filter).
[[nodiscard]] double boundLag_s(const LoopParams& loop);

/// Hard bound 1 of docs/nn-controller.md §11.1: T_b·(Λ + ω_I) with T_b = boundLag_s [-]; the NN loop can be
/// stabilised only if < 1.
[[nodiscard]] double lagBound(const LoopParams& loop);

/// Hard bound 2 of docs/nn-controller.md §11.1: the largest phase margin a PD loop with this Λ and lag can
/// have at any gain, asin((1 − ΛT_b)/(1 + ΛT_b)) [deg] (delay neglected); 90° for T_b = 0.
[[nodiscard]] double pdMarginCeiling_deg(const LoopParams& loop);

}  // namespace auv::tune
