// ThirdOrderFilter.cpp — exact ZOH discretisation of ω³/(s+ω)³ in phase-variable form (see the header
// for the derivation) and the one-step update.
#include "core/reference/ThirdOrderFilter.hpp"

#include <cmath>

namespace auv::core {
namespace {

/// Below this h = ω·dt the step response P(3,h) is summed as a series (cancellation-free). [-]
constexpr Scalar kSeriesThreshold = 1.0;
/// Terms after the leading h³/6 term; for h < 1 the truncation is below h²¹·3!/24! < 1e-23 relative.
constexpr int kStepResponseSeriesTerms = 20;

/// Regularised lower incomplete gamma P(3, h) = 1 − e^{−h}(1 + h + h²/2): the unit-step response of
/// ω³/(s+ω)³ at t = h/ω. h ≥ 0. Bounded loop of kStepResponseSeriesTerms iterations.
Scalar stepResponse(Scalar h) {
  if (h >= kSeriesThreshold) {
    return 1.0 - std::exp(-h) * (1.0 + h + 0.5 * h * h);
  }
  // P(3,h) = e^{−h} Σ_{k≥3} h^k / k!  — all terms positive, no cancellation.
  Scalar term = h * h * h / 6.0;
  Scalar sum = term;
  for (int k = 4; k < 4 + kStepResponseSeriesTerms; ++k) {
    term *= h / static_cast<Scalar>(k);
    sum += term;
  }
  return std::exp(-h) * sum;
}

}  // namespace

Scalar ThirdOrderFilter::clampBandwidth(Scalar bandwidth_rad_s) {
  if (!(bandwidth_rad_s > kMinFilterBandwidth_rad_s)) {  // also catches NaN
    return kMinFilterBandwidth_rad_s;
  }
  return bandwidth_rad_s < kMaxFilterBandwidth_rad_s ? bandwidth_rad_s : kMaxFilterBandwidth_rad_s;
}

Scalar ThirdOrderFilter::clampStep(Scalar dt_s) {
  if (!(dt_s > kMinFilterStep_s)) {  // also catches NaN
    return kMinFilterStep_s;
  }
  return dt_s < kMaxFilterStep_s ? dt_s : kMaxFilterStep_s;
}

Matrix3 ThirdOrderFilter::transitionMatrix(Scalar bandwidth_rad_s, Scalar dt_s) {
  // Φ = e^{−h}(I + M t + M² t²/2), M = A + ωI, written out entry by entry (t = dt, h = ωt).
  const Scalar w = bandwidth_rad_s;
  const Scalar t = dt_s;
  const Scalar h = w * t;
  const Scalar e = std::exp(-h);
  Matrix3 phi;
  phi(0, 0) = e * (1.0 + h + 0.5 * h * h);
  phi(0, 1) = e * t * (1.0 + h);
  phi(0, 2) = e * 0.5 * t * t;
  phi(1, 0) = -e * 0.5 * w * h * h;
  phi(1, 1) = e * (1.0 + h - h * h);
  phi(1, 2) = e * t * (1.0 - 0.5 * h);
  phi(2, 0) = e * w * w * h * (0.5 * h - 1.0);
  phi(2, 1) = e * w * h * (h - 3.0);
  phi(2, 2) = e * (1.0 - 2.0 * h + 0.5 * h * h);
  return phi;
}

Vector3 ThirdOrderFilter::inputMatrix(Scalar bandwidth_rad_s, Scalar dt_s) {
  // Γ = [∫₀^t g, g(t), ġ(t)], g(t) = ω³ t² e^{−ωt} / 2 (impulse response of ω³/(s+ω)³).
  const Scalar w = bandwidth_rad_s;
  const Scalar h = w * dt_s;
  const Scalar e = std::exp(-h);
  return Vector3(stepResponse(h), e * 0.5 * w * h * h, e * w * w * h * (1.0 - 0.5 * h));
}

void ThirdOrderFilter::init(Scalar bandwidth_rad_s, Scalar dt_s, Scalar initial_value) {
  bandwidth_rad_s_ = clampBandwidth(bandwidth_rad_s);
  dt_s_ = clampStep(dt_s);
  phi_ = transitionMatrix(bandwidth_rad_s_, dt_s_);
  gamma_ = inputMatrix(bandwidth_rad_s_, dt_s_);
  reset(initial_value);
}

void ThirdOrderFilter::reset(Scalar value) {
  x_ = Vector3(value, 0.0, 0.0);
}

void ThirdOrderFilter::step(Scalar input) {
  // x' = Φx + Γu written as x' = e₁u + Φ(x − e₁u), identical because Γ = (I − Φ)e₁ (see header).
  const Vector3 deviation(x_(0) - input, x_(1), x_(2));
  const Vector3 next = phi_ * deviation;
  x_ = Vector3(next(0) + input, next(1), next(2));
}

}  // namespace auv::core
