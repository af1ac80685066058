// CampaignSummary.cpp — see CampaignSummary.hpp.
#include "sim_host/campaign/CampaignSummary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "sim_host/campaign/DrawRun.hpp"

namespace auv::sim::campaign {

namespace {

constexpr std::array<const char*, 6> kDof{"x", "y", "z", "roll", "pitch", "yaw"};
constexpr std::array<const char*, 3> kControllers{"nn", "pd", "ct"};
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kWorstShown = 5U;

/// Ranks 1 … n, ties at their mean rank.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(), [&v](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i;
    while (j + 1U < order.size() && v[order[j + 1U]] == v[order[i]]) {
      ++j;
    }
    const double mean_rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (std::size_t k = i; k <= j; ++k) {
      r[order[k]] = mean_rank;
    }
    i = j + 1U;
  }
  return r;
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) {
    return "–";
  }
  if (std::isinf(v)) {
    return v > 0 ? "∞ (diverged)" : "−∞";
  }
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string percent(double share) {
  return std::isnan(share) ? "–" : fixed(100.0 * share, 1) + " %";
}

template <class T>
void addDistinct(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) {
    v.push_back(x);
  }
}

}  // namespace

const std::vector<std::string>& drawnQuantities() {
  static const std::vector<std::string> kNames{"mass_scale",
                                               "ix_scale",
                                               "iy_scale",
                                               "iz_scale",
                                               "added_mass_scale",
                                               "damping_scale",
                                               "xg_offset_m",
                                               "yg_offset_m",
                                               "zg_scale",
                                               "thruster_tau_s",
                                               "thrust_gain_min",
                                               "fault",
                                               "current_speed_m_s",
                                               "current_direction_rad",
                                               "dx_m",
                                               "dy_m",
                                               "dz_m",
                                               "dyaw_rad"};
  return kNames;
}

double percentile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) {
    return kNan;
  }
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1U);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1U, values.size() - 1U);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double spearman(const std::vector<double>& x, const std::vector<double>& y, std::size_t* n_used) {
  std::vector<double> a;
  std::vector<double> b;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isnan(x[i]) && !std::isnan(y[i])) {
      a.push_back(x[i]);
      b.push_back(y[i]);
    }
  }
  if (n_used != nullptr) {
    *n_used = a.size();
  }
  if (a.size() < 3U) {
    return kNan;
  }
  const std::vector<double> ra = ranks(a);
  const std::vector<double> rb = ranks(b);
  const double n = static_cast<double>(a.size());
  const double mean = (n + 1.0) / 2.0;
  double sab = 0.0;
  double saa = 0.0;
  double sbb = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  if (saa <= 0.0 || sbb <= 0.0) {
    return kNan;
  }
  return sab / std::sqrt(saa * sbb);
}

