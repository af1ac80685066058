// auv_tune.cpp — gain design for the NN trajectory controller: from a vehicle's inertia, its thruster file,
// the slowest credible thruster lag and the navigation noise, proposes Kv, Λ, S, F, G, κ, Kz, Z_B and the
// input scaling by the rule of docs/nn-controller.md §11.5 (sim_host/tune/GainDesign.hpp) and prints a
// complete controller TOML with the reasoning next to each key (usage and examples: docs/gain-design.md).
//
//   auv_tune --vehicle npsauv|bluerov2_heavy --thrusters FILE --lag-s T [--scenario FILE]
//            [--eta-sigma 6×σ --nu-sigma 6×σ] [--eta-drift-sigma 6×σ --nu-drift-sigma 6×σ]
//            [--filter-cutoff-rad-s W] [--min-phase-margin-deg 45] [--kappa K] [--hidden-units N] [--dt-s DT]
//            [-o OUT.toml]
//   auv_tune check --controller FILE --vehicle … --thrusters FILE --lag-s T [--scenario FILE] [noise options]
//            [--min-phase-margin-deg 45] [--dt-s DT]
// The second form checks an existing controller file against the same rules
// (sim_host/tune/ControllerCheck.hpp) and prints one PASS/FAIL line per rule with its number.
//
// Exit codes: 0 a design was printed (or written to -o) / every check passed; 2 bad input (command line,
// controller, thruster or scenario file: the message names file, key and reason); 3 no safe design (the
// message names the rule that failed) / a check failed; 1 unexpected internal failure (e.g. -o not writable).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstddef>
#include <exception>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "config/ConfigError.hpp"
#include "config/ControllerConfig.hpp"
#include "config/ThrusterConfig.hpp"
#include "core/nn/NnParams.hpp"
#include "sim_host/plant/BlueRov2Heavy.hpp"
#include "sim_host/plant/NpsAuvWrench.hpp"
#include "sim_host/tune/CheckReport.hpp"
#include "sim_host/tune/ControllerCheck.hpp"
#include "sim_host/tune/ControllerToml.hpp"
#include "sim_host/tune/GainDesign.hpp"
#include "sim_host/tune/ScenarioNoise.hpp"
#include "sim_host/tune/TidyNumber.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNoSafeDesign = 3;

/// diag(M) of the simulator's plant for the vehicle (rigid body + added mass): NpsAuvWrench / BlueRov2Heavy
/// (docs/nps-auv-model.md §4, docs/bluerov2-heavy.md §2.2).
std::optional<auv::core::Vector6> vehicleInertia(const std::string& vehicle) {
  if (vehicle == "npsauv") {
    const auv::sim::NpsAuvWrench plant{};
    return auv::core::Vector6(plant.massMatrix().diagonal());
  }
  if (vehicle == "bluerov2_heavy") {
    const auv::sim::BlueRov2Heavy plant{};
    return auv::core::Vector6(plant.massMatrix().diagonal());
  }
  return std::nullopt;
}

/// A 6-vector option, or an error naming the option.
bool takeSix(const std::vector<double>& values, const std::string& option, auv::core::Vector6& out,
             std::string& error) {
  if (values.empty()) {
    return true;
  }
  if (values.size() != 6U) {
    error = option + ": expected 6 values (x y z φ θ ψ), got " + std::to_string(values.size());
    return false;
  }
  for (int i = 0; i < 6; ++i) {
    const double v = values[static_cast<std::size_t>(i)];
    if (!(v >= 0.0) || !std::isfinite(v)) {
      error = option + ": every value must be finite and ≥ 0";
      return false;
    }
    out(i) = v;
  }
  return true;
}

std::string tidy(double value) {
  return auv::tune::tidyText(auv::tune::roundSignificant(value, 3), 3);
}

/// The navigation noise options both modes share: a scenario's [noise] and command-line overrides.
struct NoiseOptions {
  std::string scenario_path;
  std::vector<double> eta_sigma;
  std::vector<double> nu_sigma;
  std::vector<double> eta_drift_sigma;
  std::vector<double> nu_drift_sigma;

