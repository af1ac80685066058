// NpsAuvTest.cpp — properties of the 17-state NPS AUV II beyond the golden rows: the mass matrix
// (docs/nps-auv-model.md §4), and that kCorrected differs from kMss exactly by the documented fixes
// (docs/nps-auv-model.md §6).
#include "sim_host/plant/NpsAuv.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

#include "sim_host/plant/NpsAuvParameters.hpp"

namespace auv::sim {
namespace {

namespace np = npsauv;

constexpr double kMass_kg = np::kWeight_N / np::kGravity_mps2;  // MSS: mass = W/g

NpsAuvConfig mss() {
  return NpsAuvConfig{NpsVariant::kMss, true};
}
NpsAuvConfig correctedSignsOnly() {
  return NpsAuvConfig{NpsVariant::kCorrected, false};
}
NpsAuvConfig correctedFull() {
  return NpsAuvConfig{NpsVariant::kCorrected, true};
}

/// A generic running state: u, v, w, angles, fin angles and rpm all non-zero; rates set by the caller.
State17 runningState(double p, double q, double r) {
  State17 x;
  x << 1.4, 0.08, -0.06, p, q, r, 3.0, -2.0, 15.0, 0.12, -0.07, 0.6, 0.05, -0.08, 0.03, -0.02, 1100.0;
  return x;
}

Input5 someCommand() {
  Input5 ui;
  ui << 0.1, -0.05, 0.02, 0.02, 1200.0;
  return ui;
}

const NpsCurrent kCurrent{0.25, 0.4, 0.05};

// |a − b| ≤ tol·scale for every element.
::testing::AssertionResult allNear(const Vector6& a, const Vector6& b, double tol) {
  const double scale = std::max({a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), 1e-300});
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol * scale) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "max |a−b| = " << err << " > " << tol << "·" << scale
                                       << "\n a = " << a.transpose() << "\n b = " << b.transpose();
}

// ---- Mass matrix -----------------------------------------------------------------------------------

TEST(NpsAuvTest, MassMatrixIsSymmetricPositiveDefinite) {
  const NpsAuv model(mss());
  const Matrix6& m = model.massMatrix();
  EXPECT_EQ(m, m.transpose());  // exactly: MRB and MA are built symmetric
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(m);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 1000.0);  // smallest ≈ roll inertia + added, 4181 kg m²
  EXPECT_EQ(Eigen::LLT<Matrix6>(m).info(), Eigen::Success);
  EXPECT_LT((model.massMatrixInverse() * m - Matrix6::Identity()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(NpsAuvTest, MassMatrixMatchesReferencePrintout) {
  // docs/nps-auv-model.md §4 (printed to 6 significant digits; zeros are structural).
  Matrix6 printed;
  printed << 6023.30, 0, 0, 0, 332.049, 0,         //
      0, 9639.90, 0, -380.575, 0, -485.265,        //
      0, 0, 23755.3, 0, 2749.83, 0,                //
      0, -380.575, 0, 4181.25, 13.58, 86.4506,     //
      332.049, 0, 2749.83, 13.58, 50022.3, 13.58,  //
      0, -485.265, 0, 86.4506, 13.58, 20874.1;
  const NpsAuv model(mss());
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (printed(i, j) == 0.0) {
        EXPECT_EQ(model.massMatrix()(i, j), 0.0) << i << "," << j;
      } else {
        EXPECT_NEAR(model.massMatrix()(i, j) / printed(i, j), 1.0, 6e-6) << i << "," << j;
      }
    }
  }
  // diag(M⁻¹) printed to 5 significant digits.
  const double diag_inv[6] = {1.6608e-4, 1.0423e-4, 4.2366e-5, 2.4004e-4, 2.0127e-5, 4.7965e-5};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(model.massMatrixInverse()(i, i) / diag_inv[i], 1.0, 4e-5) << i;
  }
}

TEST(NpsAuvTest, MassMatrixDoesNotDependOnVariant) {
  EXPECT_EQ(NpsAuv(mss()).massMatrix(), NpsAuv(correctedFull()).massMatrix());
}

// ---- Variant differences ---------------------------------------------------------------------------

TEST(NpsAuvTest, VariantsAgreeExactlyWithoutAngularRates) {
  // p = q = r = 0: the Z_h rigid-body term (∝ p, q), the gyroscopic term (∝ p·r) and — with w_r = 0 —
  // the Cm cross term all vanish, so even the fully corrected model is bit-identical to MSS.
  const NpsAuv a(mss());
  const NpsAuv b(correctedSignsOnly());
  const NpsAuv c(correctedFull());
  State17 x = runningState(0.0, 0.0, 0.0);
  EXPECT_EQ(a.derivative(x, someCommand(), kCurrent), b.derivative(x, someCommand(), kCurrent));
  x[2] = kCurrent.heave_mps;  // w_r = 0
  EXPECT_EQ(a.derivative(x, someCommand(), kCurrent), c.derivative(x, someCommand(), kCurrent));
}

