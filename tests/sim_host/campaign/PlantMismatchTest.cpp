// PlantMismatchTest.cpp — the plant-side mismatch of the campaign (sim_host/plant/PlantMismatch.hpp,
// docs/campaign.md §2) does what it says on the models, and its identity changes nothing: a scaled mass
// moves exactly the rigid-body part of the mass matrix, the added-mass factor exactly the added part, the
// identity gives the nominal matrices and ν̇ bit for bit, and a thruster's gain scales its thrust.
#include <gtest/gtest.h>

#include "sim_host/offline/PlantModel.hpp"
#include "sim_host/plant/BlueRov2HeavyParams.hpp"
#include "sim_host/plant/NpsAuvParameters.hpp"
#include "sim_host/thruster/ThrusterModel.hpp"

namespace auv::sim {
namespace {

constexpr double kNpsMass_kg = npsauv::kWeight_N / npsauv::kGravity_mps2;  // 5443.4 kg

Vector6 someState() {
  Vector6 v;
  v << 1.2, 0.1, -0.05, 0.02, -0.03, 0.04;
  return v;
}

TEST(PlantMismatch, ScaledMassMovesTheRigidBodyPartOfTheNpsMassMatrix) {
  PlantMismatch m;
  m.mass_scale = 1.2;
  const auto nominal = makeNpsAuvPlant(NpsVariant::kCorrected);
  const auto heavy = makeNpsAuvPlant(NpsVariant::kCorrected, m);
  const Matrix6 d = heavy->massMatrix() - nominal->massMatrix();
  // Surge, sway, heave: + 0.2·m on the diagonal, nothing on the inertia block.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d(i, i), 0.2 * kNpsMass_kg, 1e-9) << i;
  }
  for (int i = 3; i < 6; ++i) {
    EXPECT_EQ(d(i, i), 0.0) << i;
  }
  // The CG coupling m·S(r_g) scales with the mass too: M(0,4) = m·z_G.
  EXPECT_NEAR(d(0, 4), 0.2 * kNpsMass_kg * npsauv::kZg_m, 1e-9);
}

TEST(PlantMismatch, AddedMassAndInertiaFactorsMoveOnlyTheirTerms) {
  PlantMismatch m;
  m.added_mass_scale = 0.8;
  m.inertia_scale = core::Vector3(1.0, 1.1, 1.0);
  const auto nominal = makeNpsAuvPlant(NpsVariant::kCorrected);
  const auto p = makeNpsAuvPlant(NpsVariant::kCorrected, m);
  // Surge: M(0,0) = m + X_u̇-part; the added part shrinks by 20 %.
  const double added_nominal = nominal->massMatrix()(0, 0) - kNpsMass_kg;
  EXPECT_NEAR(p->massMatrix()(0, 0) - kNpsMass_kg, 0.8 * added_nominal, 1e-9);
  // Pitch: M(4,4) = I_y + added; I_y grows by 10 %, the added part shrinks by 20 %.
  const double added_pitch = nominal->massMatrix()(4, 4) - npsauv::kIy_kgm2;
  EXPECT_NEAR(p->massMatrix()(4, 4), 1.1 * npsauv::kIy_kgm2 + 0.8 * added_pitch, 1e-6);
}

TEST(PlantMismatch, BlueRovMassScalesTheDiagonalMass) {
  PlantMismatch m;
  m.mass_scale = 0.9;
  const auto p = makeBlueRov2HeavyPlant(m);
  EXPECT_NEAR(p->massMatrix()(0, 0), 0.9 * bluerov2heavy::kMass_kg - bluerov2heavy::kXudot_kg, 1e-12);
  EXPECT_NEAR(p->massMatrix()(3, 3), bluerov2heavy::kIxx_kg_m2 - bluerov2heavy::kKpdot_kg_m2, 1e-12);
}

TEST(PlantMismatch, TheIdentityIsTheNominalPlantBitForBit) {
  const CurrentSample current{Vector3(0.1, -0.2, 0.0), NpsCurrent{0.22, 0.4, 0.0}};
  Vector6 eta;
  eta << 1.0, 2.0, 3.0, 0.05, -0.04, 0.3;
  Vector6 tau;
  tau << 300.0, -50.0, 20.0, 10.0, -30.0, 40.0;
  for (const VehicleKind v : {VehicleKind::kNpsAuv, VehicleKind::kBlueRov2Heavy}) {
    const auto a = makePlant(v, NpsVariant::kCorrected);
    const auto b = makePlant(v, NpsVariant::kCorrected, PlantMismatch{});
    EXPECT_TRUE(PlantMismatch{}.isIdentity());
    EXPECT_EQ(a->massMatrix(), b->massMatrix());
    const Vector6 da = a->nuDot(eta, someState(), tau, current);
    const Vector6 db = b->nuDot(eta, someState(), tau, current);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(da[i], db[i]) << i;  // exact, not near
    }
  }
}

TEST(PlantMismatch, DampingAndCgChangeTheDynamics) {
  const CurrentSample current{};
  const Vector6 eta = Vector6::Zero();
  const auto nominal = makeNpsAuvPlant(NpsVariant::kCorrected);
  PlantMismatch damp;
  damp.damping_scale = 1.25;
  const Vector6 d0 = nominal->nuDot(eta, someState(), Vector6::Zero(), current);
  const Vector6 d1 =
      makeNpsAuvPlant(NpsVariant::kCorrected, damp)->nuDot(eta, someState(), Vector6::Zero(), current);
  EXPECT_LT(d1[0], d0[0]) << "more surge resistance decelerates faster";
  // No restoring lever (z_G = z_B): a rolled vehicle at rest feels no roll moment.
  PlantMismatch flat;
  flat.zg_scale = 0.0;
  Vector6 rolled = Vector6::Zero();
  rolled[3] = 0.2;
  EXPECT_LT(nominal->nuDot(rolled, Vector6::Zero(), Vector6::Zero(), current)[3], -1e-3);
  EXPECT_NEAR(makeNpsAuvPlant(NpsVariant::kCorrected, flat)
                  ->nuDot(rolled, Vector6::Zero(), Vector6::Zero(), current)[3],
              0.0, 1e-12);
}

TEST(PlantMismatch, AThrusterGainScalesItsThrust) {
  ThrusterModelParams p;
  p.dynamics = ThrusterDynamics::kStatic;
  p.thruster.max_forward_thrust_n = 100.0;  // [N]
  p.thruster.max_reverse_thrust_n = 80.0;   // [N]
  ThrusterModel nominal;
  nominal.init(p);
  p.thrust_gain = 0.9;
  ThrusterModel weak;
  weak.init(p);
  nominal.setCommand(0.5, 0.0);
  weak.setCommand(0.5, 0.0);
  const double t_nominal = nominal.step(0.0, 0.001);
  ASSERT_GT(t_nominal, 0.0);
  EXPECT_DOUBLE_EQ(weak.step(0.0, 0.001), 0.9 * t_nominal);
}

}  // namespace
}  // namespace auv::sim
