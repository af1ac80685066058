// SensorNoise.cpp — see SensorNoise.hpp.
#include "sim_host/env/SensorNoise.hpp"

namespace auv::sim {

void SensorNoise::init(const SensorNoiseParams& params) {
  params_ = params;
  params_.eta_sigma = params_.eta_sigma.cwiseMax(0.0);
  params_.nu_sigma = params_.nu_sigma.cwiseMax(0.0);
  rng_.reseed(params_.seed);
}

core::Measurement SensorNoise::apply(const Vector6& eta, const Vector6& nu) {
  Vector6 eta_noise;
  Vector6 nu_noise;
  for (int i = 0; i < core::kDof; ++i) {
    eta_noise[i] = rng_.gaussian();
  }
  for (int i = 0; i < core::kDof; ++i) {
    nu_noise[i] = rng_.gaussian();
  }
  core::Measurement m;
  m.eta = eta + params_.eta_bias + params_.eta_sigma.cwiseProduct(eta_noise);
  m.nu = nu + params_.nu_bias + params_.nu_sigma.cwiseProduct(nu_noise);
  return m;
}

}  // namespace auv::sim
