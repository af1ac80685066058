// WrenchNoise.hpp — how far the navigation noise moves the commanded wrench, per DOF, for given gains and
// measurement filter: the input of rule 5 of docs/nn-controller.md §11.5 (NoiseCheck.hpp takes it to the
// thrusters). The noise enters the filtered error as n_r = −(J·n_ν + Λ·n_η) (§11.3), after the core's
// low-pass on η and ν (firmware/core/MeasurementFilter.hpp), and the wrench moves by S_i·Kv_i·n_r. Per DOF,
// with the η and ν noises independent:
//   RMS        σ_r = √(σ̃_ν² + Λ²σ̃_η²),  σ̃ = filteredRms(σ_white, α)           (the range check; white only)
//   tick change Δ_r = √(Δ_ν² + Λ²Δ_η²),   Δ = filteredTickChange of the white part and of the drift
//                                          (φ = e^(−dt/τ)), in quadrature         (the rate check)
// (FilteredNoise.hpp; docs/gain-design.md §3). Without a filter this is §11.3's σ_r and rule 5's √2·σ,
// with the drift's σ_d·√(2(1 − e^(−dt/τ))) added in quadrature. Pure, O(kDof).
#pragma once

#include "core/Types.hpp"
#include "core/nn/NnParams.hpp"
#include "sim_host/tune/NavigationNoise.hpp"

namespace auv::tune {

/// The per-DOF noise figures. Units per DOF: [m/s ×3, rad/s ×3] for r, [N ×3, N m ×3] for τ.
struct WrenchNoise {
  core::Vector6 sigma_r_unfiltered = core::Vector6::Zero();  //!< √(σ_ν² + Λ²σ_η²), white, no filter
  core::Vector6 sigma_r = core::Vector6::Zero();             //!< the same after the filter
  core::Vector6 tick_r = core::Vector6::Zero();              //!< per-tick change of r's noise, white + drift
  core::Vector6 sigma_tau = core::Vector6::Zero();           //!< S·Kv·σ_r
  core::Vector6 tick_tau = core::Vector6::Zero();            //!< S·Kv·Δ_r
};

/// The figures for the gains Λ, S, Kv and the filter cutoffs of `p`, at control period dt_s [s].
[[nodiscard]] WrenchNoise wrenchNoise(const NavigationNoise& noise, const core::NnControllerParams& p,
                                      double dt_s);

}  // namespace auv::tune
