// DrawRun.hpp — one campaign draw run end to end: the three controllers (nn, pd, ct) on the drawn scenario,
// and the draw's result as one CSV row (a header line and a data line, DIR/draw_K.csv; docs/campaign.md §4).
// The row holds only what the run determines — the drawn values and the metrics, no wall-clock time, no
// host name — in shortest round-trip decimals, so the same (scenario, K, SEED) writes the same bytes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "sim_host/campaign/CampaignDraw.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"

namespace auv::sim::campaign {

/// The controllers every draw runs, in column order.
inline constexpr std::array<ControllerKind, 3> kCampaignControllers{ControllerKind::kNn, ControllerKind::kPd,
                                                                    ControllerKind::kCt};

struct ControllerOutcome {
  RunMetrics metrics{};
  Divergence divergence{};
  double wall_s = 0.0;  //!< [s] wall-clock time of the run (printed, never written to the row)
};

struct DrawResult {
  Draw draw{};
  std::string scenario_file;  //!< as given on the command line
  std::string scenario_name;
  double duration_s = 0.0;  //!< simulated time of every run [s]
  double transient_s = 0.0;
  std::string thruster_dynamics;  //!< "static", "first_order" or "third_order" (the scenario's)
  std::array<ControllerOutcome, kCampaignControllers.size()> outcome{};
};

/// Runs the draw's scenario (applyDraw) with every controller of kCampaignControllers, writing no file.
/// False (and `error`) when a run could not be set up; a diverged run is a result, not an error.
[[nodiscard]] bool runDraw(const Scenario& scenario, const Draw& draw, DrawResult& out, std::string& error);

/// Column names and values of the draw's row (the same names for every draw of one scenario).
struct CsvRow {
  std::vector<std::string> names;
  std::vector<std::string> values;
};
[[nodiscard]] CsvRow toRow(const DrawResult& result);

/// Shortest round-trip decimal of v ("0.1", "1e-07", "nan").
[[nodiscard]] std::string shortestDecimal(double v);

}  // namespace auv::sim::campaign
