// ControllerTomlTest.cpp — the controller file auv_tune prints (sim_host/tune/ControllerToml) loads with the
// firmware's controller loader (firmware/config/ControllerConfig) and gives back the designed values.
#include "sim_host/tune/ControllerToml.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "TuneTestSupport.hpp"
#include "config/ControllerConfig.hpp"

namespace auv::tune {
namespace {

config::Loaded<core::NnControllerParams> loadText(const std::string& text, const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  {
    std::ofstream file(path);
    file << text;
  }
  config::Loaded<core::NnControllerParams> loaded = config::loadController(path);
  (void)std::remove(path.c_str());
  return loaded;
}

void expectRoundTrip(const DesignInputs& in, const std::string& name) {
  const DesignOutcome out = designGains(in);
  ASSERT_EQ(out.status, DesignStatus::kOk) << out.message;
  const GainDesign& d = *out.design;
  const std::string text = controllerToml(d, in, {"vehicle", "thrusters.toml", "test noise", "auv_tune …"});
  const config::Loaded<core::NnControllerParams> loaded = loadText(text, name);
  ASSERT_TRUE(loaded.ok()) << config::formatErrors(loaded.errors) << "\n" << text;
  const core::NnControllerParams& p = *loaded.value;
  EXPECT_EQ(p.mode, core::ControllerMode::kNn);
  // The designed values are already rounded to what the file prints, so they come back exactly.
  EXPECT_EQ(p.kv, d.params.kv);
  EXPECT_EQ(p.lambda, d.params.lambda);
  EXPECT_EQ(p.inertia_scale, d.params.inertia_scale);
  EXPECT_EQ(p.f_gain, d.params.f_gain);
  EXPECT_EQ(p.g_gain, d.params.g_gain);
  EXPECT_EQ(p.kappa, d.params.kappa);
  EXPECT_EQ(p.adaptation_hold_shortfall, d.params.adaptation_hold_shortfall);
  EXPECT_EQ(p.kz, d.params.kz);
  EXPECT_EQ(p.z_bound, d.params.z_bound);
  EXPECT_EQ(p.weight_norm_limit, d.params.weight_norm_limit);
  EXPECT_EQ(p.input_scale, d.params.input_scale);
  EXPECT_EQ(p.init_v_range, d.params.init_v_range);
  EXPECT_EQ(p.init_w_range, d.params.init_w_range);
  EXPECT_EQ(p.seed, d.params.seed);
  EXPECT_EQ(p.filter_eta_cutoff_rad_s, d.params.filter_eta_cutoff_rad_s);
  EXPECT_EQ(p.filter_nu_cutoff_rad_s, d.params.filter_nu_cutoff_rad_s);
  // The reasoning is in the file: the derived numbers of docs/gain-design.md §4.
  for (const char* needle : {"K_P = (S/M)·Kv", "NN: ω_c =", "PD: ω_c =", "φ_m =", "·(Λ + ω_I) =",
                             "rate window", "% of the", "ω_I ="}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  }
  // Deterministic: the same design prints the same text.
  EXPECT_EQ(text, controllerToml(d, in, {"vehicle", "thrusters.toml", "test noise", "auv_tune …"}));
}

TEST(ControllerToml, NpsAuvDesignLoadsAndRoundTrips) {
  expectRoundTrip(test::npsWithPaperNoise(0.1), "nps.toml");
}

TEST(ControllerToml, AFilteredDesignLoadsAndRoundTripsWithItsFilterAndReason) {
  DesignInputs in = test::npsWithVehicleNoise(0.1);
  in.filter_cutoff_rad_s = 40.0;
  expectRoundTrip(in, "nps_f40.toml");
  const DesignOutcome out = designGains(in);
  ASSERT_EQ(out.status, DesignStatus::kOk) << out.message;
  const std::string text = controllerToml(*out.design, in, {"npsauv", "t.toml", "noise", "auv_tune …"});
  for (const char* needle :
       {"[measurement_filter]", "eta_cutoff_rad_s = [40.0, 40.0", "nu_cutoff_rad_s = [40.0",
        "Price: atan(ω_c/ω_f) = 3.94°", "its RMS × 0.141", "(1 + s/ω_f)"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  }
}

TEST(ControllerToml, BlueRov2HeavyDesignLoadsAndRoundTrips) {
  expectRoundTrip(test::vehicleInputs(false, "vehicles/bluerov2_heavy_thrusters.toml", 0.02), "bluerov.toml");
}

}  // namespace
}  // namespace auv::tune
