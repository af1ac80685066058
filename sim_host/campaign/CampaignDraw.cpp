// CampaignDraw.cpp — see CampaignDraw.hpp.
#include "sim_host/campaign/CampaignDraw.hpp"

#include <algorithm>
#include <numbers>

#include "sim_host/campaign/CampaignRng.hpp"

namespace auv::sim::campaign {

namespace {
/// A factor in [1 − s, 1 + s].
double factor(CampaignRng& rng, double s) {
  return rng.uniform(1.0 - s, 1.0 + s);
}
}  // namespace

Draw makeDraw(const Scenario& scenario, const DrawSpread& spread, std::uint64_t seed, std::uint64_t draw) {
  CampaignRng rng(seed, draw);
  Draw d;
  d.index = draw;
  d.seed = seed;
  // The order below is the documented one (docs/campaign.md §3): never reorder, only append.
  d.mismatch.mass_scale = factor(rng, spread.mass);
  d.mismatch.inertia_scale[0] = factor(rng, spread.mass);
  d.mismatch.inertia_scale[1] = factor(rng, spread.mass);
  d.mismatch.inertia_scale[2] = factor(rng, spread.mass);
  d.mismatch.added_mass_scale = factor(rng, spread.mass);
  d.mismatch.damping_scale = factor(rng, spread.mass);
  d.mismatch.xg_offset_m = rng.uniform(-spread.cg_xy_m, spread.cg_xy_m);
  d.mismatch.yg_offset_m = rng.uniform(-spread.cg_xy_m, spread.cg_xy_m);
  d.mismatch.zg_scale = factor(rng, spread.zg);
  d.thruster_tau_s = scenario.thruster_time_constant_s * rng.uniform(spread.tau_lo, spread.tau_hi);
  d.thruster_count = scenario.plant_thrusters.layout.count;
  for (int i = 0; i < core::kMaxThrusters; ++i) {
    const double g = factor(rng, spread.thrust_gain);  // drawn for every slot: the count moves nothing
    d.thrust_gain[i] = i < d.thruster_count ? g : 1.0;
  }
  const bool fails = rng.unit() < spread.fault_probability;
  const int which = rng.index(std::max(d.thruster_count, 1));
  // The failure falls in the measured window (after the transient), so it shows in the metrics.
  const double at_s = rng.uniform(scenario.transient_s, scenario.duration_s);
  if (fails && d.thruster_count > 0) {
    d.fault_thruster = which;
    d.fault_at_s = at_s;
  }
  d.current_speed_m_s = rng.uniform(0.0, spread.current_max_m_s);
  d.current_direction_rad = rng.uniform(0.0, 2.0 * std::numbers::pi);
  d.current_seed = rng.seed();
  d.noise_seed = rng.seed();
  d.drift_seed = rng.seed();
  for (double& p : d.pose_offset_m) {
    p = rng.uniform(-spread.pose_m, spread.pose_m);
  }
  d.yaw_offset_rad = rng.uniform(-spread.yaw_rad, spread.yaw_rad);
  return d;
}

Scenario applyDraw(const Scenario& scenario, const Draw& draw) {
  Scenario s = scenario;
  s.mismatch = draw.mismatch;
  s.thrust_gain = draw.thrust_gain;
  s.thruster_time_constant_s = draw.thruster_tau_s;
  if (draw.fault_thruster >= 0) {
    s.esc_fault_thruster = draw.fault_thruster;
    s.esc_fault_at_s = draw.fault_at_s;
  }
  OceanCurrentParams& c = s.current;
  if (!s.current_enabled) {
    c = OceanCurrentParams{};  // constant mode
    s.current_enabled = true;
  }
  c.speed_m_s = draw.current_speed_m_s;
  c.direction_rad = draw.current_direction_rad;
  c.speed_min_m_s = std::min(c.speed_min_m_s, c.speed_m_s);
  c.speed_max_m_s = std::max(c.speed_max_m_s, c.speed_m_s);
  c.seed = draw.current_seed;
  s.noise.seed = draw.noise_seed;
  s.noise.drift_seed = draw.drift_seed;
  for (int i = 0; i < 3; ++i) {
    s.initial_eta[i] += draw.pose_offset_m[static_cast<std::size_t>(i)];
  }
  s.initial_eta[core::kYaw] += draw.yaw_offset_rad;
  return s;
}

}  // namespace auv::sim::campaign
