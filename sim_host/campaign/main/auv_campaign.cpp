// auv_campaign.cpp — Monte-Carlo robustness campaign of the offline closed loop (docs/campaign.md): one
// scenario run many times over random draws of plant-side mismatch, the controllers always on the nominal
// files.
//   auv_campaign run     --scenario S --draw K --seed SEED --out DIR   → DIR/draw_K.csv (one draw, nn/pd/ct)
//   auv_campaign local   --scenario S --draws N --seed SEED --jobs J --out DIR   (draws 0 … N−1, then
//   summary) auv_campaign summary --out DIR   → DIR/campaign.csv, DIR/summary.md, plots
// Exit status: 0 done (a diverged run is a result, not a failure), 1 bad scenario or options (scenario errors
// with file, key and reason), 2 a run or a draw failed, or the draws could not be merged.
#include <spawn.h>
#include <sys/wait.h>
#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "sim_host/campaign/CampaignDraw.hpp"
#include "sim_host/campaign/CampaignSummary.hpp"
#include "sim_host/campaign/CampaignTable.hpp"
#include "sim_host/campaign/DrawRun.hpp"
#include "sim_host/campaign/LocalRunner.hpp"
#include "sim_host/offline/Scenario.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace {

namespace cm = auv::sim::campaign;
namespace fs = std::filesystem;

constexpr double kDegToRad = 0.017453292519943295;  // π/180
constexpr const char* kPython = "/usr/bin/python3";

/// The options `run` and `local` share: the scenario, the seed, the duration override and the spreads.
struct CommonOptions {
  std::string scenario;
  std::uint64_t seed = 1U;
  std::string out = "build/campaign";
  double duration_s = 0.0;
  cm::DrawSpread spread{};
  double yaw_deg = 5.0;
};

void addCommon(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("-s,--scenario", o.scenario, "scenario TOML (config/scenarios/*.toml)")->required();
  cmd.add_option("--seed", o.seed, "campaign seed (draw K's random numbers come from SEED and K)");
  cmd.add_option("-o,--out", o.out, "output folder (created)");
  cmd.add_option("--duration-s", o.duration_s, "override the scenario's duration [s]")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--mass-spread", o.spread.mass,
                 "mass, Ix, Iy, Iz, added mass, damping: factor in [1-s, 1+s] (default 0.25)")
      ->check(CLI::Range(0.0, 0.75));
  cmd.add_option("--cg-offset-m", o.spread.cg_xy_m, "x_G, y_G offset in [-c, c] [m] (default 0.03)")
      ->check(CLI::Range(0.0, 0.5));
  cmd.add_option("--zg-spread", o.spread.zg, "vertical CG-CB distance: factor in [1-z, 1+z] (default 0.3)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--tau-factor-lo", o.spread.tau_lo, "thruster time constant: scenario's x [lo, hi] (0.5)")
      ->check(CLI::Range(0.0, 10.0));
  cmd.add_option("--tau-factor-hi", o.spread.tau_hi, "... hi (default 1.5)")->check(CLI::Range(0.0, 10.0));
  cmd.add_option("--gain-spread", o.spread.thrust_gain, "per-thruster thrust gain in [1-g, 1+g] (0.1)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--fault-probability", o.spread.fault_probability, "chance one thruster fails (0.5)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--current-max-m-s", o.spread.current_max_m_s, "current speed in [0, max] [m/s] (0.3)")
      ->check(CLI::Range(0.0, 5.0));
  cmd.add_option("--pose-offset-m", o.spread.pose_m, "start x, y, z offset in [-p, p] [m] (0.5)")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--yaw-offset-deg", o.yaw_deg, "start yaw offset in [-y, y] [deg] (5)")
      ->check(CLI::Range(0.0, 180.0));
}

/// The same options as arguments of a `run` (for `local`'s processes), in shortest round-trip decimals.
std::vector<std::string> runArguments(const CommonOptions& o) {
  const auto num = [](double v) { return cm::shortestDecimal(v); };
  std::vector<std::string> a{"--scenario", o.scenario, "--seed", std::to_string(o.seed), "--out", o.out};
  if (o.duration_s > 0.0) {
    a.insert(a.end(), {"--duration-s", num(o.duration_s)});
  }
  a.insert(a.end(), {"--mass-spread",       num(o.spread.mass),
                     "--cg-offset-m",       num(o.spread.cg_xy_m),
                     "--zg-spread",         num(o.spread.zg),
                     "--tau-factor-lo",     num(o.spread.tau_lo),
                     "--tau-factor-hi",     num(o.spread.tau_hi),
                     "--gain-spread",       num(o.spread.thrust_gain),
                     "--fault-probability", num(o.spread.fault_probability),
                     "--current-max-m-s",   num(o.spread.current_max_m_s),
                     "--pose-offset-m",     num(o.spread.pose_m),
                     "--yaw-offset-deg",    num(o.yaw_deg)});
  return a;
}

