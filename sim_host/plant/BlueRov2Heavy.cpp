// BlueRov2Heavy.cpp — see BlueRov2Heavy.hpp.
#include "sim_host/plant/BlueRov2Heavy.hpp"

#include <Eigen/Geometry>  // cross product
#include <cmath>

#include "core/Kinematics.hpp"

namespace auv::sim {

namespace {

/// Skew-symmetric cross-product matrix: S(a) b = a × b.
Matrix3 skew(const Vector3& a) {
  Matrix3 s;
  s << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return s;
}

/// C = [0, −S(a); −S(a), −S(b)] — the common shape of C_RB (r_g = 0) and C_A (diagonal M_A).
Matrix6 coriolisShape(const Vector3& a, const Vector3& b) {
  Matrix6 c = Matrix6::Zero();
  const Matrix3 sa = skew(a);
  c.topRightCorner<3, 3>() = -sa;
  c.bottomLeftCorner<3, 3>() = -sa;
  c.bottomRightCorner<3, 3>() = -skew(b);
  return c;
}

}  // namespace

BlueRov2Heavy::BlueRov2Heavy() : BlueRov2Heavy(BlueRov2HeavyParams{}) {}

BlueRov2Heavy::BlueRov2Heavy(const BlueRov2HeavyParams& params)
    : params_(params),
      mass_(Matrix6::Zero()),
      mass_inverse_(Matrix6::Zero()),
      added_mass_linear_kg_(-params.added_mass.head<3>()),
      added_mass_angular_kg_m2_(-params.added_mass.tail<3>()) {
  Vector6 rigid;
  rigid << params_.mass_kg, params_.mass_kg, params_.mass_kg, params_.inertia_kg_m2;
  const Vector6 diagonal = rigid - params_.added_mass;  // M_A = −diag(X_u̇ …) with X_u̇ … ≤ 0
  mass_.diagonal() = diagonal;
  mass_inverse_.diagonal() = diagonal.cwiseInverse();
}

Matrix6 BlueRov2Heavy::rigidBodyCoriolis(const Vector6& nu) const {
  const Vector3 v = nu.head<3>();
  const Vector3 omega = nu.tail<3>();
  const Vector3 linear = params_.mass_kg * v;
  const Vector3 angular = params_.inertia_kg_m2.cwiseProduct(omega);
  return coriolisShape(linear, angular);
}

Matrix6 BlueRov2Heavy::addedMassCoriolis(const Vector6& nu) const {
  const Vector3 linear = added_mass_linear_kg_.cwiseProduct(nu.head<3>());
  const Vector3 angular = added_mass_angular_kg_m2_.cwiseProduct(nu.tail<3>());
  return coriolisShape(linear, angular);
}

Matrix6 BlueRov2Heavy::coriolis(const Vector6& nu) const {
  return rigidBodyCoriolis(nu) + addedMassCoriolis(nu);
}

Matrix6 BlueRov2Heavy::damping(const Vector6& nu_r) const {
  Matrix6 d = Matrix6::Zero();
  // Fossen sign: derivatives are negative, so D = −diag(...) is positive (semi-)definite.
  d.diagonal() = -(params_.linear_damping + params_.quadratic_damping.cwiseProduct(nu_r.cwiseAbs()));
  return d;
}

Vector6 BlueRov2Heavy::restoring(const Vector6& eta) const {
  core::EulerTrig trig;  // yaw is not used
  trig.sphi = std::sin(eta[core::kRoll]);
  trig.cphi = std::cos(eta[core::kRoll]);
  trig.sth = std::sin(eta[core::kPitch]);
  trig.cth = std::cos(eta[core::kPitch]);
  return restoring(trig);
}

Vector6 BlueRov2Heavy::restoring(const core::EulerTrig& trig) const {
  const Scalar sphi = trig.sphi;
  const Scalar cphi = trig.cphi;
  const Scalar sth = trig.sth;
  const Scalar cth = trig.cth;
  const Scalar w = params_.weight_n;
  const Scalar b = params_.buoyancy_n;
  // r_g = 0: the first moment of the weight vanishes; only the buoyancy moment arm remains.
  const Scalar mx = -params_.cb_m.x() * b;  // x_g W − x_b B [N m]
  const Scalar my = -params_.cb_m.y() * b;  // y_g W − y_b B [N m]
  const Scalar mz = -params_.cb_m.z() * b;  // z_g W − z_b B [N m]
  Vector6 g;
  g << (w - b) * sth,                      //
      -(w - b) * cth * sphi,               //
      -(w - b) * cth * cphi,               //
      -my * cth * cphi + mz * cth * sphi,  //
      mz * sth + mx * cth * cphi,          //
      -mx * cth * sphi - my * sth;
  return g;
}

namespace {

/// ν_c = [R(Θ)ᵀ v_c^n; 0].
Vector6 bodyCurrentFrom(const Matrix3& r, const Vector3& current_ned_m_s) {
  Vector6 nu_c = Vector6::Zero();
  nu_c.head<3>() = r.transpose() * current_ned_m_s;
  return nu_c;
}

}  // namespace

Vector6 BlueRov2Heavy::bodyCurrent(const Vector6& eta, const Vector3& current_ned_m_s) const {
  return bodyCurrentFrom(core::rotationZyx(eta[core::kRoll], eta[core::kPitch], eta[core::kYaw]),
                         current_ned_m_s);
}

Vector6 BlueRov2Heavy::nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                             const Vector3& current_ned_m_s) const {
  const core::EulerTrig trig = core::eulerTrig(eta);
  return nuDot(nu, tau, current_ned_m_s, trig, core::rotationZyx(trig));
}

Vector6 BlueRov2Heavy::nuDot(const Vector6& nu, const Vector6& tau, const Vector3& current_ned_m_s,
                             const core::EulerTrig& trig, const Matrix3& r) const {
  const Vector6 nu_c = bodyCurrentFrom(r, current_ned_m_s);
  const Vector6 nu_r = nu - nu_c;
  // Constant, irrotational NED current seen from the rotating body: v̇_c^b = −ω × v_c^b.
  const Vector3 omega = nu.tail<3>();
  const Vector3 current_body = nu_c.head<3>();
  Vector6 nu_c_dot = Vector6::Zero();
  nu_c_dot.head<3>() = -omega.cross(current_body);

  const Vector6 hydro = coriolis(nu_r) * nu_r + damping(nu_r) * nu_r + restoring(trig);
  const Vector6 forcing = tau - hydro;
  return nu_c_dot + mass_inverse_ * forcing;
}

Vector6 BlueRov2Heavy::etaDot(const Vector6& eta, const Vector6& nu) const {
  return core::etaDot(eta, nu);
}

State12 BlueRov2Heavy::derivative(const State12& x, const Vector6& tau,
                                  const Vector3& current_ned_m_s) const {
  const Vector6 eta = x.head<6>();
  const Vector6 nu = x.tail<6>();
  const core::EulerTrig trig = core::eulerTrig(eta);
  State12 xdot;
  xdot.head<6>() = core::etaDot(trig, nu);
  xdot.tail<6>() = nuDot(nu, tau, current_ned_m_s, trig, core::rotationZyx(trig));
  return xdot;
}

}  // namespace auv::sim
