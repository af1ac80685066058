// auv_offline.cpp — the offline closed loop (docs/simulator.md §5): runs a scenario's controllers (nn, pd,
// ct) on the plant, faster than real time, through the CAN codec and the firmware's controller node in
// lock-step; writes <out>/<controller>.csv (every signal), for nn and pd also <out>/<controller>_fw.csv (the
// firmware's telemetry, byte-comparable with auv_fw --telemetry) and <out>/<controller>_plant.csv
// (byte-comparable with auv_sim --plant-csv), and <out>/metrics.md, and prints the metrics table. Exit 0 on
// success, 1 on a bad scenario (every error printed with file, key and reason), 2 on a run failure, 3 when a
// run diverged (its plant left the scenario's envelope: PlantEnvelope.hpp; the other runs and the table,
// which says "diverged" for it, are still written). --window-s adds <out>/<controller>_windows.csv (the
// soak's hour-by-hour table, tests/soak/check_soak.py).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "sim_host/offline/MetricsTable.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"

namespace {

/// One row per window (RunRecorder::setWindow), plus the run's reject counters on every row.
bool writeWindows(const std::string& path, const auv::sim::OfflineRunResult& r) {
  std::ofstream f(path);
  constexpr std::array<const char*, 6> kDof{"x", "y", "z", "phi", "theta", "psi"};
  f << "window,t_start_s,t_end_s,samples";
  for (const char* d : kDof) {
    f << ",rms_" << d;
  }
  for (const char* d : kDof) {
    f << ",rms_nav_" << d;
  }
  f << ",z_norm_max,max_abs_tau,thrust_limit_fraction,rate_limit_fraction,nonfinite,rss_kib,nav_rejects,"
       "cmd_rejects,fault_ticks\n";
  f.precision(17);
  for (std::size_t i = 0; i < r.metrics.windows.size(); ++i) {
    const auv::sim::WindowMetrics& w = r.metrics.windows[i];
    f << i << "," << w.t_start_s << "," << w.t_end_s << "," << w.samples;
    for (const double v : w.rms) {
      f << "," << v;
    }
    for (const double v : w.rms_nav) {
      f << "," << v;
    }
    f << "," << w.z_norm_max << "," << w.max_abs_tau << "," << w.thrust_limit_fraction << ","
      << w.rate_limit_fraction << "," << w.nonfinite << "," << w.rss_kib << "," << r.nav_rejects << ","
      << r.cmd_rejects << "," << r.metrics.fault_ticks << "\n";
  }
  return static_cast<bool>(f);
}

int run(int argc, char** argv) {
  CLI::App app{"auv_offline: closed-loop simulation of the NN controller, core and plant in one process"};
  std::string scenario_path;
  std::string out_dir = "out";
  std::vector<std::string> only;
  double duration_s = 0.0;
  bool no_csv = false;
  app.add_option("-s,--scenario", scenario_path, "scenario TOML (config/scenarios/*.toml)")->required();
  app.add_option("-o,--out", out_dir, "output folder (created)");
  app.add_option("-c,--controller", only, "run only these controllers (nn, pd, ct)")
      ->check(CLI::IsMember({"nn", "pd", "ct"}));
  app.add_option("--duration-s", duration_s, "override the scenario's duration [s]")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-csv", no_csv, "write no CSV (benchmarking)");
  double window_s = 0.0;
  app.add_option("--window-s", window_s,
                 "also write <out>/<controller>_windows.csv: metrics per window of this length after the "
                 "transient, with the process's resident memory at each window's end (soak) [s]")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  auv::config::Loaded<auv::sim::Scenario> loaded = auv::sim::loadScenario(scenario_path);
  if (!loaded.ok()) {
    for (const auv::config::ConfigError& e : loaded.errors) {
      std::cerr << "error: " << e.message() << "\n";
    }
    std::cerr << "auv_offline: scenario rejected, nothing was run\n";
    return 1;
  }
  auv::sim::Scenario sc = std::move(*loaded.value);
  if (duration_s > 0.0) {
    sc.duration_s = duration_s;
    if (sc.transient_s >= duration_s) {
      sc.transient_s = 0.0;
    }
  }
  std::vector<auv::sim::ControllerKind> kinds;
  for (auv::sim::ControllerKind k : sc.controllers) {
    if (only.empty() || std::find(only.begin(), only.end(), auv::sim::controllerName(k)) != only.end()) {
      kinds.push_back(k);
    }
  }
  std::filesystem::create_directories(out_dir);

  std::vector<auv::sim::NamedRun> runs;
  bool any_diverged = false;
  for (auv::sim::ControllerKind k : kinds) {
    const std::string base = out_dir + "/" + auv::sim::controllerName(k);
    auv::sim::OfflineOutputs outputs;
    if (!no_csv) {
      outputs.combined_csv = base + ".csv";
      if (k !=
          auv::sim::ControllerKind::kCt) {  // the firmware runs nn or pd; ct exists only in the simulator
        outputs.fw_csv = base + "_fw.csv";
        outputs.plant_csv = base + "_plant.csv";
      }
    }
    outputs.window_s = window_s;
    const std::string& csv = outputs.combined_csv;
    auv::sim::OfflineRunResult r = auv::sim::runOffline(sc, k, outputs);
    if (!r.ok) {
      std::cerr << "auv_offline: " << auv::sim::controllerName(k) << ": " << r.error << "\n";
      return 2;
    }
    std::cerr << auv::sim::controllerName(k) << ": " << r.ticks << " ticks in " << r.wall_s << " s ("
              << r.realtime_factor << "x real time), rejected frames nav " << r.nav_rejects << " cmd "
              << r.cmd_rejects << ", law steps from tick "
              << (r.first_step_tick == auv::sim::OfflineRunResult::kNever ? std::string("never")
                                                                          : std::to_string(r.first_step_tick))
              << (csv.empty() ? "" : ", " + csv) << "\n";
    bool diverged = false;
    if (r.divergence.diverged()) {
      const auv::sim::Divergence& d = r.divergence;
      std::cerr << "auv_offline: " << auv::sim::controllerName(k) << ": DIVERGED at t = " << d.t_s << " s ("
                << auv::sim::violationName(d.what) << "), eta = [" << d.eta.transpose() << "], nu = ["
                << d.nu.transpose() << "]; run stopped\n";
      diverged = true;
    }
    if (!r.metrics.windows.empty() && !writeWindows(base + "_windows.csv", r)) {
      std::cerr << "auv_offline: cannot write " << base << "_windows.csv\n";
      return 2;
    }
    any_diverged = any_diverged || diverged;
    runs.push_back({k, r});
  }
  const std::string md = auv::sim::metricsMarkdown(sc, runs);
  std::ofstream(out_dir + "/metrics.md") << md;
  std::cout << md;
  return any_diverged ? 3 : 0;
}

}  // namespace

// A failure outside the runs' own reporting (an unwritable output folder, no memory) is a run failure too.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "auv_offline: " << e.what() << "\n";
    return 2;
  }
}