/// The scenario with the duration override applied; nullopt (errors printed) when it does not load.
std::optional<auv::sim::Scenario> loadForCampaign(const CommonOptions& o) {
  auv::config::Loaded<auv::sim::Scenario> loaded = auv::sim::loadScenario(o.scenario);
  if (!loaded.ok()) {
    for (const auv::config::ConfigError& e : loaded.errors) {
      std::cerr << "error: " << e.message() << "\n";
    }
    std::cerr << "auv_campaign: scenario rejected, nothing was run\n";
    return std::nullopt;
  }
  auv::sim::Scenario sc = std::move(*loaded.value);
  if (o.duration_s > 0.0) {
    sc.duration_s = o.duration_s;
    if (sc.transient_s >= o.duration_s) {
      sc.transient_s = 0.0;  // as auv_offline --duration-s
    }
    if (sc.esc_fault_thruster >= 0 && sc.esc_fault_at_s >= o.duration_s) {
      sc.esc_fault_thruster = -1;  // the scenario's own failure would come after the end
    }
  }
  return sc;
}

int runOne(CommonOptions o, std::uint64_t draw) {
  o.spread.yaw_rad = o.yaw_deg * kDegToRad;
  if (o.spread.tau_lo > o.spread.tau_hi) {
    std::cerr << "auv_campaign: --tau-factor-lo must not exceed --tau-factor-hi\n";
    return 1;
  }
  const std::optional<auv::sim::Scenario> sc = loadForCampaign(o);
  if (!sc) {
    return 1;
  }
  const cm::Draw d = cm::makeDraw(*sc, o.spread, o.seed, draw);
  cm::DrawResult result;
  result.scenario_file = o.scenario;
  std::string error;
  if (!cm::runDraw(*sc, d, result, error)) {
    std::cerr << "auv_campaign: draw " << draw << ": " << error << "\n";
    return 2;
  }
  const cm::CsvRow row = cm::toRow(result);
  fs::create_directories(o.out);
  const fs::path path = fs::path(o.out) / cm::drawFileName(draw);
  const fs::path tmp = fs::path(o.out) / (cm::drawFileName(draw) + ".part");
  {
    cm::CampaignTable one;
    one.names = row.names;
    one.rows.push_back(row.values);
    if (!cm::writeCsv(tmp.string(), one)) {
      std::cerr << "auv_campaign: cannot write " << tmp.string() << "\n";
      return 2;
    }
  }
  fs::rename(tmp, path);  // a half-written file is never merged
  std::cout << "draw " << draw << ":";
  for (std::size_t c = 0; c < cm::kCampaignControllers.size(); ++c) {
    const cm::ControllerOutcome& out = result.outcome[c];
    std::cout << " " << auv::sim::controllerName(cm::kCampaignControllers[c]) << " " << out.wall_s << " s"
              << (out.divergence.diverged()
                      ? " (DIVERGED at " + cm::shortestDecimal(out.divergence.t_s) + " s)"
                      : "");
  }
  std::cout << " → " << path.string() << "\n";
  return 0;
}

/// Runs the plot script; "" on success, else why not.
std::string runPlots(const std::string& script, const fs::path& dir, const cm::CampaignFigures& f) {
  // Debian's interpreter, where python3-matplotlib is (`make deps`), not whichever python3 comes first.
  std::vector<std::string> args{kPython, script, (dir / "campaign.csv").string(), dir.string()};
  if (f.correlations.size() >= 2U) {
    args.insert(args.end(), {"--map-x", f.correlations[0].variable, "--map-y", f.correlations[1].variable});
  }
  std::vector<char*> argv;
  argv.reserve(args.size() + 1U);
  for (std::string& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), environ) != 0) {
    return std::string(kPython) + " could not be started";
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return script + " failed (python3-matplotlib installed? `make deps`)";
  }
  return "";
}