  void addTo(CLI::App& app) {
    app.add_option("--scenario", scenario_path,
                   "scenario file whose [noise] table gives the navigation noise");
    app.add_option("--eta-sigma", eta_sigma, "white η noise per sample, 6 values [m m m rad rad rad]")
        ->expected(6);
    app.add_option("--nu-sigma", nu_sigma, "white ν noise per sample, 6 values [m/s ×3, rad/s ×3]")
        ->expected(6);
    app.add_option("--eta-drift-sigma", eta_drift_sigma, "stationary η drift σ, 6 values [m ×3, rad ×3]")
        ->expected(6);
    app.add_option("--nu-drift-sigma", nu_drift_sigma, "stationary ν drift σ, 6 values [m/s ×3, rad/s ×3]")
        ->expected(6);
  }

  /// Fills `noise` and says where it came from in `source`; false (message on stderr) on bad input.
  bool read(auv::tune::NavigationNoise& noise, std::string& source) const {
    source = "none (no --scenario, no --eta-sigma/--nu-sigma: σ = 0)";
    if (!scenario_path.empty()) {
      std::vector<auv::config::ConfigError> errors;
      auv::tune::readScenarioNoise(scenario_path, noise, errors);
      if (!errors.empty()) {
        std::cerr << "auv_tune: scenario file rejected:\n" << auv::config::formatErrors(errors);
        return false;
      }
      source = "[noise] of " + scenario_path;
    }
    std::string error;
    if (!takeSix(eta_sigma, "--eta-sigma", noise.eta_sigma, error) ||
        !takeSix(nu_sigma, "--nu-sigma", noise.nu_sigma, error) ||
        !takeSix(eta_drift_sigma, "--eta-drift-sigma", noise.eta_drift_sigma, error) ||
        !takeSix(nu_drift_sigma, "--nu-drift-sigma", noise.nu_drift_sigma, error)) {
      std::cerr << "auv_tune: " << error << "\n";
      return false;
    }
    if (!eta_sigma.empty() || !nu_sigma.empty() || !eta_drift_sigma.empty() || !nu_drift_sigma.empty()) {
      source = (scenario_path.empty() ? std::string("the command line")
                                      : "[noise] of " + scenario_path + " with command-line overrides");
    }
    return true;
  }
};

/// The command line without -o/--output, to put in the file's header.
std::string reproducingCommand(int argc, char** argv) {
  std::string s = "auv_tune";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-o" || arg == "--output") {
      ++i;
      continue;
    }
    if (arg.rfind("--output=", 0) == 0) {
      continue;
    }
    s += " " + arg;
  }
  return s;
}