CampaignFigures summarize(const CampaignTable& table) {
  CampaignFigures f;
  f.draws = table.rows.size();
  if (f.draws == 0U) {
    return f;
  }
  if (const std::optional<std::size_t> c = table.column("scenario")) {
    for (const std::vector<std::string>& row : table.rows) {
      addDistinct(f.scenarios, row[*c]);
    }
  }
  if (const std::optional<std::size_t> c = table.column("thruster_dynamics")) {
    for (const std::vector<std::string>& row : table.rows) {
      addDistinct(f.dynamics, row[*c]);
    }
  }
  for (const double d : table.numbers("duration_s")) {
    addDistinct(f.durations_s, d);
  }
  const std::vector<double> draw = table.numbers("draw");
  std::array<std::vector<double>, 3> diverged;
  for (std::size_t c = 0; c < kControllers.size(); ++c) {
    diverged[c] = table.numbers(std::string(kControllers[c]) + "_diverged");
    for (const double d : diverged[c]) {
      f.diverged_count[c] += d == 1.0 ? 1U : 0U;
    }
    f.diverged_share[c] = static_cast<double>(f.diverged_count[c]) / static_cast<double>(f.draws);
  }
  for (std::size_t c = 0; c < kControllers.size(); ++c) {
    for (std::size_t a = 0; a < kAllocationColumns.size(); ++a) {
      std::vector<double> v = table.numbers(std::string(kControllers[c]) + "_" + kAllocationColumns[a]);
      for (std::size_t i = 0; i < v.size(); ++i) {
        v[i] = diverged[c][i] == 1.0 ? kNan : v[i];
      }
      f.allocation_median[c][a] = percentile(v, 0.5);
    }
  }
  f.worst_ratio.assign(f.draws, -kInf);
  std::vector<std::string> worst_dof(f.draws);
  for (std::size_t k = 0; k < kDof.size(); ++k) {
    const std::vector<double> nn = table.numbers(std::string("nn_rms_") + kDof[k]);
    const std::vector<double> pd = table.numbers(std::string("pd_rms_") + kDof[k]);
    std::vector<double> ratio;
    std::size_t beats = 0;
    for (std::size_t i = 0; i < f.draws; ++i) {
      const bool nn_div = diverged[0][i] == 1.0;
      const bool pd_div = diverged[1][i] == 1.0;
      if (!nn_div && !pd_div && pd[i] > 0.0) {
        const double r = nn[i] / pd[i];
        ratio.push_back(r);
        if (r > f.worst_ratio[i]) {
          f.worst_ratio[i] = r;
          worst_dof[i] = kDof[k];
        }
      }
      beats += (!nn_div && (pd_div || nn[i] < pd[i])) ? 1U : 0U;
    }
    f.ratio_n[k] = ratio.size();
    f.ratio_median[k] = percentile(ratio, 0.5);
    f.ratio_p95[k] = percentile(ratio, 0.95);
    f.nn_beats_pd[k] = static_cast<double>(beats) / static_cast<double>(f.draws);
    // Against the navigation solution (tables written before these columns existed have none: NaN).
    const std::vector<double> nn_nav = table.numbers(std::string("nn_rms_nav_") + kDof[k]);
    const std::vector<double> pd_nav = table.numbers(std::string("pd_rms_nav_") + kDof[k]);
    std::vector<double> ratio_nav;
    std::size_t beats_nav = 0;
    for (std::size_t i = 0; i < std::min(nn_nav.size(), pd_nav.size()); ++i) {
      const bool nn_div = diverged[0][i] == 1.0;
      const bool pd_div = diverged[1][i] == 1.0;
      if (!nn_div && !pd_div && pd_nav[i] > 0.0) {
        ratio_nav.push_back(nn_nav[i] / pd_nav[i]);
      }
      beats_nav += (!nn_div && (pd_div || nn_nav[i] < pd_nav[i])) ? 1U : 0U;
    }
    f.ratio_nav_median[k] = percentile(ratio_nav, 0.5);
    f.ratio_nav_p95[k] = percentile(ratio_nav, 0.95);
    f.nn_beats_pd_nav[k] =
        nn_nav.empty() ? kNan : static_cast<double>(beats_nav) / static_cast<double>(f.draws);
  }
  for (std::size_t i = 0; i < f.draws; ++i) {
    const bool nn_div = diverged[0][i] == 1.0;
    const bool pd_div = diverged[1][i] == 1.0;
    if (pd_div) {
      f.worst_ratio[i] = kNan;
      worst_dof[i].clear();
    } else if (nn_div) {
      f.worst_ratio[i] = kInf;
      worst_dof[i].clear();
    } else if (f.worst_ratio[i] == -kInf) {
      f.worst_ratio[i] = kNan;
    }
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < f.draws; ++i) {
    if (!std::isnan(f.worst_ratio[i])) {
      order.push_back(i);
    }
  }
  std::stable_sort(order.begin(), order.end(),
                   [&f](std::size_t a, std::size_t b) { return f.worst_ratio[a] > f.worst_ratio[b]; });
  for (std::size_t j = 0; j < std::min(order.size(), kWorstShown); ++j) {
    const std::size_t i = order[j];
    f.worst.push_back(WorstDraw{static_cast<unsigned long long>(draw[i]), f.worst_ratio[i], worst_dof[i]});
  }
  for (const std::string& q : drawnQuantities()) {
    const std::vector<double> x = table.numbers(q);
    if (x.empty()) {
      continue;
    }
    RankCorrelation rc;
    rc.variable = q;
    rc.rho = spearman(x, f.worst_ratio, &rc.n);
    if (!std::isnan(rc.rho)) {
      f.correlations.push_back(rc);
    }
  }
  std::stable_sort(
      f.correlations.begin(), f.correlations.end(),
      [](const RankCorrelation& a, const RankCorrelation& b) { return std::abs(a.rho) > std::abs(b.rho); });
  return f;
}

