// ThrusterConfigTest.cpp — the shipped thruster layouts load; the BlueROV2 Heavy geometry reproduces the
// reference effectiveness matrix; the NPS AUV design is rank 6 with all thrusters and after any single
// failure, and its limits cover the default trajectory's demand it was sized for.
#include "config/ThrusterConfig.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "ConfigTestSupport.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "core/reference/ReferenceParams.hpp"

namespace auv::config {
namespace {

using test::configPath;
using test::describe;

ThrusterConfig loadOrFail(const std::string& relative) {
  const Loaded<ThrusterConfig> l = loadThrusters(configPath(relative));
  EXPECT_TRUE(l.ok()) << describe(l.errors);
  return l.value.value_or(ThrusterConfig{});
}

/// σ_min / σ_max of B over the thrusters in `mask` (unused columns zeroed).
double conditionRatio(const core::EffectivenessMatrix& b, core::ThrusterMask mask) {
  core::EffectivenessMatrix m = b;
  for (int i = 0; i < core::kMaxThrusters; ++i) {
    if ((mask & (1U << static_cast<unsigned>(i))) == 0U) {
      m.col(i).setZero();
    }
  }
  const core::EffectivenessSvd svd(core::padToSquare(m));  // the core's own SVD of B (no QR preconditioner)
  return svd.singularValues()(core::kDof - 1) / svd.singularValues()(0);
}

TEST(ThrusterConfig, BlueRovHeavyReproducesTheReferenceEffectivenessMatrix) {
  const ThrusterConfig cfg = loadOrFail("vehicles/bluerov2_heavy_thrusters.toml");
  ASSERT_EQ(cfg.layout.count, 8);
  EXPECT_EQ(cfg.names[0], "T1");
  EXPECT_EQ(cfg.names[7], "T8");
  // docs/bluerov2-heavy.md §2.5 (von Benzon et al. 2022 via ViktorNfa/bluerov2_dynamics), rows X Y Z K M N.
  const double h = std::sqrt(0.5);
  Eigen::Matrix<double, 6, 8> expected;
  expected << h, h, -h, -h, 0, 0, 0, 0,                                //
      -h, h, -h, h, 0, 0, 0, 0,                                        //
      0, 0, 0, 0, -1, -1, -1, -1,                                      //
      0.0601, -0.0601, 0.0601, -0.0601, -0.218, 0.218, -0.218, 0.218,  //
      0.0601, 0.0601, -0.0601, -0.0601, 0.12, 0.12, -0.12, -0.12,      //
      -0.1888, 0.1888, 0.1888, -0.1888, 0, 0, 0, 0;
  const core::EffectivenessMatrix b = core::buildEffectiveness(cfg.layout);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 8; ++c) {
      EXPECT_NEAR(b(r, c), expected(r, c), 1e-4)
          << "row " << r << " thruster T" << c + 1;  // 4 printed digits
    }
  }
  for (int i = 0; i < 8; ++i) {
    const core::ThrusterParams& t = cfg.layout.thrusters[static_cast<std::size_t>(i)];
    EXPECT_EQ(t.curve, core::ThrustCurveKind::kT200);
    EXPECT_EQ(t.max_forward_thrust_n, 30.6217534);
    EXPECT_EQ(t.max_reverse_thrust_n, 30.6217534);
    EXPECT_NEAR(t.direction.norm(), 1.0, 1e-15);
  }
  EXPECT_EQ(core::effectivenessRank(b, core::firstThrustersMask(8)), 6);
}

TEST(ThrusterConfig, NpsLayoutIsRankSixWithAllThrustersAndAfterAnySingleFailure) {
  const ThrusterConfig cfg = loadOrFail("vehicles/npsauv_thrusters.toml");
  ASSERT_EQ(cfg.layout.count, 8);
  const core::EffectivenessMatrix b = core::buildEffectiveness(cfg.layout);
  const core::ThrusterMask all = core::firstThrustersMask(8);
  EXPECT_EQ(core::effectivenessRank(b, all), 6);
  for (int failed = 0; failed < 8; ++failed) {
    const core::ThrusterMask mask = all & ~(1U << static_cast<unsigned>(failed));
    EXPECT_EQ(core::effectivenessRank(b, mask), 6)
        << "without " << cfg.names[static_cast<std::size_t>(failed)];
    // Not just numerically: the weakest direction keeps a usable share (the weakest single-failure case,
    // a lost lateral thruster, leaves yaw on the 0.40 m surge-pair arm: ratio ≈ 0.09).
    EXPECT_GT(conditionRatio(b, mask), 0.05) << "without " << cfg.names[static_cast<std::size_t>(failed)];
  }
  // And it really is a minimal redundant design: losing two thrusters of a pair breaks it.
  EXPECT_LT(core::effectivenessRank(b, all & ~0b11U), 6);  // both stern surge thrusters
}