int runDesign(int argc, char** argv) {
  CLI::App app{"auv_tune: gain design for the NN trajectory controller (docs/gain-design.md)"};
  std::string vehicle;
  std::string thrusters_path;
  double lag_s = 0.0;
  NoiseOptions noise;
  int hidden_units = auv::core::kNnHidden;
  std::optional<double> dt_s;
  double filter_cutoff_rad_s = 0.0;
  double min_phase_margin_deg = auv::tune::DesignRules{}.min_phase_margin_deg;
  std::optional<double> kappa;
  std::string output_path;
  app.add_option("--vehicle", vehicle, "npsauv | bluerov2_heavy (sets M_ii from the simulator's plant)")
      ->required()
      ->check(CLI::IsMember({"npsauv", "bluerov2_heavy"}));
  app.add_option("--thrusters", thrusters_path, "thruster file (config/vehicles/*_thrusters.toml)")
      ->required();
  app.add_option("--lag-s", lag_s, "slowest credible first-order thruster time constant T [s]")
      ->required()
      ->check(CLI::NonNegativeNumber);
  noise.addTo(app);
  app.add_option("--hidden-units", hidden_units, "N_h (default: the build's kNnHidden)")
      ->check(CLI::PositiveNumber);
  app.add_option("--dt-s", dt_s, "control period [s] (default: the thruster file's allocation dt, 1 kHz)")
      ->check(CLI::PositiveNumber);
  app.add_option("--filter-cutoff-rad-s", filter_cutoff_rad_s,
                 "measurement low-pass cutoff ω_f on every η and ν state [rad/s]; 0 = none (default)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--min-phase-margin-deg", min_phase_margin_deg,
                 "phase margin budget of rule 2 [deg] (default 45)")
      ->check(CLI::Range(0.0, 90.0));
  app.add_option("--kappa", kappa,
                 "e-modification leakage κ (default: the paper's 0.0005; docs/gain-design.md §9: a soak "
                 "decides it)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-o,--output", output_path, "write the controller TOML here instead of stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return kExitBadInput;
  }

  auv::tune::DesignInputs in;
  in.kappa = kappa;
  const std::optional<auv::core::Vector6> inertia = vehicleInertia(vehicle);
  if (!inertia) {
    std::cerr << "auv_tune: --vehicle: unknown vehicle \"" << vehicle << "\"\n";
    return kExitBadInput;
  }
  in.inertia = *inertia;
  in.lag_s = lag_s;
  in.hidden_units = hidden_units;
  in.filter_cutoff_rad_s = filter_cutoff_rad_s;
  in.rules.min_phase_margin_deg = min_phase_margin_deg;

  const auv::config::Loaded<auv::config::ThrusterConfig> thrusters =
      auv::config::loadThrusters(thrusters_path);
  if (!thrusters.ok()) {
    std::cerr << "auv_tune: thruster file rejected:\n" << auv::config::formatErrors(thrusters.errors);
    return kExitBadInput;
  }
  in.layout = thrusters.value->layout;
  in.allocation_weights = thrusters.value->allocation.weights;
  in.dt_s = dt_s.value_or(thrusters.value->allocation.dt_s);
  for (int j = 0; j < in.layout.count; ++j) {
    in.thruster_names.push_back(thrusters.value->names[static_cast<std::size_t>(j)]);
  }

  std::string noise_source;
  if (!noise.read(in.noise, noise_source)) {
    return kExitBadInput;
  }
  if (hidden_units != auv::core::kNnHidden) {
    std::cerr << "auv_tune: warning: --hidden-units " << hidden_units
              << " differs from this build's kNnHidden = " << auv::core::kNnHidden
              << "; the firmware's loader will refuse the file (core/nn/NnParams.hpp)\n";
  }

  const auv::tune::DesignOutcome outcome = auv::tune::designGains(in);
  if (outcome.status == auv::tune::DesignStatus::kBadInput) {
    std::cerr << "auv_tune: " << outcome.message << "\n";
    return kExitBadInput;
  }
  if (outcome.status == auv::tune::DesignStatus::kNoSafeDesign || !outcome.design) {
    std::cerr << "auv_tune: " << outcome.message << "\n";
    return kExitNoSafeDesign;
  }
  const auv::tune::DesignProvenance source{vehicle, thrusters_path, noise_source,
                                           reproducingCommand(argc, argv)};
  const std::string text = auv::tune::controllerToml(*outcome.design, in, source);
  for (const auv::tune::Limitation& l : outcome.design->limitations) {
    std::cerr << "auv_tune: ω_c lowered below " << tidy(outcome.design->omega_c_cap_rad_s) << " rad/s to "
              << tidy(outcome.design->omega_c_design_rad_s) << " rad/s: at " << tidy(l.omega_c_rad_s)
              << " rad/s " << l.reason << "\n";
  }
  if (output_path.empty()) {
    std::cout << text;
    return kExitOk;
  }
  std::ofstream file(output_path);
  file << text;
  file.close();
  if (!file) {
    std::cerr << "auv_tune: " << output_path << ": cannot write the controller file\n";
    return kExitInternal;
  }
  return kExitOk;
}

