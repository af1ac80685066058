// GainDesign.cpp — the design procedure of GainDesign.hpp (docs/nn-controller.md §11.5,
// docs/gain-design.md §2).
#include "sim_host/tune/GainDesign.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>

#include "sim_host/tune/FilteredNoise.hpp"
#include "sim_host/tune/LoopMargin.hpp"
#include "sim_host/tune/TidyNumber.hpp"

namespace auv::tune {

namespace {

constexpr int kGainDigits = 3;    // significant digits of every gain in the file (docs/gain-design.md §4)
constexpr int kLambdaDigits = 2;  // Λ: a tidy value
/// The anti-windup hold of config/controller/npsauv_paper_normalised.toml (measured there; rule 6 says it
/// only bounds a limit cycle, so the design must not rely on it).
constexpr double kAdaptationHoldShortfall = 0.2;

std::string fmt(double value, int digits = kGainDigits) {
  return tidyText(roundSignificant(value, digits), digits);
}

bool allFinite(const core::Vector6& v) {
  return v.allFinite();
}

/// Empty when the inputs are usable, else what is wrong.
std::string checkInputs(const DesignInputs& in) {
  if (!allFinite(in.inertia) || (in.inertia.array() <= 0.0).any()) {
    return "inertia: every M_ii must be finite and > 0 [kg, kg m²]";
  }
  if (!std::isfinite(in.lag_s) || in.lag_s < 0.0) {
    return "lag: T must be finite and ≥ 0 [s]";
  }
  if (!std::isfinite(in.dt_s) || in.dt_s <= 0.0) {
    return "dt: the control period must be finite and > 0 [s]";
  }
  if (in.hidden_units < 1) {
    return "hidden units: N_h must be ≥ 1";
  }
  if (!std::isfinite(in.filter_cutoff_rad_s) || in.filter_cutoff_rad_s < 0.0) {
    return "filter: the cutoff ω_f must be finite and ≥ 0 [rad/s] (0 = no filter)";
  }
  if (!std::isfinite(in.rules.min_phase_margin_deg) || !(in.rules.min_phase_margin_deg > 0.0) ||
      !(in.rules.min_phase_margin_deg < 90.0)) {
    return "rules: the phase margin budget must be in (0, 90) [deg]";
  }
  const NavigationNoise& n = in.noise;
  for (const core::Vector6* v : {&n.eta_sigma, &n.nu_sigma, &n.eta_drift_sigma, &n.nu_drift_sigma}) {
    if (!allFinite(*v) || (v->array() < 0.0).any()) {
      return "noise: every σ must be finite and ≥ 0";
    }
  }
  for (const core::Vector6* v : {&n.eta_drift_tau_s, &n.nu_drift_tau_s}) {
    if (!allFinite(*v) || (v->array() <= 0.0).any()) {
      return "noise: every drift correlation time must be finite and > 0 [s]";
    }
  }
  if (in.layout.count < 1 || in.layout.count > core::kMaxThrusters || !core::layoutValid(in.layout)) {
    return "thrusters: the layout is not valid (count, directions, limits)";
  }
  for (int j = 0; j < in.layout.count; ++j) {
    if (!(in.allocation_weights(j) > 0.0) || !std::isfinite(in.allocation_weights(j))) {
      return "thrusters: allocation weight of thruster " + std::to_string(j) + " must be finite and > 0";
    }
  }
  const DesignRules& r = in.rules;
  if (!(r.max_crossover_rad_s > r.min_crossover_rad_s) || !(r.min_crossover_rad_s > 0.0) ||
      !(r.crossover_step > 0.0 && r.crossover_step < 1.0)) {
    return "rules: need max crossover > min crossover > 0 and 0 < step < 1";
  }
  return {};
}

/// One rule a candidate breaks: its kind ("phase margin", "noise rule 5 (rate)", …), how far (value/limit,
/// > 1 means broken) and the sentence for the report.
struct Failure {
  std::string kind;
  double excess = 0.0;
  std::string text;
};

struct Candidate {
  GainDesign design;
  std::vector<Failure> failures;
};

/// One sentence per kind: the worst failure of that kind, and how many more of the same kind there are.
std::string summarise(const std::vector<Failure>& failures) {
  std::vector<std::string> kinds;
  for (const Failure& f : failures) {
    bool seen = false;
    for (const std::string& k : kinds) {
      seen = seen || k == f.kind;
    }
    if (!seen) {
      kinds.push_back(f.kind);
    }
  }
  std::string out;
  for (const std::string& k : kinds) {
    const Failure* worst = nullptr;
    int count = 0;
    for (const Failure& f : failures) {
      if (f.kind == k) {
        ++count;
        if (worst == nullptr || f.excess > worst->excess) {
          worst = &f;
        }
      }
    }
    out += (out.empty() ? "" : "; ") + worst->text;
    if (count > 1) {
      out += " (worst of " + std::to_string(count) + " thrusters)";
    }
  }
  return out;
}

Candidate evaluate(const DesignInputs& in, const VehicleLoop& vehicle, double omega_c) {
  Candidate c;
  GainDesign& d = c.design;
  const DesignRules& r = in.rules;
  const double factor = integralFactor(in.hidden_units);
  d.hidden_units = in.hidden_units;
  d.omega_c_design_rad_s = omega_c;
  d.lag_s = in.lag_s;
  d.dt_s = in.dt_s;
  d.filter_cutoff_rad_s = in.filter_cutoff_rad_s;
  d.filter_alpha = filterAlpha(in.filter_cutoff_rad_s, in.dt_s);

  // Steps 2–4, rounded as they go into the file.
  const double lambda = roundSignificant(r.lambda_ratio * omega_c, kLambdaDigits);
  const double f_gain = roundSignificant(r.integral_ratio * omega_c * kPaperKv_per_s / factor, kGainDigits);
  const double g_gain = roundSignificant(f_gain * kPaperG / kPaperF, kGainDigits);
  d.omega_i_rad_s = f_gain * factor / kPaperKv_per_s;
  const LoopParams loop{
      0.0, lambda, d.omega_i_rad_s, in.lag_s, in.dt_s, in.filter_cutoff_rad_s, in.filter_cutoff_rad_s};
  d.s_over_m = roundSignificant(kpForCrossover_rad_s(loop, omega_c) / kPaperKv_per_s, kGainDigits);
  d.k_p_rad_s = d.s_over_m * kPaperKv_per_s;

  core::NnControllerParams& p = d.params;
  p.mode = core::ControllerMode::kNn;
  p.kv = core::Vector6::Constant(kPaperKv_per_s);
  p.lambda = core::Vector6::Constant(lambda);
  for (int i = 0; i < core::kDof; ++i) {
    p.inertia_scale(i) = roundSignificant(d.s_over_m * in.inertia(i), kGainDigits);
  }
  p.f_gain = f_gain;
  p.g_gain = g_gain;
  p.adaptation_hold_shortfall = kAdaptationHoldShortfall;
  p.filter_eta_cutoff_rad_s = core::Vector6::Constant(in.filter_cutoff_rad_s);
  p.filter_nu_cutoff_rad_s = core::Vector6::Constant(in.filter_cutoff_rad_s);
  if (in.kappa) {
    p.kappa = *in.kappa;
  }
  // kz, z_bound, weight_norm_limit, input_scale, init (and κ unless given): NnControllerParams defaults =
  // the paper's file.

  // Step 5: the loop with the rounded values, worst DOF (S_i rounding moves K_P by ≤ 0.5 %), and rule 5:
  // the evaluation of auv_tune check (ControllerCheck.hpp).
  const ControllerCheck check = checkController(p, in.hidden_units, vehicle);
  d.phase_margin_nn_deg = 180.0;
  d.phase_margin_pd_deg = 180.0;
  d.pd_margin_ceiling_deg = 180.0;
  for (const DofCheck& dof : check.dof) {
    if (dof.phase_margin_nn_deg < d.phase_margin_nn_deg) {
      d.phase_margin_nn_deg = dof.phase_margin_nn_deg;
      d.omega_c_nn_rad_s = dof.omega_c_nn_rad_s;
      d.filter_phase_deg = dof.filter_phase_deg;
    }
    if (dof.phase_margin_pd_deg < d.phase_margin_pd_deg) {
      d.phase_margin_pd_deg = dof.phase_margin_pd_deg;
      d.omega_c_pd_rad_s = dof.omega_c_pd_rad_s;
    }
    d.lag_bound = std::max(d.lag_bound, dof.lag_bound);
    d.bound_lag_s = dof.bound_lag_s;
    d.pd_margin_ceiling_deg = std::min(d.pd_margin_ceiling_deg, dof.pd_margin_ceiling_deg);
  }
  d.wrench = check.wrench;
  d.sigma_r = check.wrench.sigma_r;
  d.sigma_tau = check.wrench.sigma_tau;
  d.noise = check.noise;

  if (d.phase_margin_nn_deg < r.min_phase_margin_deg) {
    c.failures.push_back({"phase margin", r.min_phase_margin_deg / std::max(d.phase_margin_nn_deg, 1e-9),
                          "phase margin φ_m(NN) = " + fmt(d.phase_margin_nn_deg) + "° < " +
                              fmt(r.min_phase_margin_deg) + "°"});
  }
  if (d.lag_bound >= 1.0) {
    c.failures.push_back({"lag bound", d.lag_bound, "hard bound T·(Λ + ω_I) = " + fmt(d.lag_bound) + " ≥ 1"});
  }
  for (const ThrusterNoise& t : d.noise) {
    if (!t.rate_ok) {
      c.failures.push_back({"rate", t.tick_change_n / (kNoiseRateWindowFraction * t.rate_window_n),
                            "noise rule 5 (rate), " + t.name + ": tick change " + fmt(t.tick_change_n) +
                                " N > 0.3 × its " + fmt(t.rate_window_n) + " N window"});
    }
    if (!t.range_ok) {
      c.failures.push_back({"range", kNoiseRangeSigmas * t.sigma_n / (kNoiseRangeFraction * t.limit_n),
                            "noise rule 5 (range), " + t.name + ": 3σ_f = " + fmt(3.0 * t.sigma_n) +
                                " N > 0.1 × its " + fmt(t.limit_n) + " N limit"});
    }
  }
  return c;
}

}  // namespace

DesignOutcome designGains(const DesignInputs& in) {
  DesignOutcome out;
  if (std::string bad = checkInputs(in); !bad.empty()) {
    out.status = DesignStatus::kBadInput;
    out.message = std::move(bad);
    return out;
  }
  VehicleLoop vehicle;
  vehicle.inertia = in.inertia;
  vehicle.layout = in.layout;
  vehicle.thruster_names = in.thruster_names;
  vehicle.dt_s = in.dt_s;
  vehicle.lag_s = in.lag_s;
  vehicle.noise = in.noise;
  vehicle.min_phase_margin_deg = in.rules.min_phase_margin_deg;
  const int rank = allocatorPseudoInverse(in.layout, in.allocation_weights, vehicle.pinv);
  if (rank < core::kDof) {
    out.status = DesignStatus::kBadInput;
    out.message = "thrusters: the effectiveness matrix has rank " + std::to_string(rank) + " < 6";
    return out;
  }

  const DesignRules& r = in.rules;
  double cap = r.max_crossover_rad_s;
  std::string cap_reason = "static-thruster maximum " + fmt(r.max_crossover_rad_s) +
                           " rad/s (the paper's K_P = 0.1·220 on the normalised plant)";
  if (in.lag_s > 0.0 && r.max_lag_product / in.lag_s < cap) {
    cap = r.max_lag_product / in.lag_s;
    cap_reason = "ω_c·T ≤ " + fmt(r.max_lag_product) + " with T = " + fmt(in.lag_s) + " s";
  }

  std::vector<Limitation> limitations;
  std::vector<Failure> last_failures;
  double last_rejected_rad_s = 0.0;
  for (int k = 0;; ++k) {
    const double omega_c = cap * (1.0 - r.crossover_step * static_cast<double>(k));
    if (omega_c < r.min_crossover_rad_s) {
      break;
    }
    Candidate c = evaluate(in, vehicle, omega_c);
    if (c.failures.empty()) {
      if (!last_failures.empty() && last_rejected_rad_s < cap) {
        limitations.push_back({last_rejected_rad_s, summarise(last_failures) + " (last candidate rejected)"});
      }
      c.design.omega_c_cap_rad_s = cap;
      c.design.cap_reason = cap_reason;
      c.design.limitations = limitations;
      out.status = DesignStatus::kOk;
      out.design = std::move(c.design);
      return out;
    }
    if (k == 0) {
      limitations.push_back({omega_c, summarise(c.failures)});
    }
    last_failures = std::move(c.failures);
    last_rejected_rad_s = omega_c;
  }
  std::ostringstream msg;
  msg << "no safe design: ";
  if (last_failures.empty()) {
    msg << "the crossover cap " << fmt(cap) << " rad/s (" << cap_reason << ") is below the floor "
        << fmt(r.min_crossover_rad_s) << " rad/s";
  } else {
    msg << "every crossover from " << fmt(cap) << " rad/s (" << cap_reason << ") down to the floor "
        << fmt(r.min_crossover_rad_s) << " rad/s breaks a rule; at " << fmt(last_rejected_rad_s)
        << " rad/s: " << summarise(last_failures);
  }
  out.status = DesignStatus::kNoSafeDesign;
  out.message = msg.str();
  return out;
}

}  // namespace auv::tune
