// ControllerConfigTest.cpp — the shipped controller configs load, the paper's gains come back exactly, the
// paper file agrees with the NnParams.hpp defaults, and the schema's optional parts behave as documented.
#include "config/ControllerConfig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ConfigTestSupport.hpp"

namespace auv::config {
namespace {

using test::configPath;
using test::describe;
using test::hasError;

TEST(ControllerConfig, PaperFileLoadsWithThePaperGainsExactly) {
  const Loaded<core::NnControllerParams> l = loadController(configPath("controller/npsauv_paper.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::NnControllerParams& p = *l.value;
  // Kuljača et al. §5: Kv = 220·I, Λ = 5·I, F = 545·I, G = 73·I, κ = 0.0005 — bit-exact.
  EXPECT_EQ(p.mode, core::ControllerMode::kNn);
  EXPECT_EQ(p.kv, core::Vector6::Constant(220.0));
  EXPECT_EQ(p.lambda, core::Vector6::Constant(5.0));
  EXPECT_EQ(p.f_gain, 545.0);
  EXPECT_EQ(p.g_gain, 73.0);
  EXPECT_EQ(p.kappa, 0.0005);
  EXPECT_EQ(p.dt_s, 0.001);
}

TEST(ControllerConfig, PaperFileEqualsTheNnParamsDefaultsField_by_field) {
  // NnParams.hpp holds the paper values plus our documented choices; the shipped file must not drift.
  const Loaded<core::NnControllerParams> l = loadController(configPath("controller/npsauv_paper.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::NnControllerParams& p = *l.value;
  const core::NnControllerParams d{};
  EXPECT_EQ(p.mode, d.mode);
  EXPECT_EQ(p.kv, d.kv);
  EXPECT_EQ(p.lambda, d.lambda);
  EXPECT_EQ(p.f_gain, d.f_gain);
  EXPECT_EQ(p.g_gain, d.g_gain);
  EXPECT_EQ(p.kappa, d.kappa);
  EXPECT_EQ(p.kz, d.kz);
  EXPECT_EQ(p.z_bound, d.z_bound);
  EXPECT_EQ(p.input_scale, d.input_scale);
  EXPECT_EQ(p.init_v_range, d.init_v_range);
  EXPECT_EQ(p.init_w_range, d.init_w_range);
  EXPECT_EQ(p.seed, d.seed);
  EXPECT_EQ(p.weight_norm_limit, d.weight_norm_limit);
  EXPECT_EQ(p.dt_s, d.dt_s);
  EXPECT_EQ(p.inertia_scale, d.inertia_scale);
}

TEST(ControllerConfig, BlueRovFileLoadsWithItsOwnSmallerGains) {
  const Loaded<core::NnControllerParams> l = loadController(configPath("controller/bluerov2_heavy.toml"));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::NnControllerParams& p = *l.value;
  core::Vector6 kv;
  kv << 30.0, 30.0, 40.0, 4.0, 4.0, 4.0;
  EXPECT_EQ(p.kv, kv);
  EXPECT_EQ(p.lambda, core::Vector6::Constant(2.5));
  EXPECT_EQ(p.f_gain, 2.0);
  EXPECT_EQ(p.g_gain, 0.27);
  EXPECT_EQ(p.kappa, 0.15);
  EXPECT_EQ(p.kz, 0.002);
  EXPECT_EQ(p.z_bound, 50.0);
  EXPECT_EQ(p.input_scale(core::kNnBlockEtaD + core::kX), 0.5);
  EXPECT_EQ(p.input_scale(core::kNnBlockEta + core::kZ), 0.5);
  EXPECT_EQ(p.input_scale(core::kNnBlockEta + core::kYaw), 1.0);
  // The reason for the file: a 0.5 m error through Kv·Λ must stay well inside the ±86.6 N surge capacity
  // (4 × 30.62 N × cos 45°, bluerov2_heavy_thrusters.toml).
  EXPECT_LT(p.kv(core::kX) * p.lambda(core::kX) * 0.5, 0.5 * 4.0 * 30.62 * std::sqrt(0.5));
}

constexpr const char* kMinimal = R"(
mode = "nn"
[gains]
kv = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
lambda = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
[tuning]
f_gain = 10.0
g_gain = 5
kappa = 0
[robust]
kz = 0
z_bound = 0
[init]
v_range = 0.1
w_range = 0.0
seed = 9007199254740993
)";

TEST(ControllerConfig, OptionalKeysKeepTheirDefaultsAndIntegersAreAccepted) {
  const std::string path = test::writeTemp("minimal_controller.toml", kMinimal);
  const Loaded<core::NnControllerParams> l = loadController(path);
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::NnControllerParams& p = *l.value;
  const core::NnControllerParams d{};
  EXPECT_EQ(p.kv(5), 6.0);
  EXPECT_EQ(p.g_gain, 5.0);                 // TOML integer widened
  EXPECT_EQ(p.seed, 9007199254740993ULL);   // 2^53 + 1: the seed is read as an integer, not via double
  EXPECT_EQ(p.input_scale, d.input_scale);  // [input_scale] omitted
  EXPECT_EQ(p.dt_s, d.dt_s);
  EXPECT_EQ(p.weight_norm_limit, d.weight_norm_limit);
  EXPECT_EQ(p.inertia_scale, d.inertia_scale);
}

TEST(ControllerConfig, InertiaScaleIsReadWhenGiven) {
  const std::string text =
      test::replaceOnce(kMinimal, "lambda = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
                        "lambda = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n"
                        "inertia_scale = [6023.3, 9639.9, 23755.3, 4181.25, 50022.3, 20874.1]");
  const Loaded<core::NnControllerParams> l = loadController(test::writeTemp("inertia_controller.toml", text));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->inertia_scale(core::kX), 6023.3);
  EXPECT_EQ(l.value->inertia_scale(core::kYaw), 20874.1);
}

TEST(ControllerConfig, InputScaleBlocksAreIndependent) {
  const std::string text = std::string(kMinimal) + "[input_scale]\neta = [2.0, 2.0, 2.0, 3.0, 3.0, 3.0]\n";
  const Loaded<core::NnControllerParams> l = loadController(test::writeTemp("scale_controller.toml", text));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  const core::NnControllerParams& p = *l.value;
  const core::NnInputVector d = core::defaultNnInputScale();
  for (int i = 0; i < core::kNnInputs; ++i) {
    const bool in_eta_block = i >= core::kNnBlockEta && i < core::kNnBlockEta + core::kDof;
    const double expected = !in_eta_block ? d(i) : (i < core::kNnBlockEta + 3 ? 2.0 : 3.0);
    EXPECT_EQ(p.input_scale(i), expected) << "x[" << i << "]";
  }
}

TEST(ControllerConfig, PdModeMayLeaveBothWeightRangesZero) {
  std::string text = test::replaceOnce(kMinimal, "mode = \"nn\"", "mode = \"pd\"");
  text = test::replaceOnce(text, "v_range = 0.1", "v_range = 0.0");
  const Loaded<core::NnControllerParams> l = loadController(test::writeTemp("pd_controller.toml", text));
  ASSERT_TRUE(l.ok()) << describe(l.errors);
  EXPECT_EQ(l.value->mode, core::ControllerMode::kPd);
}

TEST(ControllerConfig, AllMissingSectionsAreReportedTogether) {
  const std::string path = test::writeTemp("empty_controller.toml", "# nothing\n");
  const Loaded<core::NnControllerParams> l = loadController(path);
  EXPECT_FALSE(l.value.has_value());
  for (const char* key : {"mode", "gains", "tuning", "robust", "init"}) {
    EXPECT_TRUE(hasError(l.errors, path, key, "missing required key")) << key << "\n" << describe(l.errors);
  }
  EXPECT_EQ(l.errors.size(), 5U) << describe(l.errors);
}

}  // namespace
}  // namespace auv::config