int summary(const std::string& out, bool plots, const std::string& script) {
  cm::CampaignTable table;
  std::string error;
  if (!cm::readDraws(out, table, error)) {
    std::cerr << "auv_campaign: " << error << "\n";
    return 2;
  }
  const fs::path dir(out);
  if (!cm::writeCsv((dir / "campaign.csv").string(), table)) {
    std::cerr << "auv_campaign: cannot write " << (dir / "campaign.csv").string() << "\n";
    return 2;
  }
  const cm::CampaignFigures f = cm::summarize(table);
  std::vector<std::string> written;
  std::string note;
  if (plots) {
    note = runPlots(script, dir, f);
    if (note.empty()) {
      written = {"ratio_per_dof.png (nn/pd RMS ratio distribution per DOF)",
                 "ratio_map.png (worst ratio and divergence over the two quantities above)"};
    } else {
      std::cerr << "auv_campaign: plots not written: " << note << "\n";
      note = "Plots not written: " + note + ".";
    }
  } else {
    note = "Plots not requested (--no-plots).";
  }
  const std::string md = cm::summaryMarkdown(f, written, note);
  std::ofstream(dir / "summary.md", std::ios::binary | std::ios::trunc) << md;
  std::cout << md;
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"auv_campaign: Monte-Carlo robustness campaign of the offline closed loop (docs/campaign.md)"};
  app.require_subcommand(1);

  CommonOptions run_opts;
  std::uint64_t draw = 0U;
  CLI::App* run_cmd =
      app.add_subcommand("run", "one draw: nn, pd and ct on the drawn plant → DIR/draw_K.csv");
  addCommon(*run_cmd, run_opts);
  run_cmd->add_option("-k,--draw", draw, "draw index K")->required();

  CommonOptions local_opts;
  std::uint64_t draws = 0U;
  const unsigned cores = std::thread::hardware_concurrency();
  int jobs = cores > 0U ? static_cast<int>(cores) : 1;
  bool local_no_plots = false;
  CLI::App* local_cmd =
      app.add_subcommand("local", "draws 0 … N-1 on J processes of this machine, then summary");
  addCommon(*local_cmd, local_opts);
  local_cmd->add_option("-n,--draws", draws, "number of draws N")->required()->check(CLI::PositiveNumber);
  local_cmd->add_option("-j,--jobs", jobs, "processes at a time (default: all cores)")
      ->check(CLI::Range(1, 1024));
  local_cmd->add_flag("--no-plots", local_no_plots, "skip the matplotlib plots");

  std::string summary_out = "build/campaign";
  bool no_plots = false;
  std::string script = AUV_CAMPAIGN_PLOT_SCRIPT;
  CLI::App* summary_cmd =
      app.add_subcommand("summary", "merge DIR/draw_*.csv → campaign.csv, summary.md, plots");
  summary_cmd->add_option("-o,--out", summary_out, "the campaign's output folder");
  summary_cmd->add_flag("--no-plots", no_plots, "skip the matplotlib plots");
  for (CLI::App* c : {local_cmd, summary_cmd}) {
    c->add_option("--plot-script", script, "campaign_plots.py to run");
  }
  CLI11_PARSE(app, argc, argv);

  if (run_cmd->parsed()) {
    return runOne(run_opts, draw);
  }
  if (local_cmd->parsed()) {
    if (!loadForCampaign(local_opts)) {
      return 1;  // refuse before starting N processes that would all refuse
    }
    cm::LocalPlan plan;
    plan.program = cm::selfExecutable();
    plan.run_args = runArguments(local_opts);
    plan.draws = draws;
    plan.jobs = jobs;
    if (plan.program.empty()) {
      std::cerr << "auv_campaign: cannot find its own executable (/proc/self/exe)\n";
      return 2;
    }
    // The folder is this campaign's: draws of an earlier, larger one would be merged into its summary.
    std::size_t stale = 0U;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(local_opts.out, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("draw_", 0) == 0 && (name.ends_with(".csv") || name.ends_with(".csv.part"))) {
        fs::remove(e.path());
        ++stale;
      }
    }
    if (stale > 0U) {
      std::cerr << "local: removed " << stale << " draw files of an earlier campaign in " << local_opts.out
                << "\n";
    }
    std::cerr << "local: " << draws << " draws on " << jobs << " processes → " << local_opts.out << "\n";
    const cm::LocalOutcome o = cm::runLocal(plan, std::cerr);
    const int s = summary(local_opts.out, !local_no_plots, script);
    return o.failed > 0U ? 2 : s;
  }
  return summary(summary_out, !no_plots, script);
}

}  // namespace

// A failure outside the commands' own reporting (an unwritable folder, no memory) is a failure too.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "auv_campaign: " << e.what() << "\n";
    return 2;
  }
}