TEST(NpsAuvTest, PitchRateChangesOnlyHeaveTermByTwiceRigidBodyTerm) {
  // q ≠ 0, p = r = 0: only the Z_h sign applies. Δτ = [0, 0, −2·m·(v_r p − u_r q + xG p r + yG q r
  // − zG(p² + q²)), 0, 0, 0] and Δν̇ = M⁻¹·Δτ; η̇ and the actuator rates are untouched.
  const NpsAuv a(mss());
  const NpsAuv b(correctedSignsOnly());
  const double q = 0.04;
  const State17 x = runningState(0.0, q, 0.0);
  const State17 da = a.derivative(x, someCommand(), kCurrent);
  const State17 db = b.derivative(x, someCommand(), kCurrent);
  EXPECT_EQ(da.tail<11>(), db.tail<11>());

  const double u_c = kCurrent.speed_mps * std::cos(kCurrent.direction_rad - x[11]);
  const double u_r = x[0] - u_c;
  const double z_rigid = kMass_kg * (-u_r * q - np::kZg_m * q * q);
  Vector6 dtau = Vector6::Zero();
  dtau[2] = -2.0 * z_rigid;
  const Vector6 predicted = a.massMatrixInverse() * dtau;
  EXPECT_TRUE(allNear(db.head<6>() - da.head<6>(), predicted, 1e-9));
  // Linear heave-from-pitch coupling: |Δẇ| is large (2·m·u_r·q / M33-ish), not round-off.
  EXPECT_GT(std::abs(predicted[2]), 1e-3);
}

TEST(NpsAuvTest, RollAndYawRatesChangeHeaveAndGyroscopicPitchTerms) {
  // p, q, r ≠ 0: Δτ3 = −2·z_rigid and Δτ5 = 2·(Iz − Ix)·p·r.
  const NpsAuv a(mss());
  const NpsAuv b(correctedSignsOnly());
  const double p = 0.05;
  const double q = -0.03;
  const double r = 0.07;
  const State17 x = runningState(p, q, r);
  const State17 da = a.derivative(x, someCommand(), kCurrent);
  const State17 db = b.derivative(x, someCommand(), kCurrent);
  EXPECT_EQ(da.tail<11>(), db.tail<11>());

  const double u_c = kCurrent.speed_mps * std::cos(kCurrent.direction_rad - x[11]);
  const double v_c = kCurrent.speed_mps * std::sin(kCurrent.direction_rad - x[11]);
  const double u_r = x[0] - u_c;
  const double v_r = x[1] - v_c;
  const double z_rigid =
      kMass_kg * (v_r * p - u_r * q + np::kXg_m * p * r + np::kYg_m * q * r - np::kZg_m * (p * p + q * q));
  Vector6 dtau = Vector6::Zero();
  dtau[2] = -2.0 * z_rigid;
  dtau[4] = 2.0 * (np::kIz_kgm2 - np::kIx_kgm2) * p * r;
  const Vector6 predicted = a.massMatrixInverse() * dtau;
  EXPECT_TRUE(allNear(db.head<6>() - da.head<6>(), predicted, 1e-9));
  EXPECT_GT(std::abs(predicted[4]), 1e-3);  // the gyroscopic fix moves q̇ measurably
}

TEST(NpsAuvTest, CrossflowPitchFixIsExactForPureQAndMatchesPredictionForCombinedWq) {
  const NpsAuv off(correctedSignsOnly());
  const NpsAuv on(correctedFull());
  // Pure q (w_r = 0): (w_r + xL q) = −(w_r − xL q) term by term, the two forms are bit-identical.
  State17 x = runningState(0.02, 0.05, -0.03);
  x[2] = kCurrent.heave_mps;
  EXPECT_EQ(off.derivative(x, someCommand(), kCurrent), on.derivative(x, someCommand(), kCurrent));

  // w_r and q both non-zero: Δτ5 = ρ/2·Σ dxL·D·[(w_r − xL q) + (w_r + xL q)]·xL/Ucf = ρ·Σ dxL·D·w_r·xL/Ucf.
  x[2] = 0.2;
  const double w_r = x[2] - kCurrent.heave_mps;
  const double v_c = kCurrent.speed_mps * std::sin(kCurrent.direction_rad - x[11]);
  const double v_r = x[1] - v_c;
  const double q = x[4];
  const double r = x[5];
  const double dx = np::kLength_m / 10.0;
  double sum = 0.0;
  for (int k = 0; k <= 10; ++k) {
    const double xl = -np::kLength_m / 2.0 + k * dx;
    const double vl = v_r + xl * r;
    const double wl = w_r - xl * q;
    const double ucf = std::sqrt(vl * vl + wl * wl) + np::kEpsDrag;
    const double drag = np::kCdy * np::kHx_m * vl * vl + np::kCdz * np::kBx_m * wl * wl;
    sum += dx * drag * w_r * xl / ucf;
  }
  Vector6 dtau = Vector6::Zero();
  dtau[4] = np::kRho_kgpm3 * sum;
  const Vector6 predicted = on.massMatrixInverse() * dtau;
  const State17 d_off = off.derivative(x, someCommand(), kCurrent);
  const State17 d_on = on.derivative(x, someCommand(), kCurrent);
  EXPECT_TRUE(allNear(d_on.head<6>() - d_off.head<6>(), predicted, 1e-9));
  EXPECT_GT(std::abs(predicted[4]), 1e-5);
}

