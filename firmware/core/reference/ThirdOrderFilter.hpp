// ThirdOrderFilter.hpp — one channel of the reference pre-filter (docs/reference-trajectory.md §3): the
// critically damped third-order low-pass H(s) = ω³/(s+ω)³, discretised exactly for a zero-order-held input,
// whose states are the filtered value and its first two derivatives. The reference generator runs one per
// DOF.
//
// Why third order: the NN input (paper eq. 30) contains η̈d, so η̈d must be a continuous signal and be
// available exactly. With a square-wave input u, an n-th order all-pole filter has a continuous
// (n−1)-th derivative and a jumping n-th derivative. n = 3 is the smallest order for which ηd, η̇d and
// η̈d are all continuous (η⃛d jumps by ω³·Δu at an edge); n = 2 would make η̈d step at every edge.
//
// State-space form (controllable canonical / phase-variable form), x = [y, ẏ, ÿ]ᵀ:
//   ẋ = A x + B u,  A = [0 1 0; 0 0 1; −ω³ −3ω² −3ω],  B = [0 0 ω³]ᵀ,  y = x₁.
// Because A + ωI = M is nilpotent (M³ = 0, triple pole at −ω), the matrix exponential is exact and
// closed-form: Φ = e^{A·dt} = e^{−h}(I + M·dt + M²·dt²/2), h = ω·dt. The input matrix
// Γ = ∫₀^dt e^{As} ds B = [P(3,h), g(dt), ġ(dt)]ᵀ, where g(t) = ω³t²e^{−ωt}/2 is the impulse response
// and P(3,h) = 1 − e^{−h}(1 + h + h²/2) its integral (the step response). P(3,h) is evaluated by a
// fixed-length series for h < 1 so that the tiny value (≈ h³/6 ≈ 2e-11 at 1 kHz) keeps full relative
// precision instead of being the difference of two numbers close to 1.
// Samples x_k are therefore the exact samples of the continuous ODE driven by the piecewise-constant
// input u(t) = u_k on [t_k, t_k + dt): no numerical integration, no numerical differentiation.
//
// Update form: since A e₁ = −B, A⁻¹B = −e₁ and Γ = A⁻¹(Φ − I)B = (I − Φ)e₁, so x' = Φx + Γu is exactly
// x' = e₁u + Φ(x − e₁u). step() evaluates the second form: a filter at rest at its input stays there
// bit-exactly (with Φx + Γu the rounding of Φ₁₁ and Γ₁ shifts the fixed point by ≈ 3u·ε/(ω dt), e.g.
// 1.5e-12 m at 3.5 m, ω = 1 rad/s, 1 kHz), and rounding scales with the distance to the target rather
// than with the absolute pose (a 100 m depth offset costs nothing). Γ is still computed at init, from
// its own closed form, for inspection; the tests check Γ = (I − Φ)e₁ and both against e^{[A B; 0 0]dt}.
#pragma once

#include "core/Types.hpp"

namespace auv::core {

inline constexpr Scalar kMinFilterBandwidth_rad_s = 1e-3;  //!< ω ≤ 0 (or NaN) is clamped up to this [rad/s]
inline constexpr Scalar kMaxFilterBandwidth_rad_s = 1e4;   //!< ω is clamped down to this [rad/s]
inline constexpr Scalar kMinFilterStep_s = 1e-6;           //!< dt ≤ 0 (or NaN) is clamped up to this [s]
inline constexpr Scalar kMaxFilterStep_s = 10.0;           //!< dt is clamped down to this [s]

class ThirdOrderFilter {
 public:
  /// Computes Φ and Γ for bandwidth ω and step dt (both clamped to the ranges above, so no input can
  /// produce a NaN or an overflow) and puts the filter at rest at `initial_value`. O(1).
  void init(Scalar bandwidth_rad_s, Scalar dt_s, Scalar initial_value);

  /// At rest at `value`: x = [value, 0, 0]. O(1).
  void reset(Scalar value);

  /// x ← Φ x + Γ u (evaluated as e₁u + Φ(x − e₁u)): advance by one step dt with `input` held constant
  /// over the step. O(1).
  void step(Scalar input);

  [[nodiscard]] const Vector3& state() const { return x_; }  //!< [y, ẏ, ÿ]
  [[nodiscard]] Scalar value() const { return x_(0); }
  [[nodiscard]] Scalar rate() const { return x_(1); }
  [[nodiscard]] Scalar acceleration() const { return x_(2); }

  [[nodiscard]] const Matrix3& phi() const { return phi_; }      //!< Φ = e^{A dt}
  [[nodiscard]] const Vector3& gamma() const { return gamma_; }  //!< Γ = ∫₀^dt e^{As} ds B = (I − Φ)e₁
  [[nodiscard]] Scalar bandwidthRadS() const { return bandwidth_rad_s_; }  //!< ω in effect (clamped)
  [[nodiscard]] Scalar stepS() const { return dt_s_; }                     //!< dt in effect (clamped)

  /// ω clamped to [kMinFilterBandwidth_rad_s, kMaxFilterBandwidth_rad_s]; NaN → the minimum. O(1).
  [[nodiscard]] static Scalar clampBandwidth(Scalar bandwidth_rad_s);
  /// dt clamped to [kMinFilterStep_s, kMaxFilterStep_s]; NaN → the minimum. O(1).
  [[nodiscard]] static Scalar clampStep(Scalar dt_s);

  /// Closed-form Φ = e^{A dt} for the phase-variable form of ω³/(s+ω)³ (no clamping). O(1).
  [[nodiscard]] static Matrix3 transitionMatrix(Scalar bandwidth_rad_s, Scalar dt_s);
  /// Closed-form Γ = ∫₀^dt e^{As} ds B (no clamping). O(1): at most kStepResponseSeriesTerms terms.
  [[nodiscard]] static Vector3 inputMatrix(Scalar bandwidth_rad_s, Scalar dt_s);

 private:
  Matrix3 phi_ = Matrix3::Identity();
  Vector3 gamma_ = Vector3::Zero();
  Vector3 x_ = Vector3::Zero();
  Scalar bandwidth_rad_s_ = 1.0;
  Scalar dt_s_ = 0.001;
};

}  // namespace auv::core
