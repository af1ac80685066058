// ControllerCheckTest.cpp — the rules of docs/nn-controller.md §11.5 for an existing controller file
// (sim_host/tune/ControllerCheck, auv_tune check; docs/gain-design.md §5) on the NPS AUV II at T = 0.1 s:
// the paper's gains fail every loop rule (§11.2); the shipped vehicle file has its predicted 37° (NN) and 48°
// (PD) with its 40 rad/s filter, passes the noise rule only because of that filter, and fails a 45° budget
// on the NN margin alone; a file the design mode wrote passes its own check.
#include "sim_host/tune/ControllerCheck.hpp"

#include <gtest/gtest.h>

#include <string>

#include "TuneTestSupport.hpp"
#include "config/ControllerConfig.hpp"
#include "sim_host/tune/CheckReport.hpp"
#include "sim_host/tune/GainDesign.hpp"

namespace auv::tune {
namespace {

using test::npsWithVehicleNoise;
using test::vehicleLoopOf;

core::NnControllerParams loadFile(const std::string& path) {
  const config::Loaded<core::NnControllerParams> p = config::loadController(path);
  EXPECT_TRUE(p.ok()) << config::formatErrors(p.errors);
  return p.value.value_or(core::NnControllerParams{});
}

core::NnControllerParams loadShipped(const std::string& name) {
  return loadFile(test::configPath("controller/" + name));
}

/// The first, hand-made vehicle design (docs/nn-controller.md §12.1), kept as test data: 36.9° with its
/// filter.
core::NnControllerParams loadHandMadeVehicle() {
  return loadFile(std::string(AUV_TEST_DATA_DIR) + "/tune/npsauv_vehicle_hand.toml");
}

TEST(ControllerCheck, ThePaperGainsFailEveryLoopRuleAtATenthSecondLag) {
  const VehicleLoop v = vehicleLoopOf(npsWithVehicleNoise(0.1));
  const ControllerCheck c = checkController(loadShipped("npsauv_paper_normalised.toml"), core::kNnHidden, v);
  EXPECT_FALSE(c.pass);
  for (const DofCheck& d : c.dof) {
    // §11.2 at T = 0.1 s: NN −51.8° (factor 16.4; 16 here), PD 15.2°; T(Λ + ω_I) ≈ 4.5; ω_I/ω_c ≈ 1.9.
    EXPECT_NEAR(d.phase_margin_nn_deg, -51.5, 1.0);
    EXPECT_NEAR(d.phase_margin_pd_deg, 15.2, 0.2);
    EXPECT_FALSE(d.margin_nn_ok);
    EXPECT_FALSE(d.margin_pd_ok);
    EXPECT_FALSE(d.lag_bound_ok);
    EXPECT_FALSE(d.rule4_ok);
    EXPECT_DOUBLE_EQ(d.filter_phase_deg, 0.0);
  }
  // And the noise rule with the vehicle's jitter and no filter (§12.2): the surge thrusters' tick change is
  // well beyond 0.3 × their window.
  EXPECT_FALSE(c.noise[0].rate_ok);
}

TEST(ControllerCheck,
     TheHandMadeVehicleFileHasItsPredictedMarginsAndFailsAFortyFiveDegreeBudgetOnTheNnMarginOnly) {
  VehicleLoop v = vehicleLoopOf(npsWithVehicleNoise(0.1));
  const core::NnControllerParams p = loadHandMadeVehicle();
  const ControllerCheck c = checkController(p, core::kNnHidden, v);
  EXPECT_FALSE(c.pass);
  for (const DofCheck& d : c.dof) {
    EXPECT_NEAR(d.k_p_rad_s, 4.4, 0.001);
    EXPECT_NEAR(d.phase_margin_nn_deg, 36.9, 0.1);  // docs/nn-controller.md §12.1: 37° with the filter
    EXPECT_NEAR(d.phase_margin_pd_deg, 47.7, 0.1);  // 48°
    EXPECT_NEAR(d.filter_phase_deg, 6.0, 0.1);      // atan(4.2/40)
    EXPECT_FALSE(d.margin_nn_ok);
    EXPECT_TRUE(d.margin_pd_ok);
    EXPECT_TRUE(d.lag_bound_ok);
    EXPECT_TRUE(d.rule4_ok);
    EXPECT_NEAR(d.integral_ratio, 0.188, 0.001);
  }
  for (const ThrusterNoise& t : c.noise) {
    EXPECT_TRUE(t.rate_ok && t.range_ok) << t.name;
    EXPECT_LT(t.tick_change_n, 0.02 * t.rate_window_n) << t.name;  // the filter: ≈ 1.2–1.4 % of the window
  }
  // The budget is the only thing it misses: at 35° every check passes.
  v.min_phase_margin_deg = 35.0;
  EXPECT_TRUE(checkController(p, core::kNnHidden, v).pass);

  // Without its filter the margins are §11.4's 43°/54° and the noise rule fails in surge (§12.2: 1.3×).
  core::NnControllerParams unfiltered = p;
  unfiltered.filter_eta_cutoff_rad_s.setZero();
  unfiltered.filter_nu_cutoff_rad_s.setZero();
  const ControllerCheck u = checkController(unfiltered, core::kNnHidden, v);
  EXPECT_NEAR(u.dof[0].phase_margin_nn_deg, 43.0, 0.5);
  EXPECT_NEAR(u.dof[0].phase_margin_pd_deg, 54.0, 0.5);
  EXPECT_FALSE(u.noise[0].rate_ok);
  EXPECT_FALSE(u.pass);
}

TEST(ControllerCheck, ReportHasOneVerdictPerCheckAndTheNumbers) {
  const VehicleLoop v = vehicleLoopOf(npsWithVehicleNoise(0.1));
  const core::NnControllerParams p = loadHandMadeVehicle();
  const std::string text = checkReport(checkController(p, core::kNnHidden, v), p, v,
                                       {"npsauv_vehicle.toml", "npsauv", "thrusters.toml", "test noise"});
  EXPECT_NE(text.find("FAIL  NN phase margin φ_m = 36.9° (needs ≥ 45.0°)"), std::string::npos) << text;
  EXPECT_NE(text.find("PASS  PD phase margin φ_m = 47.7°"), std::string::npos) << text;
  EXPECT_NE(text.find("PASS  hard bound T_b·(Λ + ω_I) = 0.224"), std::string::npos) << text;
  EXPECT_NE(text.find("PASS  rule 4 ω_I/ω_c = 0.188"), std::string::npos) << text;
  EXPECT_NE(text.find("PASS  T1_stern_port rate"), std::string::npos) << text;
  EXPECT_NE(text.find("result: FAIL (6 of 40 checks failed)"), std::string::npos) << text;
}

TEST(ControllerCheck, ADesignPassesItsOwnCheck) {
  for (const double cutoff : {0.0, 20.0, 40.0}) {
    DesignInputs in = npsWithVehicleNoise(0.1);
    in.filter_cutoff_rad_s = cutoff;
    const DesignOutcome out = designGains(in);
    ASSERT_EQ(out.status, DesignStatus::kOk) << out.message;
    const ControllerCheck c = checkController(out.design->params, core::kNnHidden, vehicleLoopOf(in));
    EXPECT_TRUE(c.pass) << "ω_f = " << cutoff;
    EXPECT_NEAR(c.dof[0].phase_margin_nn_deg, out.design->phase_margin_nn_deg, 0.2) << "ω_f = " << cutoff;
  }
}

TEST(ControllerCheck, TheShippedVehicleFilePassesAtFortyFiveDegrees) {
  const VehicleLoop v = vehicleLoopOf(npsWithVehicleNoise(0.1));
  const ControllerCheck c = checkController(loadShipped("npsauv_vehicle.toml"), core::kNnHidden, v);
  EXPECT_TRUE(c.pass);
  for (const DofCheck& d : c.dof) {
    EXPECT_GE(d.phase_margin_nn_deg, 45.0);  // docs/nn-controller.md §12.1: 45.1°
  }
}

}  // namespace
}  // namespace auv::tune
