// FilteredNoise.hpp — what the core's first-order measurement low-pass (firmware/core/MeasurementFilter.hpp,
// y_k = (1 − α)·y_{k−1} + α·x_k, α = 1 − e^(−ω_f·dt)) does to the navigation noise that rule 5 of
// docs/nn-controller.md §11.5 checks: the RMS of the filtered signal and the RMS of its change from one tick
// to the next, exactly, for white noise and for a first-order Gauss–Markov drift x_k = φ·x_{k−1} + w_k
// (φ = e^(−dt/τ), sim_host/env/SensorNoise.hpp). Derivation: docs/gain-design.md §3. Pure, O(1).
//
// With a = 1 − α and a stationary input of variance σ² and lag-one correlation φ (φ = 0: white):
//   Var(y)          = α²σ²·(1 + aφ) / ((1 − a²)·(1 − aφ))      → white: α/(2 − α)·σ²
//   Var(y_k − y_k−1) = 2α²σ²·(1 − φ) / ((2 − α)·(1 − aφ))      → white: 2α²/(2 − α)·σ²
// α = 1 (no filter) gives back σ² and 2(1 − φ)σ² (the unfiltered tick change of GainDesign's rule 5).
#pragma once

namespace auv::tune {

/// α = 1 − e^(−ω_f·dt) of the core's filter; 1 (pass through) for cutoff_rad_s ≤ 0 [-].
[[nodiscard]] double filterAlpha(double cutoff_rad_s, double dt_s);

/// RMS of the filtered signal for an input of RMS sigma and lag-one correlation phi ∈ [0, 1) [unit of sigma].
[[nodiscard]] double filteredRms(double sigma, double alpha, double phi = 0.0);

/// RMS of the filtered signal's change per tick, same inputs [unit of sigma].
[[nodiscard]] double filteredTickChange(double sigma, double alpha, double phi = 0.0);

}  // namespace auv::tune
