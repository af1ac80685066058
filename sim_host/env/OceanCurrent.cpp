// OceanCurrent.cpp — see OceanCurrent.hpp.
#include "sim_host/env/OceanCurrent.hpp"

#include <algorithm>
#include <cmath>

namespace auv::sim {

namespace {

/// One exact Ornstein–Uhlenbeck step towards `mean` with time constant tau_s and stationary std sigma.
Scalar gaussMarkovStep(Scalar x, Scalar mean, Scalar tau_s, Scalar sigma, Scalar dt_s, GaussianRng& rng) {
  const Scalar n = rng.gaussian();  // always drawn: the sequence does not depend on the parameters
  if (!(tau_s > 0.0) || !(sigma >= 0.0)) {
    return mean;
  }
  const Scalar a = std::exp(-dt_s / tau_s);
  return mean + (x - mean) * a + sigma * std::sqrt(std::max(0.0, 1.0 - a * a)) * n;
}

}  // namespace

void OceanCurrent::init(const OceanCurrentParams& params) {
  params_ = params;
  params_.speed_min_m_s = std::max(0.0, params_.speed_min_m_s);
  params_.speed_max_m_s = std::max(params_.speed_min_m_s, params_.speed_max_m_s);
  params_.direction_max_deviation_rad = std::max(0.0, params_.direction_max_deviation_rad);
  if (params_.mode == CurrentMode::kGaussMarkov) {
    params_.speed_m_s = std::clamp(params_.speed_m_s, params_.speed_min_m_s, params_.speed_max_m_s);
  }
  state_.speed_mps = params_.speed_m_s;
  state_.direction_rad = params_.direction_rad;
  state_.heave_mps = params_.vertical_m_s;
  rng_.reseed(params_.seed);
  last_time_s_ = 0.0;
  started_ = false;
}

void OceanCurrent::advance(Scalar t_s) {
  if (!started_) {
    started_ = true;
    last_time_s_ = t_s;
    return;
  }
  const Scalar dt_s = t_s - last_time_s_;
  if (!(dt_s > 0.0)) {
    return;
  }
  last_time_s_ = t_s;
  if (params_.mode != CurrentMode::kGaussMarkov) {
    return;
  }
  const Scalar speed = gaussMarkovStep(state_.speed_mps, params_.speed_m_s, params_.speed_time_constant_s,
                                       params_.speed_sigma_m_s, dt_s, rng_);
  const Scalar direction =
      gaussMarkovStep(state_.direction_rad, params_.direction_rad, params_.direction_time_constant_s,
                      params_.direction_sigma_rad, dt_s, rng_);
  const Scalar max_dev = params_.direction_max_deviation_rad;
  state_.speed_mps = std::clamp(speed, params_.speed_min_m_s, params_.speed_max_m_s);
  state_.direction_rad =
      std::clamp(direction, params_.direction_rad - max_dev, params_.direction_rad + max_dev);
}

Vector3 OceanCurrent::sample(Scalar t_s) {
  advance(t_s);
  return ned();
}

NpsCurrent OceanCurrent::sampleMss(Scalar t_s) {
  advance(t_s);
  return state_;
}

Vector3 OceanCurrent::ned() const {
  return toNed(state_);
}

Vector3 OceanCurrent::toNed(const NpsCurrent& c) {
  return {c.speed_mps * std::cos(c.direction_rad), c.speed_mps * std::sin(c.direction_rad), c.heave_mps};
}

}  // namespace auv::sim
