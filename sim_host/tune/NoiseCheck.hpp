// NoiseCheck.hpp — rule 5 of docs/nn-controller.md §11.5: how far navigation noise moves each thruster's
// command, against its per-tick rate window and its thrust limit (docs/gain-design.md §2, step 5).
//
// The per-DOF wrench noise, its RMS σ_τ and its change per tick Δ_τ, comes from WrenchNoise.hpp (σ_τ =
// S_i·Kv·σ_r, docs/nn-controller.md §11.3, after the measurement filter if there is one). Through the
// allocator's pseudo-inverse P (firmware/core/allocation/WeightedPseudoInverse.hpp; DOF noises independent)
// thruster j sees σ_f,j = √(Σ_i (P_ji·σ_τ,i)²) and Δ_f,j = √(Σ_i (P_ji·Δ_τ,i)²). Checks per thruster:
//   rate : the tick-to-tick change Δ_f ≤ 0.3 × (rate limit × dt). Without a filter and drift Δ_f is rule
//          5's √2·σ_f; a Gauss–Markov drift adds σ_d·√(2(1 − e^(−dt/τ))) in quadrature
//          (sim_host/env/SensorNoise.hpp); a filter scales both (FilteredNoise.hpp);
//   range: 3σ_f ≤ 0.1 × the smaller thrust limit (the reverse one on every shipped layout). The drift is not
//          in it: a drift far slower than the loop is followed by the vehicle, not fought with thrust.
// Pure; O(kDof·kMaxThrusters).
#pragma once

#include <string>
#include <vector>

#include "core/Types.hpp"
#include "core/allocation/AllocationTypes.hpp"
#include "core/allocation/ThrusterParams.hpp"

namespace auv::tune {

/// Rule 5's two fractions (docs/nn-controller.md §11.5).
inline constexpr double kNoiseRateWindowFraction = 0.3;  //!< √2·σ_f ≤ 0.3 × rate window [-]
inline constexpr double kNoiseRangeFraction = 0.1;       //!< 3σ_f ≤ 0.1 × limit [-]
inline constexpr double kNoiseRangeSigmas = 3.0;         //!< the "3" of 3σ_f [-]

/// One thruster's noise figures. Forces in [N].
struct ThrusterNoise {
  std::string name;
  double sigma_n = 0.0;        //!< σ_f of the white part [N]
  double tick_change_n = 0.0;  //!< RMS change from one tick to the next, Δ_f [N]
  double rate_window_n = 0.0;  //!< rate limit × dt [N]; 0 = no rate limit (check passes)
  double limit_n = 0.0;        //!< min(forward, reverse) thrust limit [N]
  bool rate_ok = true;         //!< tick_change_n ≤ kNoiseRateWindowFraction·rate_window_n (or unlimited)
  bool range_ok = true;        //!< kNoiseRangeSigmas·sigma_n ≤ kNoiseRangeFraction·limit_n
};

/// Per-thruster noise against the limits. sigma_tau: RMS of the white wrench noise per DOF [N, N m];
/// tick_tau: RMS of the wrench noise's change per tick per DOF, white and drift [N, N m] (√2·sigma_tau for
/// unfiltered white noise alone); pinv: P of the used thrusters (rows ≥ layout.count ignored); names: one
/// per thruster (missing → "thruster[i]").
[[nodiscard]] std::vector<ThrusterNoise> checkNoise(const core::ThrusterLayout& layout,
                                                    const std::vector<std::string>& names,
                                                    const core::PseudoInverse& pinv, double dt_s,
                                                    const core::Vector6& sigma_tau,
                                                    const core::Vector6& tick_tau);

}  // namespace auv::tune
