// DrawRun.cpp — see DrawRun.hpp.
#include "sim_host/campaign/DrawRun.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace auv::sim::campaign {

namespace {

constexpr std::array<const char*, 6> kDofNames{"x", "y", "z", "roll", "pitch", "yaw"};

class RowBuilder {
 public:
  /// A text field; a comma, quote or line break in it becomes a blank (the rows are unquoted CSV).
  void add(std::string name, std::string value) {
    std::replace_if(
        value.begin(), value.end(),
        [](char ch) { return ch == ',' || ch == '"' || ch == '\n' || ch == '\r'; }, ' ');
    row_.names.push_back(std::move(name));
    row_.values.push_back(std::move(value));
  }
  void number(std::string name, double v) { add(std::move(name), shortestDecimal(v)); }
  void integer(std::string name, std::int64_t v) { add(std::move(name), std::to_string(v)); }
  void unsignedInteger(std::string name, std::uint64_t v) { add(std::move(name), std::to_string(v)); }
  CsvRow take() { return std::move(row_); }

 private:
  CsvRow row_;
};

/// The thrust-limit / rate-limit split and the thrust rate of RunMetrics, once the metrics carry them
/// (sim_host/offline/RunRecorder.hpp); until then only saturation_fraction exists and these columns are
/// absent. Checked at compile time, so the row's columns are what the metrics have.
template <class M>
void addAllocationLimits(RowBuilder& row, const std::string& p, const M& m) {
  if constexpr (requires { m.thrust_limit_fraction; }) {
    row.number(p + "thrust_limit_fraction", m.thrust_limit_fraction);
  }
  if constexpr (requires { m.rate_limit_fraction; }) {
    row.number(p + "rate_limit_fraction", m.rate_limit_fraction);
  }
  if constexpr (requires { m.thrust_rate_rms_n_per_s; }) {
    row.number(p + "thrust_rate_rms_n_per_s", m.thrust_rate_rms_n_per_s);
  }
}

const char* dynamicsName(ThrusterDynamics d) {
  switch (d) {
    case ThrusterDynamics::kStatic:
      return "static";
    case ThrusterDynamics::kFirstOrder:
      return "first_order";
    case ThrusterDynamics::kThirdOrderVonBenzon:
      return "third_order";
  }
  return "?";
}

}  // namespace

std::string shortestDecimal(double v) {
  if (std::isnan(v)) {
    return "nan";
  }
  std::array<char, 32> buf{};
  const std::to_chars_result r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

bool runDraw(const Scenario& scenario, const Draw& draw, DrawResult& out, std::string& error) {
  const Scenario drawn = applyDraw(scenario, draw);
  out.draw = draw;
  out.scenario_name = drawn.name;
  out.duration_s = drawn.duration_s;
  out.transient_s = drawn.transient_s;
  out.thruster_dynamics = dynamicsName(drawn.thruster_dynamics);
  for (std::size_t i = 0; i < kCampaignControllers.size(); ++i) {
    const OfflineRunResult r = runOffline(drawn, kCampaignControllers[i], OfflineOutputs{});
    if (!r.ok) {
      error = std::string(controllerName(kCampaignControllers[i])) + ": " + r.error;
      return false;
    }
    out.outcome[i] = ControllerOutcome{r.metrics, r.divergence, r.wall_s};
  }
  return true;
}

CsvRow toRow(const DrawResult& result) {
  RowBuilder row;
  const Draw& d = result.draw;
  row.unsignedInteger("draw", d.index);
  row.unsignedInteger("seed", d.seed);
  row.add("scenario", result.scenario_file);
  row.number("duration_s", result.duration_s);
  row.number("transient_s", result.transient_s);
  row.number("mass_scale", d.mismatch.mass_scale);
  row.number("ix_scale", d.mismatch.inertia_scale[0]);
  row.number("iy_scale", d.mismatch.inertia_scale[1]);
  row.number("iz_scale", d.mismatch.inertia_scale[2]);
  row.number("added_mass_scale", d.mismatch.added_mass_scale);
  row.number("damping_scale", d.mismatch.damping_scale);
  row.number("xg_offset_m", d.mismatch.xg_offset_m);
  row.number("yg_offset_m", d.mismatch.yg_offset_m);
  row.number("zg_scale", d.mismatch.zg_scale);
  row.add("thruster_dynamics", result.thruster_dynamics);
  row.number("thruster_tau_s", d.thruster_tau_s);
  double gain_min = 1.0;
  for (int i = 0; i < d.thruster_count; ++i) {
    row.number("thrust_gain_" + std::to_string(i), d.thrust_gain[i]);
    gain_min = i == 0 ? d.thrust_gain[i] : std::min(gain_min, d.thrust_gain[i]);
  }
  row.number("thrust_gain_min", gain_min);
  row.integer("fault", d.fault_thruster >= 0 ? 1 : 0);
  row.integer("fault_thruster", d.fault_thruster);
  if (d.fault_thruster >= 0) {
    row.number("fault_at_s", d.fault_at_s);
  } else {
    row.add("fault_at_s", "");
  }
  row.number("current_speed_m_s", d.current_speed_m_s);
  row.number("current_direction_rad", d.current_direction_rad);
  row.unsignedInteger("current_seed", d.current_seed);
  row.unsignedInteger("noise_seed", d.noise_seed);
  row.unsignedInteger("drift_seed", d.drift_seed);
  row.number("dx_m", d.pose_offset_m[0]);
  row.number("dy_m", d.pose_offset_m[1]);
  row.number("dz_m", d.pose_offset_m[2]);
  row.number("dyaw_rad", d.yaw_offset_rad);
  for (std::size_t c = 0; c < kCampaignControllers.size(); ++c) {
    const std::string p = std::string(controllerName(kCampaignControllers[c])) + "_";
    const ControllerOutcome& o = result.outcome[c];
    for (std::size_t k = 0; k < kDofNames.size(); ++k) {
      row.number(p + "rms_" + kDofNames[k], o.metrics.rms[k]);
    }
    for (std::size_t k = 0; k < kDofNames.size(); ++k) {
      row.number(p + "rms_nav_" + kDofNames[k], o.metrics.rms_nav[k]);
    }
    row.number(p + "saturation_fraction", o.metrics.saturation_fraction);
    addAllocationLimits(row, p, o.metrics);
    row.number(p + "z_norm_max", std::max(o.metrics.z_norm_max_first, o.metrics.z_norm_max_second));
    const bool diverged = o.divergence.diverged();
    row.integer(p + "diverged", diverged ? 1 : 0);
    row.add(p + "diverged_t_s", diverged ? shortestDecimal(o.divergence.t_s) : "");
    row.add(p + "diverged_reason", diverged ? violationName(o.divergence.what) : "");
  }
  return row.take();
}

}  // namespace auv::sim::campaign
