// LoopMarginTest.cpp — the loop model of sim_host/tune/LoopMargin against the numbers docs/nn-controller.md
// §11.1–§11.4 derives for the shipped gains and for the hand-made rule design
// (tests/data/chatter/ctl_rule.toml).
#include "sim_host/tune/LoopMargin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace auv::tune {
namespace {

constexpr double kDt_s = 0.001;
// Shipped gains (docs/nn-controller.md §11.1): K_P = 0.1·220, Λ = 5, ω_I = 545·16.4/220 (the factor at V̂(0)).
constexpr double kShippedKp = 22.0;
constexpr double kShippedLambda = 5.0;
constexpr double kShippedOmegaI = 545.0 * 16.4 / 220.0;

TEST(LoopMargin, PdCrossoverAndMarginMatchTheTableOfSection112) {
  // §11.2: T = 0 → 22.5 rad/s, 76.2°; T = 0.1 → 13.8 rad/s, 15.2°; T = 0.02 → 20.9 rad/s, 52.7°.
  const double lags[] = {0.0, 0.02, 0.1};
  const double omega[] = {22.5, 20.9, 13.8};
  const double margin[] = {76.2, 52.7, 15.2};
  for (int i = 0; i < 3; ++i) {
    const LoopParams pd{kShippedKp, kShippedLambda, 0.0, lags[i], kDt_s};
    const double wc = crossover_rad_s(pd);
    EXPECT_NEAR(wc, omega[i], 0.05) << "T = " << lags[i];
    EXPECT_NEAR(phaseMargin_deg(pd, wc), margin[i], 0.1) << "T = " << lags[i];
    EXPECT_NEAR(pd.k_p_rad_s * loopGainPerKp(pd, wc), 1.0, 1e-9);
  }
}

TEST(LoopMargin, NnCrossoverAndMarginMatchTheTableOfSection112) {
  // §11.2: NN at T = 0: 34.4 rad/s, 30.0°; T = 0.1: 21.1 rad/s, −51.8°.
  const LoopParams nn0{kShippedKp, kShippedLambda, kShippedOmegaI, 0.0, kDt_s};
  const double wc0 = crossover_rad_s(nn0);
  EXPECT_NEAR(wc0, 34.4, 0.1);
  EXPECT_NEAR(phaseMargin_deg(nn0, wc0), 30.0, 0.2);
  const LoopParams nn1{kShippedKp, kShippedLambda, kShippedOmegaI, 0.1, kDt_s};
  const double wc1 = crossover_rad_s(nn1);
  EXPECT_NEAR(wc1, 21.1, 0.1);
  EXPECT_NEAR(phaseMargin_deg(nn1, wc1), -51.8, 0.2);
}

TEST(LoopMargin, TheHandMadeRuleDesignHas43DegreesAsSection114Predicts) {
  // ctl_rule.toml: S = 0.02·M (K_P = 4.4), Λ = 1, F = 10.9 → ω_I = 10.9·16.4/220; §11.4: φ_m 43° (PD 54°).
  const LoopParams nn{0.02 * 220.0, 1.0, 10.9 * 16.4 / 220.0, 0.1, kDt_s};
  EXPECT_NEAR(phaseMargin_deg(nn, crossover_rad_s(nn)), 43.0, 0.5);
  LoopParams pd = nn;
  pd.omega_i_rad_s = 0.0;
  EXPECT_NEAR(phaseMargin_deg(pd, crossover_rad_s(pd)), 54.0, 0.5);
}

TEST(LoopMargin, KpForCrossoverPutsTheCrossoverThere) {
  LoopParams loop{0.0, 1.0, 0.8, 0.1, kDt_s};
  loop.k_p_rad_s = kpForCrossover_rad_s(loop, 4.0);
  EXPECT_NEAR(crossover_rad_s(loop), 4.0, 1e-9);
  EXPECT_NEAR(loop.k_p_rad_s, 4.1, 0.05);  // ≈ ω_c because Λ, ω_I ≪ ω_c
}

TEST(LoopMargin, HardBoundsOfSection111) {
  // T ≥ 1/(Λ + ω_I) = 21.9 ms for the shipped gains (§11.1); the PD ceiling at Λ = 5, T = 0.1 is 19.5°.
  const LoopParams shipped{kShippedKp, kShippedLambda, kShippedOmegaI, 0.0219, kDt_s};
  EXPECT_NEAR(lagBound(shipped), 1.0, 0.01);
  const LoopParams pd{kShippedKp, kShippedLambda, 0.0, 0.1, kDt_s};
  EXPECT_NEAR(pdMarginCeiling_deg(pd), 19.5, 0.05);
}

TEST(LoopMargin, TheHandMadeVehicleDesignWithItsFilterHas37DegreesAsSection121Says) {
  // tests/data/tune/npsauv_vehicle_hand.toml: ctl_rule.toml's gains and a 40 rad/s filter on η and ν;
  // docs/nn-controller.md §12.1: 37° (NN) and 48° (PD) with the filter, atan(4.2/40) = 6° at ω_c.
  const LoopParams nn{0.02 * 220.0, 1.0, 10.9 * 16.0 / 220.0, 0.1, kDt_s, 40.0, 40.0};
  const double wc = crossover_rad_s(nn);
  EXPECT_NEAR(phaseMargin_deg(nn, wc), 37.0, 0.5);
  LoopParams unfiltered = nn;
  unfiltered.eta_cutoff_rad_s = 0.0;
  unfiltered.nu_cutoff_rad_s = 0.0;
  EXPECT_NEAR(phaseMargin_deg(unfiltered, wc) - phaseMargin_deg(nn, wc),
              180.0 / std::numbers::pi * std::atan(wc / 40.0), 1e-9);
  EXPECT_NEAR(phaseMargin_deg(unfiltered, crossover_rad_s(unfiltered)), 43.0, 0.5);
  LoopParams pd = nn;
  pd.omega_i_rad_s = 0.0;
  EXPECT_NEAR(phaseMargin_deg(pd, crossover_rad_s(pd)), 48.0, 0.5);
  // The filter's magnitude: |L| falls by √(1 + (ω/ω_f)²), so the crossover moves down a little.
  EXPECT_NEAR(nn.k_p_rad_s * loopGainPerKp(nn, wc), 1.0, 1e-9);
  EXPECT_NEAR(loopGainPerKp(unfiltered, wc) / loopGainPerKp(nn, wc), std::hypot(1.0, wc / 40.0), 1e-12);
  EXPECT_LT(wc, crossover_rad_s(unfiltered));
  // Hard bounds with the filter: T_b = T + 1/ω_f.
  EXPECT_NEAR(boundLag_s(nn), 0.125, 1e-12);
  EXPECT_NEAR(lagBound(nn), 0.125 * (1.0 + 10.9 * 16.0 / 220.0), 1e-12);
}

TEST(LoopMargin, DifferentEtaAndNuCutoffsUseTheGeneralLeadTerm) {
  // Nearly equal cutoffs through the general (complex) path give the single-cutoff figures.
  const LoopParams same{4.4, 1.0, 0.79, 0.1, kDt_s, 40.0, 40.0};
  LoopParams near = same;
  near.nu_cutoff_rad_s = 40.0 * (1.0 + 1e-12);
  const double wc = crossover_rad_s(same);
  EXPECT_NEAR(crossover_rad_s(near), wc, 1e-9);
  EXPECT_NEAR(phaseMargin_deg(near, wc), phaseMargin_deg(same, wc), 1e-9);
  // Filtering only the position costs less phase than filtering both, filtering only the velocity more
  // than filtering nothing.
  LoopParams eta_only = same;
  eta_only.nu_cutoff_rad_s = 0.0;
  LoopParams none = same;
  none.eta_cutoff_rad_s = 0.0;
  none.nu_cutoff_rad_s = 0.0;
  const double pm_eta_only = phaseMargin_deg(eta_only, crossover_rad_s(eta_only));
  EXPECT_GT(pm_eta_only, phaseMargin_deg(same, wc));
  EXPECT_LT(pm_eta_only, phaseMargin_deg(none, crossover_rad_s(none)));
  EXPECT_DOUBLE_EQ(boundLag_s(eta_only), 0.1);  // T alone when the cutoffs differ
}

}  // namespace
}  // namespace auv::tune
