// ThrusterModel.cpp — see ThrusterModel.hpp.
#include "sim_host/thruster/ThrusterModel.hpp"

#include <algorithm>
#include <cmath>

#include "core/allocation/ThrustCurve.hpp"

namespace auv::sim {

namespace {

// von Benzon et al. 2022 thruster dynamics K(s) = (b1 s + b0)/(s³ + a2 s² + a1 s + a0)
// (ViktorNfa/bluerov2_dynamics @aafc093b `fossen/thrust_dynamics.m`; docs/bluerov2-heavy.md §2.6).
constexpr Scalar kB1 = 6136.0;    //!< [1/s²]
constexpr Scalar kB0 = 108700.0;  //!< [1/s³]
constexpr Scalar kA2 = 89.0;      //!< [1/s]
constexpr Scalar kA1 = 9258.0;    //!< [1/s²]
constexpr Scalar kA0 = 108700.0;  //!< [1/s³]; b0 = a0 ⇒ unit DC gain

constexpr int kExpmTaylorTerms = 20;  //!< Taylor terms after scaling to ‖·‖₁ ≤ 0.5: error < 0.5²¹/21! ≈ 1e-26
constexpr int kExpmMaxSquarings = 64;  //!< bound of the scaling loop (‖A dt‖₁ < 2⁶³)
constexpr Scalar kExpmScaledNorm = 0.5;

using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;

/// e^X by scaling and squaring with a truncated Taylor series. Bounded loops, fixed size.
Matrix4 matrixExponential(const Matrix4& x) {
  Scalar norm = x.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  while (norm > kExpmScaledNorm && squarings < kExpmMaxSquarings) {
    norm *= 0.5;
    ++squarings;
  }
  const Matrix4 scaled = x / std::ldexp(1.0, squarings);
  Matrix4 term = Matrix4::Identity();
  Matrix4 sum = Matrix4::Identity();
  for (int k = 1; k <= kExpmTaylorTerms; ++k) {
    term = (term * scaled) / static_cast<Scalar>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) {
    sum = (sum * sum).eval();
  }
  return sum;
}

}  // namespace

void ThrusterModel::init(const ThrusterModelParams& params) {
  params_ = params;
  command_ = 0.0;
  command_time_s_ = 0.0;
  has_command_ = false;
  thrust_n_ = 0.0;
  first_order_state_n_ = 0.0;
  state_.setZero();
  discretised_dt_s_ = -1.0;
}

void ThrusterModel::setCommand(Scalar command, Scalar now_s) {
  if (!std::isfinite(command) || !std::isfinite(now_s)) {
    return;
  }
  command_ = std::clamp(command, -1.0, 1.0);
  command_time_s_ = now_s;
  has_command_ = true;
}

Scalar ThrusterModel::targetThrust(Scalar now_s) const {
  if (!has_command_) {
    return 0.0;
  }
  const Scalar timeout_s = params_.command_timeout_s;
  if (timeout_s > 0.0 && now_s - command_time_s_ > timeout_s) {
    return 0.0;  // ESC failsafe: stale command
  }
  return core::commandToThrust(params_.thruster, command_);
}

void ThrusterModel::discretise(Scalar dt_s) {
  // Controllable canonical form: ẋ = A x + B u, y = C x, C = [b0, b1, 0].
  Matrix4 augmented = Matrix4::Zero();
  augmented(0, 1) = 1.0;
  augmented(1, 2) = 1.0;
  augmented(2, 0) = -kA0;
  augmented(2, 1) = -kA1;
  augmented(2, 2) = -kA2;
  augmented(2, 3) = 1.0;  // B = e₃
  const Matrix4 e = matrixExponential(augmented * dt_s);
  phi_ = e.topLeftCorner<3, 3>();
  gamma_ = e.topRightCorner<3, 1>();
  first_order_decay_ = params_.time_constant_s > 0.0 ? std::exp(-dt_s / params_.time_constant_s) : 0.0;
  discretised_dt_s_ = dt_s;
}

Scalar ThrusterModel::unclampedOutput() const {
  switch (params_.dynamics) {
    case ThrusterDynamics::kThirdOrderVonBenzon:
      return kB0 * state_(0) + kB1 * state_(1);
    case ThrusterDynamics::kFirstOrder:
    case ThrusterDynamics::kStatic:
    default:
      return first_order_state_n_;
  }
}

Scalar ThrusterModel::step(Scalar now_s, Scalar dt_s) {
  const Scalar target_n = targetThrust(now_s);
  if (!(dt_s > 0.0)) {
    return thrust_n_;
  }
  switch (params_.dynamics) {
    case ThrusterDynamics::kThirdOrderVonBenzon:
      if (dt_s != discretised_dt_s_) {
        discretise(dt_s);
      }
      state_ = phi_ * state_ + gamma_ * target_n;
      break;
    case ThrusterDynamics::kFirstOrder:
      if (params_.time_constant_s > 0.0) {
        if (dt_s != discretised_dt_s_) {
          discretise(dt_s);
        }
        first_order_state_n_ = target_n + (first_order_state_n_ - target_n) * first_order_decay_;
      } else {
        first_order_state_n_ = target_n;
      }
      break;
    case ThrusterDynamics::kStatic:
    default:
      first_order_state_n_ = target_n;
      break;
  }
  thrust_n_ = params_.thrust_gain * std::clamp(unclampedOutput(), core::minThrust(params_.thruster),
                                               core::maxThrust(params_.thruster));
  return thrust_n_;
}

void ThrusterModel::setSteadyState(Scalar thrust_n) {
  const Scalar t = std::clamp(thrust_n, core::minThrust(params_.thruster), core::maxThrust(params_.thruster));
  first_order_state_n_ = t;
  state_ << t / kA0, 0.0, 0.0;  // ẋ = 0 ⇒ x₂ = x₃ = 0, a0 x₁ = u; y = b0 x₁ = u (b0 = a0)
  thrust_n_ = t;
}

}  // namespace auv::sim
