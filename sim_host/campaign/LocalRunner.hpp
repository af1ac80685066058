// LocalRunner.hpp — `auv_campaign local`: draws 0 … N−1 on this machine, J at a time, each as its own
// process running `auv_campaign run` (the same command a cluster job runs, docs/campaign.md §6). Processes
// rather than threads: a draw shares nothing with another, a crash or a diverged plant stays in its
// process, and no part of the closed loop has to be proven thread-safe.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace auv::sim::campaign {

struct LocalPlan {
  std::string program;                //!< the auv_campaign executable to start
  std::vector<std::string> run_args;  //!< arguments after "run" shared by every draw (no --draw)
  std::uint64_t draws = 0U;           //!< draws 0 … draws−1
  int jobs = 1;                       //!< processes at a time (≥ 1)
};

struct LocalOutcome {
  std::uint64_t started = 0U;
  std::uint64_t failed = 0U;  //!< draws whose process did not exit 0
  std::vector<std::uint64_t> failed_draws;
};

/// Starts `program run <run_args> --draw K` for every K, at most `jobs` at once, and waits for all. Each
/// process's own output goes to this process's stdout/stderr. Progress lines go to `log`. O(draws).
[[nodiscard]] LocalOutcome runLocal(const LocalPlan& plan, std::ostream& log);

/// The path of the running executable (/proc/self/exe), "" when unknown.
[[nodiscard]] std::string selfExecutable();

}  // namespace auv::sim::campaign
