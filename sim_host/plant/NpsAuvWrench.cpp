// NpsAuvWrench.cpp — see NpsAuvWrench.hpp.
#include "sim_host/plant/NpsAuvWrench.hpp"

#include <cmath>

#include "core/Kinematics.hpp"
#include "sim_host/plant/NpsAuvParameters.hpp"

namespace auv::sim {

NpsAuvWrench::NpsAuvWrench(const NpsAuvConfig& config, const PlantMismatch& mismatch)
    : hull_(config, mismatch),
      resistance_coefficient_(hull_.scaling().r2 * npsauv::kCd0 * hull_.dampingScale()) {}

Scalar NpsAuvWrench::surgeResistance(Scalar u_r_mps) const {
  return -resistance_coefficient_ * u_r_mps * std::abs(u_r_mps);
}

Vector6 NpsAuvWrench::nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                            const NpsCurrent& current) const {
  core::EulerTrig trig;  // yaw is not used
  trig.sth = std::sin(eta[core::kPitch]);
  trig.cth = std::cos(eta[core::kPitch]);
  trig.sphi = std::sin(eta[core::kRoll]);
  trig.cphi = std::cos(eta[core::kRoll]);
  return nuDot(eta, nu, tau, current, trig);
}

Vector6 NpsAuvWrench::nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                            const NpsCurrent& current, const core::EulerTrig& trig) const {
  const NpsAuvHull::BodyCurrent body_current = NpsAuvHull::bodyCurrent(current, eta[core::kYaw], nu[5]);
  Vector6 nu_r = nu;
  nu_r.head<3>() -= body_current.velocity_mps;
  const NpsAuvHull::Terms hull = hull_.terms(nu_r, trig);
  Vector6 resistance = Vector6::Zero();
  resistance[0] = surgeResistance(nu_r[0]);
  const Vector6 force = tau + resistance + hull.hydrodynamic + hull.crossflow + hull.hydrostatic;
  return body_current.nu_c_dot + hull_.massMatrixInverse() * force;
}

Vector6 NpsAuvWrench::etaDot(const Vector6& eta, const Vector6& nu) const {
  return core::etaDot(eta, nu);
}

State12 NpsAuvWrench::derivative(const State12& x, const Vector6& tau, const NpsCurrent& current) const {
  const Vector6 eta = x.head<6>();
  const Vector6 nu = x.tail<6>();
  const core::EulerTrig trig = core::eulerTrig(eta);
  State12 xdot;
  xdot.head<6>() = core::etaDot(trig, nu);
  xdot.tail<6>() = nuDot(eta, nu, tau, current, trig);
  return xdot;
}

}  // namespace auv::sim
