// OceanCurrentTest.cpp — the current model: constant current in NED and MSS form, and the slowly varying
// Gauss–Markov current reproducible per seed, bounded in speed and direction, actually varying, and with
// the configured statistics when the bounds do not bite.
#include "sim_host/env/OceanCurrent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace auv::sim {
namespace {

constexpr Scalar kPi = std::numbers::pi_v<Scalar>;

TEST(OceanCurrent, ConstantCurrentInNedAndMssForm) {
  OceanCurrentParams p;
  p.speed_m_s = 0.3;
  p.direction_rad = 0.5 * kPi;  // flowing East
  p.vertical_m_s = 0.01;
  OceanCurrent c;
  c.init(p);
  for (int i = 0; i < 100; ++i) {
    const Vector3 v = c.sample(0.1 * i);
    EXPECT_NEAR(v.x(), 0.0, 1e-16);
    EXPECT_NEAR(v.y(), 0.3, 1e-16);
    EXPECT_EQ(v.z(), 0.01);
  }
  const NpsCurrent m = c.sampleMss(20.0);
  EXPECT_EQ(m.speed_mps, 0.3);
  EXPECT_EQ(m.direction_rad, 0.5 * kPi);
  EXPECT_EQ(m.heave_mps, 0.01);
  const Vector3 ne = OceanCurrent::toNed(NpsCurrent{0.2, -0.25 * kPi, 0.0});
  EXPECT_NEAR(ne.x(), 0.2 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(ne.y(), -0.2 / std::sqrt(2.0), 1e-15);
}

OceanCurrentParams varying(std::uint64_t seed) {
  OceanCurrentParams p;
  p.mode = CurrentMode::kGaussMarkov;
  p.speed_m_s = 0.25;
  p.direction_rad = 1.0;
  p.speed_time_constant_s = 60.0;
  p.speed_sigma_m_s = 0.1;  // large against the bounds so that clamping happens
  p.speed_min_m_s = 0.1;
  p.speed_max_m_s = 0.4;
  p.direction_time_constant_s = 60.0;
  p.direction_sigma_rad = 0.3;
  p.direction_max_deviation_rad = 0.4;
  p.seed = seed;
  return p;
}

TEST(OceanCurrent, GaussMarkovIsReproduciblePerSeed) {
  OceanCurrent a;
  OceanCurrent b;
  OceanCurrent c;
  a.init(varying(5));
  b.init(varying(5));
  c.init(varying(6));
  int differ = 0;
  for (int i = 0; i < 10000; ++i) {
    const Scalar t = 0.1 * i;
    const Vector3 va = a.sample(t);
    ASSERT_EQ(va, b.sample(t));
    differ += va != c.sample(t) ? 1 : 0;
  }
  EXPECT_GT(differ, 9990);
}

TEST(OceanCurrent, GaussMarkovStaysWithinBoundsAndVariesSlowly) {
  const OceanCurrentParams p = varying(11);
  OceanCurrent c;
  c.init(p);
  const Scalar dt = 0.1;
  Scalar v_min = 1e9;
  Scalar v_max = -1e9;
  Scalar b_min = 1e9;
  Scalar b_max = -1e9;
  Scalar largest_speed_step = 0.0;
  NpsCurrent previous = c.sampleMss(0.0);
  EXPECT_EQ(previous.speed_mps, p.speed_m_s);  // starts at the mean
  for (int i = 1; i <= 100000; ++i) {          // 10⁴ s ≈ 170 time constants
    const NpsCurrent m = c.sampleMss(dt * i);
    v_min = std::min(v_min, m.speed_mps);
    v_max = std::max(v_max, m.speed_mps);
    b_min = std::min(b_min, m.direction_rad);
    b_max = std::max(b_max, m.direction_rad);
    largest_speed_step = std::max(largest_speed_step, std::abs(m.speed_mps - previous.speed_mps));
    const Vector3 v = c.ned();
    EXPECT_NEAR(std::hypot(v.x(), v.y()), m.speed_mps, 1e-15);
    previous = m;
  }
  EXPECT_GE(v_min, p.speed_min_m_s);
  EXPECT_LE(v_max, p.speed_max_m_s);
  EXPECT_GE(b_min, p.direction_rad - p.direction_max_deviation_rad);
  EXPECT_LE(b_max, p.direction_rad + p.direction_max_deviation_rad);
  // It varies over the whole band (bounds reached) …
  EXPECT_NEAR(v_min, p.speed_min_m_s, 1e-12);
  EXPECT_NEAR(v_max, p.speed_max_m_s, 1e-12);
  // … but slowly: per 0.1 s step the increment std is σ √(1 − e^{−2Δt/T}) ≈ 5.8e-3 m/s; 6σ bound.
  const Scalar step_sigma =
      p.speed_sigma_m_s * std::sqrt(1.0 - std::exp(-2.0 * dt / p.speed_time_constant_s));
  EXPECT_LT(largest_speed_step, 6.0 * step_sigma);
}

TEST(OceanCurrent, GaussMarkovHasTheConfiguredStatisticsInsideWideBounds) {
  OceanCurrentParams p = varying(3);
  p.speed_min_m_s = 0.0;
  p.speed_max_m_s = 10.0;
  p.speed_sigma_m_s = 0.02;
  p.speed_time_constant_s = 10.0;
  OceanCurrent c;
  c.init(p);
  const Scalar dt = 1.0;
  const int n = 100000;  // 10⁴ correlation times
  Scalar sum = 0.0;
  Scalar sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Scalar v = c.sampleMss(dt * i).speed_mps;
    sum += v;
    sum_sq += v * v;
  }
  const Scalar mean = sum / n;
  const Scalar std_dev = std::sqrt(sum_sq / n - mean * mean);
  // Correlated samples: the effective count is ≈ N (1 − a)/(1 + a), a = e^{−Δt/T} (≈ 5000 here).
  const Scalar a = std::exp(-dt / p.speed_time_constant_s);
  const Scalar n_eff = n * (1.0 - a) / (1.0 + a);
  EXPECT_NEAR(mean, p.speed_m_s, 5.0 * p.speed_sigma_m_s / std::sqrt(n_eff));
  EXPECT_NEAR(std_dev, p.speed_sigma_m_s, 5.0 * p.speed_sigma_m_s / std::sqrt(2.0 * n_eff));
}

TEST(OceanCurrent, TimeNotAdvancingKeepsTheValue) {
  OceanCurrent c;
  c.init(varying(1));
  c.sample(0.0);
  const Vector3 v1 = c.sample(5.0);
  EXPECT_EQ(c.sample(5.0), v1);
  EXPECT_EQ(c.sample(4.0), v1);  // going back does not rewind or advance
  EXPECT_NE(c.sample(5.1), v1);
}

}  // namespace
}  // namespace auv::sim
