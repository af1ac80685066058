// CampaignSummary.hpp — the figures of a merged campaign (CampaignTable) and DIR/summary.md
// (docs/campaign.md §5): per DOF the median and 95th percentile of the nn/pd RMS ratio and the share of
// draws in which NN beats PD, the share of draws that diverged per controller, the worst draws, and the two
// drawn quantities whose rank correlation with the worst ratio is strongest (the axes of the map plot).
//
// Rules: a draw's ratio for a DOF is nn_rms/pd_rms when neither diverged; NN beats PD in a DOF when its RMS
// is lower and it did not diverge, or when PD diverged and NN did not. The worst ratio of a draw is its
// largest ratio over the DOFs (+∞ when NN diverged and PD did not; undefined when PD diverged). Percentiles
// interpolate linearly between order statistics (Hyndman & Fan 1996 type 7, numpy's default). The rank
// correlation is Spearman's ρ (Pearson's r of the ranks, ties at their mean rank).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "sim_host/campaign/CampaignTable.hpp"

namespace auv::sim::campaign {

struct RankCorrelation {
  std::string variable;  //!< a drawn column of the table
  double rho = 0.0;      //!< Spearman's ρ with the worst ratio [-1, 1]
  std::size_t n = 0U;    //!< draws used
};

struct WorstDraw {
  unsigned long long draw = 0U;
  double worst_ratio = 0.0;  //!< +∞: NN diverged
  std::string dof;           //!< where the worst ratio is ("" when NN diverged)
};

struct CampaignFigures {
  std::size_t draws = 0U;
  std::vector<std::string> scenarios;    //!< distinct scenario column values
  std::vector<double> durations_s;       //!< distinct duration_s values [s]
  std::vector<std::string> dynamics;     //!< distinct thruster_dynamics values
  std::array<std::size_t, 6> ratio_n{};  //!< draws with a ratio, per DOF
  std::array<double, 6> ratio_median{};  //!< nn/pd RMS ratio, per DOF
  std::array<double, 6> ratio_p95{};
  std::array<double, 6> nn_beats_pd{};  //!< share of all draws [0, 1]
  /// The same three figures for the error against the navigation solution (RunMetrics::rms_nav): the
  /// controller's own part, without the navigation error that is common to every controller of a draw.
  std::array<double, 6> ratio_nav_median{};
  std::array<double, 6> ratio_nav_p95{};
  std::array<double, 6> nn_beats_pd_nav{};
  std::array<double, 3> diverged_share{};  //!< nn, pd, ct [0, 1]
  std::array<std::size_t, 3> diverged_count{};
  /// Per controller (nn, pd, ct), the median over its non-diverged draws of the allocation columns
  /// kAllocationColumns (NaN when the rows have no such column).
  std::array<std::array<double, 5>, 3> allocation_median{};
  std::vector<WorstDraw> worst;               //!< up to 5, worst first
  std::vector<RankCorrelation> correlations;  //!< every drawn quantity, strongest |ρ| first
  std::vector<double> worst_ratio;            //!< per row of the table (NaN: undefined)
};

/// The per-controller columns summarised by their median ("<c>_" + name) and their headings.
inline constexpr std::array<const char*, 5> kAllocationColumns{"saturation_fraction", "thrust_limit_fraction",
                                                               "rate_limit_fraction",
                                                               "thrust_rate_rms_n_per_s", "z_norm_max"};

/// The drawn quantities whose correlation with the worst ratio is computed (columns of DrawRun's row).
[[nodiscard]] const std::vector<std::string>& drawnQuantities();

/// Percentile q ∈ [0, 1] of the finite values (type 7); NaN when there are none. O(n log n).
[[nodiscard]] double percentile(std::vector<double> values, double q);
/// Spearman's ρ of the pairs (NaN pairs skipped; +∞ ranks above every finite value); NaN for fewer than 3
/// pairs or a constant column. O(n log n).
[[nodiscard]] double spearman(const std::vector<double>& x, const std::vector<double>& y,
                              std::size_t* n_used);

/// The figures of `table`. O(rows · columns + rows log rows).
[[nodiscard]] CampaignFigures summarize(const CampaignTable& table);

/// DIR/summary.md as text. `plots` lists the plot files written beside it ("" entries skipped).
[[nodiscard]] std::string summaryMarkdown(const CampaignFigures& f, const std::vector<std::string>& plots,
                                          const std::string& plot_note);

}  // namespace auv::sim::campaign