std::string summaryMarkdown(const CampaignFigures& f, const std::vector<std::string>& plots,
                            const std::string& plot_note) {
  std::ostringstream md;
  md << "# Monte-Carlo campaign summary\n\n";
  md << "Draws: " << f.draws << ". Scenario:";
  for (const std::string& s : f.scenarios) {
    md << " `" << s << "`";
  }
  md << ". Duration used:";
  for (const double d : f.durations_s) {
    md << " " << shortestDecimal(d) << " s";
  }
  md << " per run (nn, pd and ct each).";
  if (!f.dynamics.empty()) {
    md << " Thruster dynamics:";
    for (const std::string& d : f.dynamics) {
      md << " " << d;
    }
    md << (f.dynamics.size() == 1U && f.dynamics[0] == "static"
               ? " (the drawn thruster time constant has no effect)."
               : ".");
  }
  md << " Rules and definitions: docs/campaign.md §5.\n\n";

  md << "## nn/pd RMS ratio per DOF (after the transient; < 1: NN better)\n\n";
  md << "| DOF | draws with a ratio | median | p95 | NN beats PD |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < kDof.size(); ++k) {
    md << "| " << kDof[k] << " | " << f.ratio_n[k] << " | " << fixed(f.ratio_median[k], 3) << " | "
       << fixed(f.ratio_p95[k], 3) << " | " << percent(f.nn_beats_pd[k]) << " |\n";
  }
  md << "\n## The same against the navigation solution (the controller's part; docs/nn-controller.md §12.4)"
        "\n\n";
  md << "| DOF | median | p95 | NN beats PD |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < kDof.size(); ++k) {
    md << "| " << kDof[k] << " | " << fixed(f.ratio_nav_median[k], 3) << " | " << fixed(f.ratio_nav_p95[k], 3)
       << " | " << percent(f.nn_beats_pd_nav[k]) << " |\n";
  }
  md << "\n## Divergence (the plant left its envelope; docs/simulator.md §7)\n\n";
  md << "| controller | diverged | share |\n|---|---|---|\n";
  for (std::size_t c = 0; c < kControllers.size(); ++c) {
    md << "| " << kControllers[c] << " | " << f.diverged_count[c] << " | " << percent(f.diverged_share[c])
       << " |\n";
  }
  md << "\n## Allocation limits and weights (median over each controller's non-diverged draws)\n\n";
  md << "| controller | any allocation limit | at a thrust limit | at a rate limit | thrust rate RMS [N/s] | "
        "max ‖Ẑ‖_F |\n|---|---|---|---|---|---|\n";
  for (std::size_t c = 0; c < kControllers.size(); ++c) {
    const std::array<double, 5>& a = f.allocation_median[c];
    md << "| " << kControllers[c] << " | " << percent(a[0]) << " | " << percent(a[1]) << " | "
       << percent(a[2]) << " | " << fixed(a[3], 0) << " | " << fixed(a[4], 3) << " |\n";
  }
  md << "\n## Worst draws (largest nn/pd ratio over the DOFs)\n\n";
  if (f.worst.empty()) {
    md << "None (every draw's PD run diverged).\n";
  } else {
    md << "| draw | worst ratio | DOF |\n|---|---|---|\n";
    for (const WorstDraw& w : f.worst) {
      md << "| " << w.draw << " | " << fixed(w.worst_ratio, 3) << " | " << (w.dof.empty() ? "–" : w.dof)
         << " |\n";
    }
    md << "\nReproduce one alone: `auv_campaign run --scenario <file> --draw K --seed SEED "
          "[--duration-s D] --out DIR` (the draw's row in campaign.csv holds every drawn value).\n";
  }
  md << "\n## What matters most: Spearman's ρ of each drawn quantity with the worst ratio\n\n";
  if (f.correlations.empty()) {
    md << "Not enough draws with a ratio.\n";
  } else {
    md << "| quantity | ρ | draws |\n|---|---|---|\n";
    for (const RankCorrelation& rc : f.correlations) {
      md << "| " << rc.variable << " | " << fixed(rc.rho, 3) << " | " << rc.n << " |\n";
    }
    md << "\nThe map plot's axes are the first two rows";
    if (f.correlations.size() >= 2U) {
      md << ": `" << f.correlations[0].variable << "` and `" << f.correlations[1].variable << "`";
    }
    md << ".\n";
  }
  md << "\n## Plots\n\n";
  bool any = false;
  for (const std::string& p : plots) {
    if (!p.empty()) {
      md << "- " << p << "\n";
      any = true;
    }
  }
  if (!any) {
    md << "None written.";
  }
  if (!plot_note.empty()) {
    md << (any ? "\n" : " ") << plot_note << "\n";
  } else if (!any) {
    md << "\n";
  }
  return md.str();
}

}  // namespace auv::sim::campaign
