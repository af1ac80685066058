// CheckReport.cpp — the text of auv_tune check (CheckReport.hpp).
#include "sim_host/tune/CheckReport.hpp"

#include <array>
#include <cstddef>
#include <sstream>

#include "sim_host/tune/TidyNumber.hpp"

namespace auv::tune {

namespace {

constexpr int kDigits = 3;
constexpr std::array<const char*, core::kDof> kDofNames = {"x", "y", "z", "φ", "θ", "ψ"};

std::string num(double value) {
  return tidyText(roundSignificant(value, kDigits), kDigits);
}

const char* verdict(bool ok) {
  return ok ? "PASS" : "FAIL";
}

/// "40.0 rad/s", "off", or the six values when they differ.
std::string cutoffs(const core::Vector6& c) {
  if ((c.array() == c(0)).all()) {
    return c(0) > 0.0 ? num(c(0)) + " rad/s" : std::string("off");
  }
  std::string s = "[";
  for (int i = 0; i < core::kDof; ++i) {
    s += (i > 0 ? ", " : "") + num(c(i));
  }
  return s + "] rad/s";
}

}  // namespace

std::string checkReport(const ControllerCheck& check, const core::NnControllerParams& p,
                        const VehicleLoop& vehicle, const CheckProvenance& src) {
  std::ostringstream o;
  int checks = 0;
  int failed = 0;
  const auto count = [&](bool ok) {
    ++checks;
    failed += ok ? 0 : 1;
    return verdict(ok);
  };
  const std::string budget = num(vehicle.min_phase_margin_deg);
  o << "auv_tune check: " << src.controller_file << " (mode "
    << (p.mode == core::ControllerMode::kNn ? "nn" : "pd") << ") on " << src.vehicle << "\n"
    << "  thrusters " << src.thrusters_file << "; T = " << num(vehicle.lag_s)
    << " s; dt = " << num(vehicle.dt_s) << " s; noise: " << src.noise_source << "\n"
    << "  measurement filter: η " << cutoffs(p.filter_eta_cutoff_rad_s) << ", ν "
    << cutoffs(p.filter_nu_cutoff_rad_s) << "; phase margin budget " << budget << "° (rule 2)\n"
    << "  loop: L(s) = K_P(1 + ω_I/s)(s·F_ν + Λ·F_η)/(s²(1 + sT))·e^(−s·dt) (docs/gain-design.md §3)\n";
  for (int i = 0; i < core::kDof; ++i) {
    const DofCheck& d = check.dof[static_cast<std::size_t>(i)];
    o << "DOF " << kDofNames[static_cast<std::size_t>(i)] << ": K_P = " << num(d.k_p_rad_s)
      << " rad/s, Λ = " << num(p.lambda(i)) << " /s, ω_I = " << num(d.omega_i_rad_s)
      << " rad/s, ω_c(NN) = " << num(d.omega_c_nn_rad_s) << " rad/s, ω_c(PD) = " << num(d.omega_c_pd_rad_s)
      << " rad/s\n"
      << "  " << count(d.margin_nn_ok) << "  NN phase margin φ_m = " << num(d.phase_margin_nn_deg)
      << "° (needs ≥ " << budget << "°)";
    if (d.filter_phase_deg != 0.0) {
      o << "; the filter takes " << num(d.filter_phase_deg) << "° of it";
    }
    o << "\n  " << count(d.margin_pd_ok) << "  PD phase margin φ_m = " << num(d.phase_margin_pd_deg)
      << "° (needs ≥ " << budget << "°; ceiling " << num(d.pd_margin_ceiling_deg) << "°)\n"
      << "  " << count(d.lag_bound_ok) << "  hard bound T_b·(Λ + ω_I) = " << num(d.lag_bound)
      << " (needs < 1; T_b = " << num(d.bound_lag_s) << " s)\n"
      << "  " << count(d.rule4_ok) << "  rule 4 ω_I/ω_c = " << num(d.integral_ratio) << " (needs ≤ "
      << num(kRule4MaxRatio) << "; 1/ω_I = " << num(1.0 / d.omega_i_rad_s)
      << " s, 5/ω_c = " << num(5.0 / d.omega_c_nn_rad_s) << " s)\n";
  }
  o << "noise (rule 5), per thruster, σ_τ = S·Kv·σ_r after the filter:\n";
  for (const ThrusterNoise& t : check.noise) {
    o << "  " << count(t.rate_ok) << "  " << t.name << " rate: tick change " << num(t.tick_change_n) << " N";
    if (t.rate_window_n > 0.0) {
      o << " = " << num(100.0 * t.tick_change_n / t.rate_window_n) << " % of its " << num(t.rate_window_n)
        << " N window (needs ≤ 30 %)\n";
    } else {
      o << " (no rate limit)\n";
    }
    o << "  " << count(t.range_ok) << "  " << t.name << " range: 3σ_f = " << num(3.0 * t.sigma_n)
      << " N = " << num(100.0 * 3.0 * t.sigma_n / t.limit_n) << " % of its " << num(t.limit_n)
      << " N limit (needs ≤ 10 %)\n";
  }
  if (failed == 0) {
    o << "result: PASS (" << checks << " checks)\n";
  } else {
    o << "result: FAIL (" << failed << " of " << checks << " checks failed)\n";
  }
  return o.str();
}

}  // namespace auv::tune
