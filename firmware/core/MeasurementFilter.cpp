// MeasurementFilter.cpp — see MeasurementFilter.hpp.
#include "core/MeasurementFilter.hpp"

#include <cmath>

#include "core/Kinematics.hpp"

namespace auv::core {

namespace {
Vector6 alphaOf(const Vector6& cutoff_rad_s, Scalar dt_s) {
  Vector6 a = Vector6::Ones();
  for (int i = 0; i < kDof; ++i) {
    if (cutoff_rad_s[i] > 0.0) {
      a[i] = -std::expm1(-cutoff_rad_s[i] * dt_s);  // 1 − e^(−ω dt), accurate for small ω dt
    }
  }
  return a;
}
}  // namespace

void MeasurementFilter::init(const Vector6& eta_cutoff_rad_s, const Vector6& nu_cutoff_rad_s, Scalar dt_s) {
  alpha_eta_ = alphaOf(eta_cutoff_rad_s, dt_s);
  alpha_nu_ = alphaOf(nu_cutoff_rad_s, dt_s);
  active_ = (alpha_eta_.array() < 1.0).any() || (alpha_nu_.array() < 1.0).any();
  state_ = Measurement{};
  started_ = false;
}

const Measurement& MeasurementFilter::apply(const Measurement& m) {
  if (!active_ || !m.eta.allFinite() || !m.nu.allFinite()) {
    return m;  // off, or a sample the law must see as it is (its non-finite-input fault)
  }
  if (!started_) {
    state_ = m;
    started_ = true;
    return state_;
  }
  Vector6 d_eta = m.eta - state_.eta;
  d_eta[kRoll] = wrapAngle(d_eta[kRoll]);
  d_eta[kYaw] = wrapAngle(d_eta[kYaw]);
  state_.eta += alpha_eta_.cwiseProduct(d_eta);
  state_.eta[kRoll] = wrapAngle(state_.eta[kRoll]);
  state_.eta[kYaw] = wrapAngle(state_.eta[kYaw]);
  state_.nu += alpha_nu_.cwiseProduct(m.nu - state_.nu);
  return state_;
}

}  // namespace auv::core
