// SensorNoise.hpp — what the navigation source adds to the true state (docs/simulator.md §4): per-DOF
// Gaussian white noise and a constant bias on η and ν, seeded and reproducible (own PRNG, GaussianRng).
#pragma once

#include <cstdint>

#include "core/Measurement.hpp"
#include "core/Types.hpp"
#include "sim_host/env/GaussianRng.hpp"

namespace auv::sim {

using core::Vector6;

struct SensorNoiseParams {
  Vector6 eta_sigma = Vector6::Zero();  //!< std of the η noise [m, m, m, rad, rad, rad], ≥ 0
  Vector6 eta_bias = Vector6::Zero();   //!< constant η bias [m, m, m, rad, rad, rad]
  Vector6 nu_sigma = Vector6::Zero();   //!< std of the ν noise [m/s ×3, rad/s ×3], ≥ 0
  Vector6 nu_bias = Vector6::Zero();    //!< constant ν bias [m/s ×3, rad/s ×3]
  std::uint64_t seed = 1;
};

class SensorNoise {
 public:
  /// Restart the noise sequence from params.seed. Negative sigmas are taken as 0.
  void init(const SensorNoiseParams& params);

  /// η + bias + σ·n and ν + bias + σ·n, n ~ N(0, 1). Always draws 12 normals in the fixed order η₀…η₅,
  /// ν₀…ν₅ (also for σ = 0), so the sequence of one DOF does not depend on the other DOFs' settings.
  /// Angles are not wrapped (the caller decides). O(1).
  core::Measurement apply(const Vector6& eta, const Vector6& nu);

  [[nodiscard]] const SensorNoiseParams& params() const { return params_; }

 private:
  SensorNoiseParams params_{};
  GaussianRng rng_{};
};

}  // namespace auv::sim
