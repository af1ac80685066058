// NnControllerLearningTest.cpp — the controller does what it is for: on a simple earth-frame plant with
// an unknown constant disturbance and unmodelled damping, the adapting NN removes most of the tracking
// error that PD alone (same Kv, Λ) leaves, with bounded weights. Plant: M η̈ = τ_η − D η̇ − d, semi-implicit
// Euler at the controller's 1 ms. Not the NPS AUV (that is the closed-loop simulator's job).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/Kinematics.hpp"
#include "core/nn/NnController.hpp"

namespace auv::core {
namespace {

struct RunResult {
  Scalar rms_position_error_m = 0.0;  //!< over the last third of the run [m]
  Scalar final_z_norm = 0.0;          //!< ‖Ẑ‖_F at the end
  bool all_finite = true;
};

RunResult run(ControllerMode mode) {
  NnControllerParams p;  // paper gains, our defaults
  p.mode = mode;
  NnController c;
  c.init(p);

  const Vector6 mass = (Vector6() << 100.0, 100.0, 100.0, 20.0, 20.0, 20.0).finished();  // [kg, kg m²]
  const Vector6 damping = (Vector6() << 50.0, 50.0, 50.0, 10.0, 10.0, 10.0).finished();  // [N s/m, …]
  const Vector6 disturbance = (Vector6() << 300.0, -200.0, 150.0, 10.0, -5.0, 8.0).finished();  // [N, N m]
  constexpr Scalar kDt = 0.001;                                                                 // [s]
  constexpr int kSteps = 30000;                                                                 // 30 s
  constexpr Scalar kOmega = 0.3;      // [rad/s] reference frequency
  constexpr Scalar kAmplitude = 2.0;  // [m]

  Vector6 eta = Vector6::Zero();
  Vector6 eta_dot = Vector6::Zero();
  RunResult res;
  Scalar sq_sum = 0.0;
  int samples = 0;
  for (int n = 0; n < kSteps; ++n) {
    const Scalar t = kDt * n;
    ReferenceSample ref;
    for (int k = 0; k < 3; ++k) {
      const Scalar ph = kOmega * t + k;
      ref.eta_d[k] = kAmplitude * std::sin(ph);
      ref.eta_d_dot[k] = kAmplitude * kOmega * std::cos(ph);
      ref.eta_d_ddot[k] = -kAmplitude * kOmega * kOmega * std::sin(ph);
    }
    Measurement meas;
    meas.eta = eta;
    const Matrix6 j = jacobian(eta);
    meas.nu = j.partialPivLu().solve(eta_dot);
    const ControllerOutput out = c.step(ref, meas);
    res.all_finite = res.all_finite && out.tau_earth.allFinite() && out.faults == kFaultNone;
    const Vector6 acc = (out.tau_earth - damping.cwiseProduct(eta_dot) - disturbance).cwiseQuotient(mass);
    eta_dot += kDt * acc;
    eta += kDt * eta_dot;
    if (n >= 2 * kSteps / 3) {
      sq_sum += out.error.head<3>().squaredNorm();
      ++samples;
    }
    res.final_z_norm = std::hypot(out.w_norm, out.v_norm);
  }
  res.rms_position_error_m = std::sqrt(sq_sum / samples);
  return res;
}

TEST(NnControllerLearningTest, NnRemovesMostOfThePdTrackingErrorWithBoundedWeights) {
  const RunResult pd = run(ControllerMode::kPd);
  const RunResult nn = run(ControllerMode::kNn);
  ASSERT_TRUE(pd.all_finite);
  ASSERT_TRUE(nn.all_finite);
  // PD leaves roughly |d|/(Kv Λ) ≈ 0.4 m of error (constant disturbance, no integral action).
  EXPECT_GT(pd.rms_position_error_m, 0.2);
  EXPECT_LT(nn.rms_position_error_m, 0.2 * pd.rms_position_error_m);
  EXPECT_LT(nn.final_z_norm, 5e3);  // ≈ 1.8e3: the start-up transient (2.5 m initial error) sets it
  RecordProperty("pd_rms_m", std::to_string(pd.rms_position_error_m));
  RecordProperty("nn_rms_m", std::to_string(nn.rms_position_error_m));
  std::printf("PD rms %.4g m, NN rms %.4g m, ||Z|| %.4g\n", pd.rms_position_error_m, nn.rms_position_error_m,
              nn.final_z_norm);
}

}  // namespace
}  // namespace auv::core