TEST(ThrusterConfig, NpsLimitsCoverThePaperTrajectoryDemandTheyWereSizedFor) {
  // Recompute the sizing of npsauv_thrusters.toml from the reference defaults: peak |η̈d| = 0.2306·(2A)·ω²
  // per DOF, times diag(M) (docs/nps-auv-model.md §4), plus zG·W·sin(A) in roll and pitch, × 2 margin.
  const core::ReferenceParams ref = core::paperSquareWaveDefaults();
  const double peak = (std::sqrt(2.0) - 1.0) * std::exp(-(2.0 - std::sqrt(2.0)));  // 0.2306
  core::Vector6 mass_diag;
  mass_diag << 6023.30, 9639.90, 23755.3, 4181.25, 50022.3, 20874.1;  // [kg, kg m²]
  const double zg_w = 0.061 * 53400.0;                                // [N m/rad]
  core::Vector6 demand;
  for (int i = 0; i < core::kDof; ++i) {
    const double w = ref.filter.bandwidth_rad_s(i);
    const double a = ref.square.amplitude(i);
    const double restoring = (i == core::kRoll || i == core::kPitch) ? zg_w * std::sin(a) : 0.0;
    demand(i) = 2.0 * (mass_diag(i) * peak * 2.0 * a * w * w + restoring);
  }
  const ThrusterConfig cfg = loadOrFail("vehicles/npsauv_thrusters.toml");
  const core::EffectivenessMatrix b = core::buildEffectiveness(cfg.layout);
  const Eigen::Matrix<double, 8, 6> pinv =
      b.transpose() * (b * b.transpose()).inverse();  // equal weights, rank 6 (checked above)
  for (int i = 0; i < 8; ++i) {
    const core::ThrusterParams& t = cfg.layout.thrusters[static_cast<std::size_t>(i)];
    const double worst = pinv.row(i).cwiseAbs().dot(demand.transpose());  // every DOF at its peak at once
    EXPECT_LE(worst, t.max_reverse_thrust_n) << cfg.names[static_cast<std::size_t>(i)];
    EXPECT_LE(worst, t.max_forward_thrust_n) << cfg.names[static_cast<std::size_t>(i)];
    EXPECT_GT(worst, 0.95 * t.max_reverse_thrust_n)
        << "sized tightly: " << cfg.names[static_cast<std::size_t>(i)];
    EXPECT_NEAR(t.max_reverse_thrust_n / t.max_forward_thrust_n, 0.8, 1e-12);
    // Rate limit = full range in 0.05 s (npsauv_thrusters.toml explains why not 0.2 s).
    EXPECT_NEAR(t.rate_limit_n_per_s * 0.05, t.max_forward_thrust_n + t.max_reverse_thrust_n, 1e-9);
  }
}

TEST(ThrusterConfig, AllocationSettingsAndNamesAreRead) {
  const ThrusterConfig cfg = loadOrFail("vehicles/npsauv_thrusters.toml");
  EXPECT_EQ(cfg.allocation.weights.head<8>(), (Eigen::Matrix<double, 8, 1>::Ones()));
  EXPECT_EQ(cfg.allocation.max_redistribution_iterations, 8);
  EXPECT_EQ(cfg.allocation.dt_s, 0.001);
  EXPECT_EQ(cfg.allocation.characteristic_length_m, 0.0);
  EXPECT_EQ(cfg.names[4], "T5_bow_vertical_port");
  EXPECT_EQ(cfg.layout.thrusters[4].position_m, core::Vector3(1.5, -0.14, 0.0));
  EXPECT_EQ(cfg.layout.thrusters[0].deadband_command, 0.02);
  EXPECT_EQ(cfg.layout.thrusters[0].curve, core::ThrustCurveKind::kQuadratic);
}

TEST(ThrusterConfig, DirectionSignAndOptionalAllocationTable) {
  std::string text = test::readText(configPath("vehicles/bluerov2_heavy_thrusters.toml"));
  // Wu-2018 wiring of the same frame: T6 reversed (docs/bluerov2-heavy.md §3). And no [allocation] table at
  // all.
  text = test::replaceOnce(text,
                           "name = \"T6\"\nposition_m = [0.12, -0.218, 0.0]\ndirection = [0.0, 0.0, -1.0]\n"
                           "direction_sign = 1",
                           "name = \"T6\"\nposition_m = [0.12, -0.218, 0.0]\ndirection = [0.0, 0.0, -1.0]\n"
                           "direction_sign = -1");
  const std::size_t a = text.find("[allocation]");
  const std::size_t e = text.find("[[thruster]]");
  ASSERT_LT(a, e);
  text.erase(a, e - a);
  const Loaded<ThrusterConfig> l = loadThrusters(test::writeTemp("rov_signs.toml", text));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->layout.thrusters[5].direction_sign, -1.0);
  EXPECT_EQ(l.value->layout.thrusters[4].direction_sign, 1.0);
  const core::AllocationParams d{};
  EXPECT_EQ(l.value->allocation.weights, d.weights);
  EXPECT_EQ(l.value->allocation.dt_s, d.dt_s);
}

}  // namespace
}  // namespace auv::config
