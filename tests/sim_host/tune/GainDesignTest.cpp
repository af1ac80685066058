// GainDesignTest.cpp — the design rule of docs/nn-controller.md §11.5 as sim_host/tune/GainDesign applies it
// (docs/gain-design.md §2): the NPS AUV II at T = 0.1 s lands on the hand-made rule design
// (tests/data/chatter/ctl_rule.toml) within the rounding the 45° margin forces; a faster thruster allows a
// faster loop; noise lowers the crossover or refuses; bad inputs are named.
#include "sim_host/tune/GainDesign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "TuneTestSupport.hpp"
#include "config/ControllerConfig.hpp"

namespace auv::tune {
namespace {

using test::npsWithPaperNoise;
using test::vehicleInputs;

GainDesign designOrFail(const DesignInputs& in) {
  const DesignOutcome out = designGains(in);
  EXPECT_EQ(out.status, DesignStatus::kOk) << out.message;
  return out.design.value_or(GainDesign{});
}

TEST(GainDesign, NpsAuvAtTenthSecondLagLandsOnTheRuleDesign) {
  const config::Loaded<core::NnControllerParams> rule =
      config::loadController(std::string(AUV_TEST_DATA_DIR) + "/chatter/ctl_rule.toml");
  ASSERT_TRUE(rule.ok()) << config::formatErrors(rule.errors);
  const DesignInputs in = npsWithPaperNoise(0.1);
  const GainDesign d = designOrFail(in);
  const core::NnControllerParams& p = d.params;

  // ctl_rule.toml: S/M = 0.02, Λ = 1, F = 10.9, G = 1.46, Kv = 220. At T = 0.1 s those give φ_m ≈ 43°
  // (docs/nn-controller.md §11.4); the rule's own 45° lowers ω_c from 4 to ≈ 3.5 rad/s, and everything that
  // scales with it follows: within 25 % (S/M), 15 % (Λ, F, G) of the hand design.
  EXPECT_NEAR(d.s_over_m, 0.02, 0.25 * 0.02);
  for (int i = 0; i < core::kDof; ++i) {
    EXPECT_NEAR(p.inertia_scale(i) / in.inertia(i), d.s_over_m, 0.005 * d.s_over_m) << "DOF " << i;
    EXPECT_NEAR(p.inertia_scale(i), rule.value->inertia_scale(i), 0.25 * rule.value->inertia_scale(i));
    EXPECT_NEAR(p.lambda(i), rule.value->lambda(i), 0.15 * rule.value->lambda(i));
    EXPECT_DOUBLE_EQ(p.kv(i), rule.value->kv(i));
  }
  EXPECT_NEAR(p.f_gain, rule.value->f_gain, 0.15 * rule.value->f_gain);
  EXPECT_NEAR(p.g_gain, rule.value->g_gain, 0.15 * rule.value->g_gain);
  EXPECT_NEAR(p.g_gain / p.f_gain, 73.0 / 545.0, 0.01 * 73.0 / 545.0);
  // The paper's values kept, as ctl_rule.toml keeps them.
  EXPECT_DOUBLE_EQ(p.kappa, rule.value->kappa);
  EXPECT_DOUBLE_EQ(p.kz, rule.value->kz);
  EXPECT_DOUBLE_EQ(p.z_bound, rule.value->z_bound);
  EXPECT_DOUBLE_EQ(p.adaptation_hold_shortfall, rule.value->adaptation_hold_shortfall);
  EXPECT_EQ(p.input_scale, rule.value->input_scale);

  // The chain: cap 0.4/T, lowered by the phase margin (not by noise, which is ~10 % of the windows here).
  EXPECT_DOUBLE_EQ(d.omega_c_cap_rad_s, 4.0);
  ASSERT_FALSE(d.limitations.empty());
  EXPECT_NE(d.limitations.front().reason.find("phase margin"), std::string::npos);
  EXPECT_GE(d.phase_margin_nn_deg, 45.0);
  EXPECT_LT(d.phase_margin_nn_deg, 46.0);  // the highest ω_c that meets it, not a needlessly slow one
  EXPECT_GT(d.phase_margin_pd_deg, d.phase_margin_nn_deg);
  EXPECT_LE(d.omega_c_nn_rad_s * in.lag_s, 0.4);
  EXPECT_LT(d.lag_bound, 1.0);
  EXPECT_LE(d.omega_i_rad_s, 0.2 * d.omega_c_nn_rad_s * 1.01);
  ASSERT_EQ(d.noise.size(), 8U);
  for (const ThrusterNoise& t : d.noise) {
    EXPECT_TRUE(t.rate_ok && t.range_ok) << t.name;
    EXPECT_LT(t.tick_change_n, 0.2 * t.rate_window_n) << t.name;  // §11.4: window × 0.15–0.18 for ctl_rule
  }
}

TEST(GainDesign, ALowerLagGivesAHigherCrossover) {
  const GainDesign slow = designOrFail(npsWithPaperNoise(0.1));
  const GainDesign fast = designOrFail(npsWithPaperNoise(0.05));
  const GainDesign none = designOrFail(npsWithPaperNoise(0.0));
  EXPECT_GT(fast.omega_c_nn_rad_s, 1.5 * slow.omega_c_nn_rad_s);
  EXPECT_GT(fast.params.lambda(0), slow.params.lambda(0));
  EXPECT_GT(fast.params.f_gain, slow.params.f_gain);
  EXPECT_GT(none.omega_c_nn_rad_s, fast.omega_c_nn_rad_s);
  EXPECT_DOUBLE_EQ(none.omega_c_cap_rad_s, 22.0);  // T → 0: the paper's static-thruster K_P
  for (const GainDesign* d : {&slow, &fast, &none}) {
    EXPECT_GE(d->phase_margin_nn_deg, 45.0);
  }
}

TEST(GainDesign, StrongNoiseLowersTheCrossoverByRuleFive) {
  DesignInputs in = npsWithPaperNoise(0.1);
  const GainDesign quiet = designOrFail(in);
  in.noise.eta_sigma *= 10.0;  // 5 mm position noise per sample
  const GainDesign noisy = designOrFail(in);
  EXPECT_LT(noisy.omega_c_nn_rad_s, 0.8 * quiet.omega_c_nn_rad_s);
  ASSERT_FALSE(noisy.limitations.empty());
  EXPECT_NE(noisy.limitations.back().reason.find("noise rule 5 (rate)"), std::string::npos)
      << noisy.limitations.back().reason;
  for (const ThrusterNoise& t : noisy.noise) {
    EXPECT_TRUE(t.rate_ok && t.range_ok) << t.name;
  }
}

TEST(GainDesign, AbsurdNoiseIsRefused) {
  DesignInputs in = npsWithPaperNoise(0.1);
  in.noise.eta_sigma = core::Vector6::Constant(0.05);  // 5 cm and 50 mrad per sample
  const DesignOutcome out = designGains(in);
  EXPECT_EQ(out.status, DesignStatus::kNoSafeDesign);
  EXPECT_FALSE(out.design.has_value());
  EXPECT_NE(out.message.find("noise rule 5"), std::string::npos) << out.message;
}

TEST(GainDesign, DriftAddsToTheTickChange) {
  DesignInputs in = npsWithPaperNoise(0.1);
  const GainDesign white = designOrFail(in);
  in.noise.eta_drift_sigma = core::Vector6::Constant(0.01);  // 1 cm drift, τ = 30 s: +0.26 mm per tick
  const GainDesign drift = designOrFail(in);
  EXPECT_GT(drift.noise[0].tick_change_n, white.noise[0].tick_change_n);
  EXPECT_DOUBLE_EQ(drift.noise[0].sigma_n,
                   white.noise[0].sigma_n);  // the range check sees the white part only
}

TEST(GainDesign, AMeasurementFilterCostsCrossoverAndQuietsTheNoise) {
  // The vehicle scenario's jitter (config/scenarios/npsauv_vehicle_current_noise.toml): without a filter
  // rule 5 holds ω_c near 3 rad/s; with 40 rad/s the filter's atan(ω_c/ω_f) does, and the noise falls to
  // ≈ 1 % of the windows; 20 rad/s costs more phase, so ω_c is lower still.
  DesignInputs in = test::npsWithVehicleNoise(0.1);
  const GainDesign none = designOrFail(in);
  in.filter_cutoff_rad_s = 40.0;
  const GainDesign f40 = designOrFail(in);
  in.filter_cutoff_rad_s = 20.0;
  const GainDesign f20 = designOrFail(in);
  EXPECT_NE(none.limitations.back().reason.find("noise rule 5 (rate)"), std::string::npos);
  EXPECT_NE(f40.limitations.back().reason.find("phase margin"), std::string::npos);
  EXPECT_LT(f20.omega_c_nn_rad_s, f40.omega_c_nn_rad_s);
  for (const GainDesign* d : {&f40, &f20}) {
    EXPECT_GE(d->phase_margin_nn_deg, 45.0);
    EXPECT_LT(d->phase_margin_nn_deg, 46.0);
    EXPECT_NEAR(d->filter_phase_deg,
                180.0 / std::numbers::pi * std::atan(d->omega_c_nn_rad_s / d->filter_cutoff_rad_s), 1e-9);
    EXPECT_DOUBLE_EQ(d->params.filter_eta_cutoff_rad_s(0), d->filter_cutoff_rad_s);
    EXPECT_DOUBLE_EQ(d->params.filter_nu_cutoff_rad_s(5), d->filter_cutoff_rad_s);
    for (const ThrusterNoise& t : d->noise) {
      EXPECT_LT(t.tick_change_n, 0.01 * t.rate_window_n) << t.name;
    }
  }
  EXPECT_NEAR(f40.omega_c_nn_rad_s, 2.76, 0.03);
  EXPECT_NEAR(f40.filter_alpha, 1.0 - std::exp(-0.04), 1e-15);
  // The RMS the range check sees: × √(α/(2 − α)) = 0.141 against the unfiltered σ_r.
  EXPECT_NEAR(f40.sigma_r(0) / f40.wrench.sigma_r_unfiltered(0), 0.1414, 0.0005);
  EXPECT_DOUBLE_EQ(none.params.filter_eta_cutoff_rad_s(0), 0.0);
}

TEST(GainDesign, TheUsersPhaseMarginBudgetMovesTheCrossover) {
  DesignInputs in = test::npsWithVehicleNoise(0.1);
  in.filter_cutoff_rad_s = 40.0;
  in.rules.min_phase_margin_deg = 37.0;
  const GainDesign d = designOrFail(in);
  EXPECT_GE(d.phase_margin_nn_deg, 37.0);
  EXPECT_LT(d.phase_margin_nn_deg, 38.0);
  EXPECT_GT(d.omega_c_nn_rad_s, 3.5);  // near the hand file's 4.2 rad/s
  in.rules.min_phase_margin_deg = 95.0;
  EXPECT_EQ(designGains(in).status, DesignStatus::kBadInput);
}

TEST(GainDesign, BlueRov2HeavyAtT200Lag) {
  const DesignInputs in = vehicleInputs(false, "vehicles/bluerov2_heavy_thrusters.toml", 0.02);
  const GainDesign d = designOrFail(in);
  EXPECT_DOUBLE_EQ(d.omega_c_cap_rad_s, 20.0);
  EXPECT_GE(d.phase_margin_nn_deg, 45.0);
  EXPECT_GT(d.omega_c_nn_rad_s, 15.0);
}

TEST(GainDesign, SameInputsSameBits) {
  const DesignInputs in = npsWithPaperNoise(0.1);
  const GainDesign a = designOrFail(in);
  const GainDesign b = designOrFail(in);
  EXPECT_EQ(a.params.inertia_scale, b.params.inertia_scale);
  EXPECT_EQ(a.params.f_gain, b.params.f_gain);
  EXPECT_EQ(a.phase_margin_nn_deg, b.phase_margin_nn_deg);
}

TEST(GainDesign, BadInputsAreNamed) {
  DesignInputs in = npsWithPaperNoise(0.1);
  in.inertia(2) = -1.0;
  DesignOutcome out = designGains(in);
  EXPECT_EQ(out.status, DesignStatus::kBadInput);
  EXPECT_NE(out.message.find("inertia"), std::string::npos);

  in = npsWithPaperNoise(0.1);
  in.lag_s = -0.1;
  out = designGains(in);
  EXPECT_EQ(out.status, DesignStatus::kBadInput);
  EXPECT_NE(out.message.find("lag"), std::string::npos);

  in = npsWithPaperNoise(0.1);
  in.layout.count = 4;  // surge and lateral only: rank 3
  out = designGains(in);
  EXPECT_EQ(out.status, DesignStatus::kBadInput);
  EXPECT_NE(out.message.find("rank"), std::string::npos) << out.message;
}

TEST(GainDesign, ALagBeyondTheFloorIsRefused) {
  // 0.4/T below the 1 rad/s floor: T = 0.5 s.
  const DesignOutcome out = designGains(npsWithPaperNoise(0.5));
  EXPECT_EQ(out.status, DesignStatus::kNoSafeDesign);
  EXPECT_NE(out.message.find("below the floor"), std::string::npos) << out.message;
}

}  // namespace
}  // namespace auv::tune
