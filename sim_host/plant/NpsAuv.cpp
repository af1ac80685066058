// NpsAuv.cpp — see NpsAuv.hpp. Fin/propeller wrench tau_control transcribed from npsauv.m @736a3d1
// (docs/nps-auv-model.md §5.1–§5.3) in MSS's operation order; hull terms from NpsAuvHull.
#include "sim_host/plant/NpsAuv.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/Kinematics.hpp"
#include "sim_host/plant/NpsAuvParameters.hpp"

namespace auv::sim {

namespace {

namespace np = npsauv;

[[nodiscard]] constexpr Scalar sq(Scalar x) {
  return x * x;
}

}  // namespace

NpsAuv::NpsAuv(const NpsAuvConfig& config) : hull_(config) {
  // Octave deg2rad(20) = 20·π/180.
  const Scalar fin_limit_rad = np::kFinLimit_deg * std::numbers::pi / 180.0;
  limits_ << fin_limit_rad, fin_limit_rad, fin_limit_rad, fin_limit_rad, np::kShaftLimit_rpm;
}

State17 NpsAuv::derivative(const State17& x, const Input5& ui, const NpsCurrent& current) const {
  const Scalar u = x[0];
  const Scalar p = x[3];
  const Scalar q = x[4];
  const Scalar r = x[5];
  const Scalar phi = x[9];
  const Scalar theta = x[10];
  const Scalar psi = x[11];

  const NpsAuvHull::BodyCurrent body_current = NpsAuvHull::bodyCurrent(current, psi, r);
  const Scalar u_r = u - body_current.velocity_mps[0];
  const Scalar v_r = x[1] - body_current.velocity_mps[1];
  const Scalar w_r = x[2] - body_current.velocity_mps[2];

  // Actuators: sat(x(13:17), max_u) = min(max(x, −max), max); udot = (ui − ua)/T.
  Input5 ua;
  for (int i = 0; i < 5; ++i) {
    ua[i] = std::min(std::max(x[12 + i], -limits_[i]), limits_[i]);
  }
  const Input5 udot = (ui - ua) / np::kActuatorTau_s;
  const Scalar delta_r = ua[0];
  const Scalar delta_s = ua[1];
  const Scalar delta_bp = ua[2];
  const Scalar delta_bs = ua[3];
  const Scalar n_p = ua[4] / 60.0 * 2.0 * std::numbers::pi;  // [rad/s]

  const NpsAuvHull::Scaling& s = hull_.scaling();
  const Scalar r2 = s.r2;
  const Scalar r3 = s.r3;
  const Scalar r4 = s.r4;
  constexpr Scalar L = np::kLength_m;

  // Propulsion and propeller-ratio term epsilon (uses absolute u, docs/nps-auv-model.md §5.2).
  const Scalar prop = np::kPropRatio * n_p / (u + np::kEpsProp);
  const Scalar x_prop = np::kCd0 * (std::abs(prop) * prop - 1.0);
  const Scalar ct = np::kThrustCoef * std::pow(L, 2.0) * std::abs(prop) * prop / 2.0;
  const Scalar ct1 = np::kThrustCoef * std::pow(L, 2.0) / 2.0;
  const Scalar epsilon = -1.0 + NpsAuvHull::matlabSign(n_p) / NpsAuvHull::matlabSign(u + np::kEpsProp) *
                                    (std::sqrt(ct + 1.0) - 1.0) / (std::sqrt(ct1 + 1.0) - 1.0 + np::kEpsProp);

  // Fin/propeller wrench (u, v, w relative). Xqdb2, Xwdb2, Zdb2, Kdb2, Mdb2 act per bow plane.
  const Scalar tau1 =
      r3 * (np::kXrdr * u_r * r * delta_r +
            (np::kXqds * delta_s + np::kXqdb2 * delta_bp + np::kXqdb2 * delta_bs) * u_r * q) +
      r2 * (np::kXvdr * u_r * v_r * delta_r +
            (np::kXwds * delta_s + np::kXwdb2 * delta_bs + np::kXwdb2 * delta_bp) * u_r * w_r +
            (np::kXdsds * sq(delta_s) + np::kXdrdr * sq(delta_r)) * sq(u_r)) +
      r3 * np::kXqdsn * u_r * q * delta_s * epsilon +
      r2 * (np::kXwdsn * u_r * w_r * delta_s + np::kXdsdsn * sq(u_r) * sq(delta_s)) * epsilon +
      r2 * sq(u_r) * x_prop;
  const Scalar tau2 = r2 * np::kYdr * sq(u_r) * delta_r;
  const Scalar tau3 = r2 * sq(u_r) * (np::kZds * delta_s + np::kZdb2 * delta_bs + np::kZdb2 * delta_bp) +
                      r3 * np::kZqn * u_r * q * epsilon +
                      r2 * (np::kZwn * u_r * w_r + np::kZdsn * sq(u_r) * delta_s) * epsilon;
  const Scalar tau4 = r4 * np::kKpn * u_r * p * epsilon + r3 * std::pow(u_r, 3.0) * np::kKprop +
                      r3 * sq(u_r) * (np::kKdb2 * delta_bp + np::kKdb2 * delta_bs);
  const Scalar tau5 = r4 * np::kMqn * u_r * q * epsilon +
                      r3 * (np::kMwn * w_r * u_r + np::kMdsn * sq(u_r) * delta_s) * epsilon +
                      r3 * sq(u_r) * (np::kMds * delta_s + np::kMdb2 * delta_bp + np::kMdb2 * delta_bs);
  const Scalar tau6 = r3 * sq(u_r) * np::kNprop + r3 * sq(u_r) * np::kNdr * delta_r;
  Vector6 tau_control;
  tau_control << tau1, tau2, tau3, tau4, tau5, tau6;

  Vector6 nu_r;
  nu_r << u_r, v_r, w_r, p, q, r;
  const NpsAuvHull::Terms hull = hull_.terms(nu_r, phi, theta);
  const Vector6 tau_sum = tau_control + hull.hydrodynamic + hull.crossflow + hull.hydrostatic;

  State17 xdot;
  xdot.head<6>() = body_current.nu_c_dot + hull_.massMatrixInverse() * tau_sum;
  const Vector6 eta = x.segment<6>(6);
  const Vector6 nu = x.head<6>();
  xdot.segment<6>(6) = core::jacobian(eta) * nu;
  xdot.tail<5>() = udot;
  return xdot;
}

}  // namespace auv::sim
