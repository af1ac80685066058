// MetricsTable.cpp — see MetricsTable.hpp.
#include "sim_host/offline/MetricsTable.hpp"

#include <array>
#include <cstdio>

namespace auv::sim {

namespace {
constexpr std::array<const char*, 6> kDof{"x [m]", "y [m]", "z [m]", "φ [rad]", "θ [rad]", "ψ [rad]"};

/// "e3" → 3 significant decimals in scientific notation, "f1" → fixed with 1 decimal, "x0" → "123×".
std::string fmt(const char* style, double v) {
  std::array<char, 64> b{};
  const int prec = style[1] - '0';
  switch (style[0]) {
    case 'e':
      static_cast<void>(std::snprintf(b.data(), b.size(), "%.*e", prec, v));
      break;
    case 'x':
      static_cast<void>(std::snprintf(b.data(), b.size(), "%.*f×", prec, v));
      break;
    default:
      static_cast<void>(std::snprintf(b.data(), b.size(), "%.*f", prec, v));
      break;
  }
  return b.data();
}
}  // namespace

std::string metricsMarkdown(const Scenario& sc, const std::vector<NamedRun>& runs) {
  std::string s = "## " + sc.name + "\n\n";
  if (!sc.description.empty()) {
    s += sc.description + "\n\n";
  }
  s += "Simulated " + fmt("f0", sc.duration_s) + " s at 1 kHz; metrics after the first " +
       fmt("f0", sc.transient_s) + " s (transient).\n\n";
  s += "| metric |";
  for (const NamedRun& r : runs) {
    s += std::string(" ") + controllerName(r.kind) + " |";
  }
  const NamedRun* nn = nullptr;
  const NamedRun* pd = nullptr;
  for (const NamedRun& r : runs) {
    if (r.kind == ControllerKind::kNn) {
      nn = &r;
    }
    if (r.kind == ControllerKind::kPd) {
      pd = &r;
    }
  }
  const bool ratio = nn != nullptr && pd != nullptr;
  if (ratio) {
    s += " nn/pd |";
  }
  s += "\n|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    s += "---|";
  }
  if (ratio) {
    s += "---|";
  }
  s += "\n";
  // A diverged run has no figures: its cells say so (the metrics of a run that left the model's envelope
  // would describe numerical garbage, not a controller).
  const bool ratio_ok = ratio && !nn->result.divergence.diverged() && !pd->result.divergence.diverged();
  const auto row = [&](const std::string& name, auto get, const char* f, bool with_ratio) {
    s += "| " + name + " |";
    for (const NamedRun& r : runs) {
      s += r.result.divergence.diverged() ? std::string(" diverged |")
                                          : " " + fmt(f, get(r.result.metrics)) + " |";
    }
    if (ratio) {
      const double d = ratio_ok ? get(pd->result.metrics) : 0.0;
      s += with_ratio && d > 0.0 ? " " + fmt("f3", get(nn->result.metrics) / d) + " |" : " |";
    }
    s += "\n";
  };
  for (std::size_t k = 0; k < 6; ++k) {
    row(
        std::string("RMS e ") + kDof[k], [k](const RunMetrics& m) { return m.rms[k]; }, "e3", true);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    row(
        std::string("RMS ηd − η̃ (vs navigation) ") + kDof[k],
        [k](const RunMetrics& m) { return m.rms_nav[k]; }, "e3", true);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    row(
        std::string("max |e| ") + kDof[k], [k](const RunMetrics& m) { return m.max_abs[k]; }, "e3", true);
  }
  row(
      "thrust effort RMS ‖f‖ [N]", [](const RunMetrics& m) { return m.effort_rms_n; }, "f1", true);
  row(
      "max |τ_i| requested [N, N m]", [](const RunMetrics& m) { return m.max_abs_tau; }, "f1", true);
  row(
      "time at any allocation limit [%]", [](const RunMetrics& m) { return 100.0 * m.saturation_fraction; },
      "f2", false);
  row(
      "time at a thrust limit [%]", [](const RunMetrics& m) { return 100.0 * m.thrust_limit_fraction; }, "f2",
      false);
  row(
      "time at a rate limit [%]", [](const RunMetrics& m) { return 100.0 * m.rate_limit_fraction; }, "f2",
      false);
  row(
      "thrust rate RMS [N/s]", [](const RunMetrics& m) { return m.thrust_rate_rms_n_per_s; }, "f1", true);
  row(
      "‖Ŵ‖_F at end", [](const RunMetrics& m) { return m.w_norm_end; }, "f2", false);
  row(
      "‖V̂‖_F at end", [](const RunMetrics& m) { return m.v_norm_end; }, "f2", false);
  row(
      "max ‖Ẑ‖_F, 1st half", [](const RunMetrics& m) { return m.z_norm_max_first; }, "f2", false);
  row(
      "max ‖Ẑ‖_F, 2nd half", [](const RunMetrics& m) { return m.z_norm_max_second; }, "f2", false);
  row(
      "fault (safe-state) ticks", [](const RunMetrics& m) { return static_cast<double>(m.fault_ticks); },
      "f0", false);
  s += "| real-time factor |";
  for (const NamedRun& r : runs) {
    s += " " + fmt("x0", r.result.realtime_factor) + " |";
  }
  if (ratio) {
    s += " |";
  }
  s += "\n\n";
  for (const NamedRun& r : runs) {
    const Divergence& d = r.result.divergence;
    if (d.diverged()) {
      s += std::string("**") + controllerName(r.kind) + " diverged** at t = " + fmt("f3", d.t_s) + " s (" +
           violationName(d.what) + "): η = [";
      for (int i = 0; i < 6; ++i) {
        s += (i == 0 ? "" : ", ") + fmt("e3", d.eta[i]);
      }
      s += "], ν = [";
      for (int i = 0; i < 6; ++i) {
        s += (i == 0 ? "" : ", ") + fmt("e3", d.nu[i]);
      }
      s += "]; the run was stopped there.\n\n";
    }
  }
  s += "RMS of the error over the first and second half of the window (drift check), per DOF, against the "
       "true "
       "state and against the navigation solution the controller received:\n\n";
  s += "| controller | half |";
  for (const char* d : kDof) {
    s += std::string(" ") + d + " |";
  }
  s += "\n|---|---|---|---|---|---|---|---|\n";
  for (const NamedRun& r : runs) {
    const RunMetrics& m = r.result.metrics;
    const std::array<const std::array<double, 6>*, 4> halves{&m.rms_first, &m.rms_second, &m.rms_nav_first,
                                                             &m.rms_nav_second};
    constexpr std::array<const char*, 4> kHalf{" | 1st |", " | 2nd |", " | 1st, vs navigation |",
                                               " | 2nd, vs navigation |"};
    for (std::size_t h = 0; h < halves.size(); ++h) {
      s += std::string("| ") + controllerName(r.kind) + kHalf[h];
      for (std::size_t k = 0; k < 6; ++k) {
        s += r.result.divergence.diverged() ? std::string(" diverged |")
                                            : " " + fmt("e3", (*halves[h])[k]) + " |";
      }
      s += "\n";
    }
  }
  return s;
}

}  // namespace auv::sim
