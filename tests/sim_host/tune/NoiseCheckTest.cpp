// NoiseCheckTest.cpp — rule 5 per thruster (sim_host/tune/NoiseCheck) against the numbers of
// docs/nn-controller.md §11.3: the shipped gains (S = 0.1·M_ii, Kv = 220, Λ = 5 /s) with the noise of
// config/scenarios/npsauv_paper_current_noise.toml on config/vehicles/npsauv_thrusters.toml.
#include "sim_host/tune/NoiseCheck.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "TuneTestSupport.hpp"
#include "core/allocation/ThrusterEffectiveness.hpp"
#include "core/allocation/WeightedPseudoInverse.hpp"

namespace auv::tune {
namespace {

struct Shipped {
  DesignInputs in = test::npsWithPaperNoise(0.1);
  core::PseudoInverse pinv = core::PseudoInverse::Zero();
  core::Vector6 sigma_tau = core::Vector6::Zero();

  Shipped() {
    (void)core::weightedPseudoInverse(core::buildEffectiveness(in.layout), core::ThrusterVector::Ones(),
                                      core::firstThrustersMask(in.layout.count), pinv);
    for (int i = 0; i < core::kDof; ++i) {
      sigma_tau(i) =
          0.1 * in.inertia(i) * 220.0 * std::hypot(in.noise.nu_sigma(i), 5.0 * in.noise.eta_sigma(i));
    }
  }
};

TEST(NoiseCheck, ShippedGainsGiveTheFiguresOfSection113) {
  const Shipped s;
  // §11.3: σ_τ = 332, 531, 1308 N; 23, 275, 115 N m.
  const double expected_tau[] = {332.0, 531.0, 1308.0, 23.0, 275.0, 115.0};
  for (int i = 0; i < core::kDof; ++i) {
    EXPECT_NEAR(s.sigma_tau(i), expected_tau[i], 0.01 * expected_tau[i] + 0.5) << "DOF " << i;
  }
  const std::vector<ThrusterNoise> n = checkNoise(s.in.layout, s.in.thruster_names, s.pinv, s.in.dt_s,
                                                  s.sigma_tau, std::sqrt(2.0) * s.sigma_tau);
  ASSERT_EQ(n.size(), 8U);
  // 166 N per surge, 267 N per lateral, 333 N per vertical thruster; √2σ = 235, 377, 470 N against windows of
  // 64.8, 86.4, 126 N: every thruster fails the rate rule; 3σ is 35–42 % of the reverse limits: range fails
  // too.
  const double sigma[] = {166.0, 166.0, 267.0, 267.0, 333.0, 333.0, 333.0, 333.0};
  const double window[] = {64.8, 64.8, 86.4, 86.4, 126.0, 126.0, 126.0, 126.0};
  const double limit[] = {1440.0, 1440.0, 1920.0, 1920.0, 2800.0, 2800.0, 2800.0, 2800.0};
  for (int j = 0; j < 8; ++j) {
    const ThrusterNoise& t = n[static_cast<std::size_t>(j)];
    EXPECT_NEAR(t.sigma_n, sigma[j], 1.0) << t.name;
    EXPECT_NEAR(t.tick_change_n, std::sqrt(2.0) * sigma[j], 1.5) << t.name;
    EXPECT_NEAR(t.rate_window_n, window[j], 1e-9) << t.name;
    EXPECT_DOUBLE_EQ(t.limit_n, limit[j]) << t.name;
    EXPECT_FALSE(t.rate_ok) << t.name;
    EXPECT_FALSE(t.range_ok) << t.name;
    EXPECT_GT(3.0 * t.sigma_n, 0.34 * t.limit_n) << t.name;
    EXPECT_LT(3.0 * t.sigma_n, 0.43 * t.limit_n) << t.name;
  }
}

TEST(NoiseCheck, ATenthOfTheNoisePassesAndAnUnlimitedRateAlwaysPasses) {
  Shipped s;
  s.in.layout.thrusters[0].rate_limit_n_per_s = 0.0;  // no rate limit on T1
  const std::vector<ThrusterNoise> n = checkNoise(s.in.layout, s.in.thruster_names, s.pinv, s.in.dt_s,
                                                  0.01 * s.sigma_tau, 0.01 * std::sqrt(2.0) * s.sigma_tau);
  for (const ThrusterNoise& t : n) {
    EXPECT_TRUE(t.rate_ok && t.range_ok) << t.name;
  }
  const std::vector<ThrusterNoise> loud = checkNoise(s.in.layout, s.in.thruster_names, s.pinv, s.in.dt_s,
                                                     s.sigma_tau, std::sqrt(2.0) * s.sigma_tau);
  EXPECT_TRUE(loud[0].rate_ok);   // unlimited
  EXPECT_FALSE(loud[1].rate_ok);  // same noise, 64.8 N window
}

}  // namespace
}  // namespace auv::tune