// ---- As-coded behaviour kept in both variants ------------------------------------------------------

TEST(NpsAuvTest, SelfPropulsionPointIsAStraightLineEquilibrium) {
  // prop = 0.012·n_p/u = 1 ⇒ Xprop = 0 and ε ≈ 0 (docs/nps-auv-model.md §5.2): u = 1.2566 m/s at 1000 rpm.
  State17 x = State17::Zero();
  x[16] = 1000.0;
  x[0] = 0.012 * 1000.0 / 60.0 * 2.0 * std::numbers::pi;
  Input5 ui = Input5::Zero();
  ui[4] = 1000.0;
  for (const NpsAuvConfig& cfg : {mss(), correctedFull()}) {
    const State17 xdot = NpsAuv(cfg).derivative(x, ui, NpsCurrent{});
    EXPECT_LT(xdot.head<6>().cwiseAbs().maxCoeff(), 1e-11);  // only the 1e-10 guard remains
    EXPECT_DOUBLE_EQ(xdot[6], x[0]);
    EXPECT_EQ(xdot.tail<5>(), Input5::Zero());
  }
}

TEST(NpsAuvTest, ActuatorStateIsClampedOnlyWhereUsed) {
  // A fin state beyond 20° acts as 20° but keeps ramping towards a command beyond the limit (as coded).
  const NpsAuv model(mss());
  State17 x = runningState(0.0, 0.0, 0.0);
  Input5 ui = someCommand();
  x[12] = 0.5;  // δr state 28.6° > 20°
  ui[0] = 0.6;
  const double limit = 20.0 * std::numbers::pi / 180.0;
  const State17 xdot = model.derivative(x, ui, NpsCurrent{});
  EXPECT_DOUBLE_EQ(xdot[12], (0.6 - limit) / 0.1);
  State17 x_at_limit = x;
  x_at_limit[12] = limit;
  const State17 xdot_at_limit = model.derivative(x_at_limit, ui, NpsCurrent{});
  EXPECT_EQ(xdot.head<12>(), xdot_at_limit.head<12>());  // same forces as the clamped fin
}

TEST(NpsAuvTest, ZeroShaftSpeedUsesMatlabSignOfZero) {
  // n = 0 ⇒ sign(n) = 0 ⇒ ε = −1 exactly; then the eps terms act with ε = −1, the surge force is the
  // resistance −r2·Cd0·u² (prop = 0 ⇒ Xprop = −Cd0).
  const NpsAuv model(mss());
  State17 x = State17::Zero();
  x[0] = 1.0;
  const State17 xdot = model.derivative(x, Input5::Zero(), NpsCurrent{});
  const double r2 = 0.5 * np::kRho_kgpm3 * np::kLength_m * np::kLength_m;
  Vector6 tau = Vector6::Zero();
  tau[0] = -r2 * np::kCd0;
  EXPECT_TRUE(allNear(xdot.head<6>(), model.massMatrixInverse() * tau, 1e-13));
  EXPECT_EQ(NpsAuvHull::matlabSign(0.0), 0.0);
  EXPECT_EQ(NpsAuvHull::matlabSign(-3.0), -1.0);
  EXPECT_EQ(NpsAuvHull::matlabSign(2.0), 1.0);
}

TEST(NpsAuvTest, RestoringMomentFromMetacentricHeight) {
  // At rest with roll φ: only K = −zG·W·cos θ·sin φ acts (W = B, CB at CO).
  const NpsAuv model(mss());
  State17 x = State17::Zero();
  x[9] = 0.3;
  x[10] = 0.1;
  const State17 xdot = model.derivative(x, Input5::Zero(), NpsCurrent{});
  const double zgw = np::kZg_m * np::kWeight_N;
  Vector6 tau = Vector6::Zero();
  tau[3] = -zgw * std::cos(0.1) * std::sin(0.3);
  tau[4] = -zgw * std::sin(0.1);
  EXPECT_TRUE(allNear(xdot.head<6>(), model.massMatrixInverse() * tau, 1e-13));
}

TEST(NpsAuvTest, DerivativeDoesNotAllocate) {
  const NpsAuv model(correctedFull());  // construction (M⁻¹) may allocate; evaluation must not
  const State17 x = runningState(0.02, -0.03, 0.04);
  Eigen::internal::set_is_malloc_allowed(false);
  const State17 xdot = model.derivative(x, someCommand(), kCurrent);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(xdot.allFinite());
}

}  // namespace
}  // namespace auv::sim
