// FilteredNoiseTest.cpp — the filtered noise's RMS and tick change (sim_host/tune/FilteredNoise.hpp,
// docs/gain-design.md §3) against a Monte-Carlo of the core's own filter
// (firmware/core/MeasurementFilter.hpp) at the vehicle file's 40 rad/s and 1 kHz: white noise and a
// Gauss–Markov drift. The tick change is α·√(2/(2 − α))·σ ≈ α·σ, not α·√2·σ: the approximation "α√2σ" is 1.4
// times too large and fails here.
#include "sim_host/tune/FilteredNoise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/Measurement.hpp"
#include "core/MeasurementFilter.hpp"

namespace auv::tune {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kCutoff_rad_s = 40.0;  // config/controller/npsauv_vehicle.toml
constexpr int kSamples = 400000;        // 400 s at 1 kHz: ≈ 8000 correlation times of the filter

struct Measured {
  double rms = 0.0;
  double tick = 0.0;
};

/// x_k = φ·x_{k−1} + √(1 − φ²)·σ·w_k (φ = 0: white) on surge (η and ν) through MeasurementFilter.
Measured monteCarlo(double sigma, double phi, double cutoff_rad_s) {
  core::MeasurementFilter filter;
  filter.init(core::Vector6::Constant(cutoff_rad_s), core::Vector6::Constant(cutoff_rad_s), kDt_s);
  std::mt19937_64 rng(20240611U);
  std::normal_distribution<double> normal(0.0, 1.0);
  double x = sigma * normal(rng);  // stationary start
  double previous = 0.0;
  double sum_sq = 0.0;
  double tick_sq = 0.0;
  const double drive = std::sqrt(1.0 - phi * phi) * sigma;
  for (int k = 0; k < kSamples; ++k) {
    x = phi * x + drive * normal(rng);
    core::Measurement m{};
    m.eta(0) = x;
    m.nu(0) = x;
    const double y = filter.apply(m).eta(0);
    if (k > 1000) {  // past the filter's start (it starts on the first sample)
      sum_sq += y * y;
      tick_sq += (y - previous) * (y - previous);
    }
    previous = y;
  }
  const double n = static_cast<double>(kSamples - 1001);
  return {std::sqrt(sum_sq / n), std::sqrt(tick_sq / n)};
}

TEST(FilteredNoise, AlphaIsTheCoresExactDiscretisation) {
  EXPECT_NEAR(filterAlpha(kCutoff_rad_s, kDt_s), 1.0 - std::exp(-0.04), 1e-15);
  EXPECT_DOUBLE_EQ(filterAlpha(0.0, kDt_s), 1.0);
  // No filter: white RMS σ, tick √2·σ; drift tick σ·√(2(1 − φ)) (GainDesign's rule 5 without a filter).
  EXPECT_NEAR(filteredRms(2.0, 1.0), 2.0, 1e-12);
  EXPECT_NEAR(filteredTickChange(2.0, 1.0), 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(filteredTickChange(2.0, 1.0, 0.9), 2.0 * std::sqrt(0.2), 1e-12);
  EXPECT_NEAR(filteredRms(2.0, 1.0, 0.9), 2.0, 1e-12);
}

TEST(FilteredNoise, WhiteNoiseMatchesAMonteCarloOfTheCoreFilter) {
  const double alpha = filterAlpha(kCutoff_rad_s, kDt_s);  // 0.0392
  const double sigma = 0.001;                              // 1 mm per sample (npsauv_vehicle_current_noise)
  const Measured mc = monteCarlo(sigma, 0.0, kCutoff_rad_s);
  // RMS σ·√(α/(2 − α)) = 0.141σ; tick change σ·α·√(2/(2 − α)) = 0.0396σ.
  EXPECT_NEAR(filteredRms(sigma, alpha), sigma * std::sqrt(alpha / (2.0 - alpha)), 1e-15);
  EXPECT_NEAR(mc.rms, filteredRms(sigma, alpha), 0.03 * filteredRms(sigma, alpha));
  EXPECT_NEAR(mc.tick, filteredTickChange(sigma, alpha), 0.02 * filteredTickChange(sigma, alpha));
  EXPECT_GT(std::fabs(mc.tick - alpha * std::sqrt(2.0) * sigma), 0.3 * mc.tick);  // α√2σ is wrong
}

TEST(FilteredNoise, GaussMarkovDriftMatchesAMonteCarloOfTheCoreFilter) {
  // τ = 25 ms (φ = 0.961): as correlated as the filter itself, where both factors of the formula matter.
  const double alpha = filterAlpha(kCutoff_rad_s, kDt_s);
  const double phi = std::exp(-kDt_s / 0.025);
  const double sigma = 0.002;
  const Measured mc = monteCarlo(sigma, phi, kCutoff_rad_s);
  EXPECT_NEAR(mc.rms, filteredRms(sigma, alpha, phi), 0.05 * filteredRms(sigma, alpha, phi));
  EXPECT_NEAR(mc.tick, filteredTickChange(sigma, alpha, phi), 0.03 * filteredTickChange(sigma, alpha, phi));
  // The white formula would be far off here (the input is not white).
  EXPECT_GT(std::fabs(mc.tick - filteredTickChange(sigma, alpha)), 0.2 * mc.tick);
}

}  // namespace
}  // namespace auv::tune
