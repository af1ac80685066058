// CampaignDrawTest.cpp — a campaign draw is a pure function of (scenario, spread, SEED, K)
// (sim_host/campaign/CampaignDraw.hpp, docs/campaign.md §3): the same arguments give the same values, the
// mixing is the documented one (pinned), every value stays in its range, and applyDraw puts them where the
// simulator reads them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_host/campaign/CampaignDraw.hpp"
#include "sim_host/campaign/CampaignRng.hpp"
#include "sim_host/campaign/CampaignSummary.hpp"

namespace auv::sim::campaign {
namespace {

Scenario paper() {
  config::Loaded<Scenario> l = loadScenario(std::string(AUV_CONFIG_DIR) + "/scenarios/npsauv_paper.toml");
  EXPECT_TRUE(l.ok());
  return *l.value;
}

TEST(CampaignRng, TheMixingIsTheDocumentedOne) {
  // splitmix64's reference output for state 0 → first value 0xE220A8397B1DCDAF (Vigna's splitmix64.c
  // seeded with 0 returns splitmix64(0x9E3779B97F4A7C15)).
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ULL), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(drawSeed(0U, 0U), 0xE220A8397B1DCDAFULL);
  EXPECT_NE(drawSeed(1U, 0U), drawSeed(0U, 1U));
  CampaignRng a(7U, 3U);
  CampaignRng b(7U, 3U);
  for (int i = 0; i < 100; ++i) {
    const double u = a.unit();
    EXPECT_EQ(u, b.unit());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(CampaignDraw, SameArgumentsSameDrawOtherIndexOtherDraw) {
  const Scenario sc = paper();
  const DrawSpread spread{};
  const Draw a = makeDraw(sc, spread, 42U, 5U);
  const Draw b = makeDraw(sc, spread, 42U, 5U);
  const Draw c = makeDraw(sc, spread, 42U, 6U);
  EXPECT_EQ(a.mismatch.mass_scale, b.mismatch.mass_scale);
  EXPECT_EQ(a.current_direction_rad, b.current_direction_rad);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_NE(a.mismatch.mass_scale, c.mismatch.mass_scale);
}

TEST(CampaignDraw, EveryValueStaysInItsRange) {
  const Scenario sc = paper();
  const DrawSpread s{};
  int faults = 0;
  constexpr int kDraws = 400;
  for (int k = 0; k < kDraws; ++k) {
    const Draw d = makeDraw(sc, s, 1U, static_cast<std::uint64_t>(k));
    for (const double f :
         {d.mismatch.mass_scale, d.mismatch.inertia_scale[0], d.mismatch.inertia_scale[1],
          d.mismatch.inertia_scale[2], d.mismatch.added_mass_scale, d.mismatch.damping_scale}) {
      EXPECT_GE(f, 1.0 - s.mass);
      EXPECT_LT(f, 1.0 + s.mass);
    }
    EXPECT_LE(std::abs(d.mismatch.xg_offset_m), s.cg_xy_m);
    EXPECT_LE(std::abs(d.mismatch.zg_scale - 1.0), s.zg);
    EXPECT_GE(d.thruster_tau_s, 0.05);
    EXPECT_LT(d.thruster_tau_s, 0.15);
    for (int i = 0; i < d.thruster_count; ++i) {
      EXPECT_LE(std::abs(d.thrust_gain[i] - 1.0), s.thrust_gain);
    }
    if (d.fault_thruster >= 0) {
      ++faults;
      EXPECT_LT(d.fault_thruster, d.thruster_count);
      EXPECT_GE(d.fault_at_s, sc.transient_s);
      EXPECT_LT(d.fault_at_s, sc.duration_s);
    }
    EXPECT_LE(d.current_speed_m_s, s.current_max_m_s);
    EXPECT_LT(d.current_direction_rad, 2.0 * std::numbers::pi);
    EXPECT_LE(std::abs(d.yaw_offset_rad), s.yaw_rad);
  }
  EXPECT_GT(faults, kDraws / 2 - 50);  // p = 0.5
  EXPECT_LT(faults, kDraws / 2 + 50);
}

TEST(CampaignDraw, ApplyDrawPutsTheValuesWhereTheSimulatorReadsThem) {
  const Scenario sc = paper();
  DrawSpread s{};
  s.fault_probability = 1.0;
  const Draw d = makeDraw(sc, s, 3U, 0U);
  const Scenario x = applyDraw(sc, d);
  EXPECT_EQ(x.mismatch.damping_scale, d.mismatch.damping_scale);
  EXPECT_EQ(x.thrust_gain, d.thrust_gain);
  EXPECT_EQ(x.thruster_time_constant_s, d.thruster_tau_s);
  EXPECT_EQ(x.esc_fault_thruster, d.fault_thruster);
  EXPECT_TRUE(x.current_enabled);
  EXPECT_EQ(x.current.speed_m_s, d.current_speed_m_s);
  EXPECT_EQ(x.noise.seed, d.noise_seed);
  EXPECT_EQ(x.initial_eta[0], sc.initial_eta[0] + d.pose_offset_m[0]);
  EXPECT_EQ(x.initial_eta[5], sc.initial_eta[5] + d.yaw_offset_rad);
  EXPECT_EQ(x.core.controller.dt_s, sc.core.controller.dt_s) << "the controller keeps the nominal files";
}

TEST(CampaignSummary, PercentileAndRankCorrelation) {
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.95), 4.8);
  std::size_t n = 0;
  EXPECT_DOUBLE_EQ(spearman({1.0, 2.0, 3.0, 4.0}, {10.0, 20.0, 35.0, 1e9}, &n), 1.0);
  EXPECT_EQ(n, 4U);
  EXPECT_DOUBLE_EQ(spearman({1.0, 2.0, 3.0}, {3.0, 2.0, 1.0}, nullptr), -1.0);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(spearman({1.0, 2.0, 3.0}, {0.5, 0.7, inf}, nullptr), 1.0) << "a diverged draw ranks top";
}

}  // namespace
}  // namespace auv::sim::campaign
