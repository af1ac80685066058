// ComputedTorque.cpp — see ComputedTorque.hpp.
#include "sim_host/offline/ComputedTorque.hpp"

#include <Eigen/LU>

#include "core/Kinematics.hpp"

namespace auv::sim {

Vector6 ComputedTorque::wrench(const core::ReferenceSample& ref, const core::Measurement& meas,
                               const CurrentSample& current) const {
  const Matrix6 j = core::jacobian(meas.eta);
  const Vector6 eta_dot = j * meas.nu;
  Vector6 e = ref.eta_d - meas.eta;
  e[core::kRoll] = core::wrapAngle(e[core::kRoll]);
  e[core::kYaw] = core::wrapAngle(e[core::kYaw]);
  const Vector6 e_dot = ref.eta_d_dot - eta_dot;
  const Vector6 eta_ddot_cmd =
      ref.eta_d_ddot + 2.0 * lambda_.cwiseProduct(e_dot) + lambda_.cwiseProduct(lambda_).cwiseProduct(e);

  constexpr core::Scalar kH_s = 1e-7;  // [s] difference step for J̇
  const Matrix6 j_ahead = core::jacobian(meas.eta + kH_s * eta_dot);
  const Vector6 j_dot_nu = (j_ahead - j) * meas.nu / kH_s;
  const Vector6 nu_dot_des = j.partialPivLu().solve(eta_ddot_cmd - j_dot_nu);
  const Vector6 drift = model_->nuDot(meas.eta, meas.nu, Vector6::Zero(), current);
  return model_->massMatrix() * (nu_dot_des - drift);
}

}  // namespace auv::sim