/// auv_tune check: the rules for an existing controller file (sim_host/tune/ControllerCheck.hpp).
int runCheck(int argc, char** argv) {
  CLI::App app{
      "auv_tune check: the design rule of docs/nn-controller.md §11.5 for an existing controller file "
      "(docs/gain-design.md §5)"};
  app.name("auv_tune check");
  std::string controller_path;
  std::string vehicle;
  std::string thrusters_path;
  double lag_s = 0.0;
  NoiseOptions noise;
  std::optional<double> dt_s;
  double min_phase_margin_deg = auv::tune::DesignRules{}.min_phase_margin_deg;
  app.add_option("--controller", controller_path, "controller file (config/controller/*.toml)")->required();
  app.add_option("--vehicle", vehicle, "npsauv | bluerov2_heavy (sets M_ii from the simulator's plant)")
      ->required()
      ->check(CLI::IsMember({"npsauv", "bluerov2_heavy"}));
  app.add_option("--thrusters", thrusters_path, "thruster file (config/vehicles/*_thrusters.toml)")
      ->required();
  app.add_option("--lag-s", lag_s, "slowest credible first-order thruster time constant T [s]")
      ->required()
      ->check(CLI::NonNegativeNumber);
  noise.addTo(app);
  app.add_option("--dt-s", dt_s, "control period [s] (default: the thruster file's allocation dt, 1 kHz)")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-phase-margin-deg", min_phase_margin_deg,
                 "phase margin the NN and PD loops must have [deg] (default 45, rule 2)")
      ->check(CLI::Range(0.0, 90.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return kExitBadInput;
  }

  const auv::config::Loaded<auv::core::NnControllerParams> controller =
      auv::config::loadController(controller_path);
  if (!controller.ok()) {
    std::cerr << "auv_tune: controller file rejected:\n" << auv::config::formatErrors(controller.errors);
    return kExitBadInput;
  }
  const std::optional<auv::core::Vector6> inertia = vehicleInertia(vehicle);
  if (!inertia) {
    std::cerr << "auv_tune: --vehicle: unknown vehicle \"" << vehicle << "\"\n";
    return kExitBadInput;
  }
  const auv::config::Loaded<auv::config::ThrusterConfig> thrusters =
      auv::config::loadThrusters(thrusters_path);
  if (!thrusters.ok()) {
    std::cerr << "auv_tune: thruster file rejected:\n" << auv::config::formatErrors(thrusters.errors);
    return kExitBadInput;
  }
  auv::tune::VehicleLoop loop;
  loop.inertia = *inertia;
  loop.layout = thrusters.value->layout;
  loop.dt_s = dt_s.value_or(thrusters.value->allocation.dt_s);
  loop.lag_s = lag_s;
  loop.min_phase_margin_deg = min_phase_margin_deg;
  for (int j = 0; j < loop.layout.count; ++j) {
    loop.thruster_names.push_back(thrusters.value->names[static_cast<std::size_t>(j)]);
  }
  if (auv::tune::allocatorPseudoInverse(loop.layout, thrusters.value->allocation.weights, loop.pinv) <
      auv::core::kDof) {
    std::cerr << "auv_tune: " << thrusters_path << ": the effectiveness matrix has rank < 6\n";
    return kExitBadInput;
  }
  std::string noise_source;
  if (!noise.read(loop.noise, noise_source)) {
    return kExitBadInput;
  }
  const auv::tune::ControllerCheck check =
      auv::tune::checkController(*controller.value, auv::core::kNnHidden, loop);
  std::cout << auv::tune::checkReport(check, *controller.value, loop,
                                      {controller_path, vehicle, thrusters_path, noise_source});
  return check.pass ? kExitOk : kExitNoSafeDesign;
}

/// `auv_tune check …` checks a file; anything else is the design mode's command line.
int run(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "check") {
    return runCheck(argc - 1, argv + 1);
  }
  return runDesign(argc, argv);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "auv_tune: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
