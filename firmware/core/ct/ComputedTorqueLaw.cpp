// ComputedTorqueLaw.cpp — see ComputedTorqueLaw.hpp.
#include "core/ct/ComputedTorqueLaw.hpp"

#include <Eigen/LU>

#include "core/Kinematics.hpp"

namespace auv::core {

ControllerOutput ComputedTorqueLaw::step(const ReferenceSample& ref, const Measurement& meas) const {
  ControllerOutput c;
  if (model_ == nullptr) {
    c.faults = kFaultNonFiniteOutput;  // no model: no τ (ControlCore::init refuses this configuration)
    return c;
  }
  if (!(ref.eta_d.allFinite() && ref.eta_d_dot.allFinite() && ref.eta_d_ddot.allFinite() &&
        meas.eta.allFinite() && meas.nu.allFinite())) {
    c.faults = kFaultNonFiniteInput;
    return c;
  }
  const Matrix6 j = jacobian(meas.eta);
  const Vector6 eta_dot = j * meas.nu;
  const Vector6 e = trackingError(ref.eta_d, meas.eta);
  const Vector6 e_dot = ref.eta_d_dot - eta_dot;
  const Vector6 eta_ddot_cmd =
      ref.eta_d_ddot + 2.0 * lambda_.cwiseProduct(e_dot) + lambda_.cwiseProduct(lambda_).cwiseProduct(e);

  constexpr Scalar kH_s = 1e-7;  // [s] difference step for J̇
  const Matrix6 j_ahead = jacobian(meas.eta + kH_s * eta_dot);
  const Vector6 j_dot_nu = (j_ahead - j) * meas.nu / kH_s;
  const Vector6 nu_dot_des = j.partialPivLu().solve(eta_ddot_cmd - j_dot_nu);
  const Vector6 drift = model_->unforcedAcceleration(meas.eta, meas.nu);
  c.tau_body = model_->massMatrix() * (nu_dot_des - drift);
  if (!c.tau_body.allFinite()) {
    c.tau_body.setZero();
    c.faults = kFaultNonFiniteOutput;
    return c;
  }
  c.error = e;
  c.tau_earth = j.transpose().partialPivLu().solve(c.tau_body);
  return c;
}

}  // namespace auv::core
