// MetricsTable.hpp — the side-by-side Markdown table of a scenario's runs (nn, pd, ct): the paper
// comparison in one place, committed as documentation for the default run.
#pragma once

#include <string>
#include <vector>

#include "sim_host/offline/OfflineRun.hpp"

namespace auv::sim {

struct NamedRun {
  ControllerKind kind{ControllerKind::kNn};
  OfflineRunResult result;
};

[[nodiscard]] std::string metricsMarkdown(const Scenario& scenario, const std::vector<NamedRun>& runs);

}  // namespace auv::sim
