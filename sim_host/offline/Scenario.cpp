// Scenario.cpp — see Scenario.hpp.
#include "sim_host/offline/Scenario.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "config/ConfigPath.hpp"
#include "config/TomlFile.hpp"
#include "config/TomlReader.hpp"

namespace auv::sim {

const char* controllerName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kNn:
      return "nn";
    case ControllerKind::kPd:
      return "pd";
    case ControllerKind::kCt:
      return "ct";
  }
  return "?";
}

std::uint64_t Scenario::armTick() const {
  const double period_s = dt();
  return period_s > 0.0 ? static_cast<std::uint64_t>(std::llround(arm_at_s / period_s)) : 0U;
}

namespace {

using config::NumberCheck;
using config::Presence;
using config::TomlReader;

constexpr std::array<config::EnumName<VehicleKind>, 2> kVehicles{
    {{"npsauv", VehicleKind::kNpsAuv}, {"bluerov2_heavy", VehicleKind::kBlueRov2Heavy}}};
constexpr std::array<config::EnumName<NpsVariant>, 2> kVariants{
    {{"mss", NpsVariant::kMss}, {"corrected", NpsVariant::kCorrected}}};
constexpr std::array<config::EnumName<ThrusterDynamics>, 3> kDynamics{
    {{"static", ThrusterDynamics::kStatic},
     {"first_order", ThrusterDynamics::kFirstOrder},
     {"third_order", ThrusterDynamics::kThirdOrderVonBenzon}}};
constexpr std::array<config::EnumName<CurrentMode>, 2> kCurrentModes{
    {{"constant", CurrentMode::kConstant}, {"gauss_markov", CurrentMode::kGaussMarkov}}};
constexpr std::array<config::EnumName<ControllerKind>, 3> kControllers{
    {{"nn", ControllerKind::kNn}, {"pd", ControllerKind::kPd}, {"ct", ControllerKind::kCt}}};

/// Shortest round-trip decimal of v (for messages: "0.011", not "0.011000").
std::string shortest(double v) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

void readScenarioTable(TomlReader& s, Scenario& out) {
  s.readString("name", out.name, Presence::kRequired);
  s.readString("description", out.description, Presence::kOptional, true);
  s.readEnum("vehicle", out.vehicle, Presence::kRequired, kVehicles);
  s.readDouble("duration_s", out.duration_s, Presence::kRequired, NumberCheck::leftOpen(0.0, 86400.0));
  s.readDouble("transient_s", out.transient_s, Presence::kOptional, NumberCheck::nonNegative());
  if (out.transient_s >= out.duration_s && out.duration_s > 0.0) {
    s.error("transient_s", "must be shorter than duration_s");
  }
  s.readString("firmware", out.firmware_file, Presence::kRequired);
  s.readString("thrusters", out.thrusters_file, Presence::kRequired);

  s.ignore("controllers");  // an array of strings: read by loadScenario below
  s.finish();
}

}  // namespace

config::Loaded<Scenario> loadScenario(const std::string& path) {
  std::vector<config::ConfigError> errors;
  Scenario sc;
  sc.file = path;
  const std::optional<toml::table> doc = config::parseTomlFile(path, errors);
  if (!doc) {
    return config::Loaded<Scenario>::failure(std::move(errors));
  }
  TomlReader root(*doc, path, "", errors);

  if (std::optional<TomlReader> s = root.table("scenario", Presence::kRequired)) {
    readScenarioTable(*s, sc);
    // controllers = ["nn", "pd", "ct"]
    sc.controllers.clear();
    if (const toml::array* arr = (*doc)["scenario"]["controllers"].as_array()) {
      if (arr->empty() || arr->size() > kControllers.size()) {
        errors.push_back({path, "scenario.controllers", "must list 1 to 3 of \"nn\", \"pd\", \"ct\""});
      }
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const std::optional<std::string_view> v = (*arr)[i].value<std::string_view>();
        bool found = false;
        for (const config::EnumName<ControllerKind>& n : kControllers) {
          if (v && *v == n.name) {
            sc.controllers.push_back(n.value);
            found = true;
          }
        }
        if (!found) {
          errors.push_back({path, "scenario.controllers[" + std::to_string(i) + "]",
                            "unknown controller (expected one of \"nn\", \"pd\", \"ct\")"});
        }
      }
    } else if ((*doc)["scenario"]["controllers"]) {
      errors.push_back({path, "scenario.controllers", "must be an array of strings"});
    } else {
      sc.controllers = {ControllerKind::kNn, ControllerKind::kPd, ControllerKind::kCt};
    }
  }

  if (std::optional<TomlReader> p = root.table("plant", Presence::kOptional)) {
    p->readEnum("variant", sc.variant, Presence::kOptional, kVariants);
    p->readInt("substeps", sc.plant_substeps, Presence::kOptional, 1, 100);
    p->readVector("initial_eta", sc.initial_eta, Presence::kOptional);
    p->readVector("initial_nu", sc.initial_nu, Presence::kOptional);
    p->finish();
  }
  if (std::optional<TomlReader> t = root.table("thruster_model", Presence::kOptional)) {
    t->readEnum("dynamics", sc.thruster_dynamics, Presence::kOptional, kDynamics);
    t->readDouble("time_constant_s", sc.thruster_time_constant_s, Presence::kOptional,
                  NumberCheck::nonNegative());
    t->readDouble("command_timeout_s", sc.command_timeout_s, Presence::kOptional, NumberCheck::nonNegative());
    t->finish();
  }
  if (std::optional<TomlReader> c = root.table("current", Presence::kOptional)) {
    sc.current_enabled = true;
    OceanCurrentParams& cp = sc.current;
    c->readEnum("mode", cp.mode, Presence::kRequired, kCurrentModes);
    c->readDouble("speed_m_s", cp.speed_m_s, Presence::kRequired, NumberCheck::closed(0.0, 5.0));
    c->readDouble("direction_rad", cp.direction_rad, Presence::kRequired);
    c->readDouble("vertical_m_s", cp.vertical_m_s, Presence::kOptional, NumberCheck::closed(-1.0, 1.0));
    c->readDouble("speed_time_constant_s", cp.speed_time_constant_s, Presence::kOptional,
                  NumberCheck::positive());
    c->readDouble("speed_sigma_m_s", cp.speed_sigma_m_s, Presence::kOptional, NumberCheck::nonNegative());
    c->readDouble("speed_min_m_s", cp.speed_min_m_s, Presence::kOptional, NumberCheck::nonNegative());
    c->readDouble("speed_max_m_s", cp.speed_max_m_s, Presence::kOptional, NumberCheck::nonNegative());
    c->readDouble("direction_time_constant_s", cp.direction_time_constant_s, Presence::kOptional,
                  NumberCheck::positive());
    c->readDouble("direction_sigma_rad", cp.direction_sigma_rad, Presence::kOptional,
                  NumberCheck::nonNegative());
    c->readDouble("direction_max_deviation_rad", cp.direction_max_deviation_rad, Presence::kOptional,
                  NumberCheck::nonNegative());
    std::int64_t seed = 1;
    c->readInt("seed", seed, Presence::kOptional, 0, INT64_MAX);
    cp.seed = static_cast<std::uint64_t>(seed);
    if (cp.speed_min_m_s > cp.speed_max_m_s) {
      c->error("speed_min_m_s", "must not exceed speed_max_m_s");
    }
    c->finish();
  }
  if (std::optional<TomlReader> n = root.table("noise", Presence::kOptional)) {
    n->readVector("eta_sigma", sc.noise.eta_sigma, Presence::kOptional, NumberCheck::nonNegative());
    n->readVector("eta_bias", sc.noise.eta_bias, Presence::kOptional);
    n->readVector("nu_sigma", sc.noise.nu_sigma, Presence::kOptional, NumberCheck::nonNegative());
    n->readVector("nu_bias", sc.noise.nu_bias, Presence::kOptional);
    std::int64_t seed = 1;
    n->readInt("seed", seed, Presence::kOptional, 0, INT64_MAX);
    sc.noise.seed = static_cast<std::uint64_t>(seed);
    n->finish();
  }
  if (std::optional<TomlReader> o = root.table("output", Presence::kOptional)) {
    o->readDouble("csv_period_s", sc.csv_period_s, Presence::kOptional, NumberCheck::closed(0.001, 10.0));
    o->finish();
  }
  if (std::optional<TomlReader> f = root.table("esc_fault", Presence::kOptional)) {
    f->readInt("thruster", sc.esc_fault_thruster, Presence::kRequired, 0, core::kMaxThrusters - 1);
    f->readDouble("at_s", sc.esc_fault_at_s, Presence::kRequired, NumberCheck::nonNegative());
    if (sc.duration_s > 0.0 && sc.esc_fault_at_s >= sc.duration_s) {
      f->error("at_s", "must be shorter than scenario.duration_s");
    }
    f->finish();
  }
  std::string arm_line = " (the default)";
  if (std::optional<TomlReader> op = root.table("operator", Presence::kOptional)) {
    if (op->has("arm_at_s")) {
      arm_line = op->lineOf("arm_at_s");
    }
    op->readBool("enabled", sc.operator_enabled, Presence::kOptional);
    op->readDouble("arm_at_s", sc.arm_at_s, Presence::kOptional, NumberCheck::positive());
    op->finish();
  }
  root.finish();

  bool firmware_ok = false;
  if (!sc.firmware_file.empty()) {
    sc.firmware_file = config::resolveBeside(path, sc.firmware_file);
    if (config::takeNamedFile(config::loadFirmware(sc.firmware_file), sc.firmware, errors, path,
                              "scenario.firmware", sc.firmware_file)) {
      sc.core = sc.firmware.core;
      firmware_ok = true;
    }
  }
  bool plant_thrusters_ok = false;
  if (!sc.thrusters_file.empty()) {
    sc.thrusters_file = config::resolveBeside(path, sc.thrusters_file);
    plant_thrusters_ok = config::takeNamedFile(config::loadThrusters(sc.thrusters_file), sc.plant_thrusters,
                                               errors, path, "scenario.thrusters", sc.thrusters_file);
  }
  if (firmware_ok && plant_thrusters_ok && sc.plant_thrusters.layout.count != sc.core.thrusters.count) {
    errors.push_back({path, "scenario.thrusters",
                      "the plant has " + std::to_string(sc.plant_thrusters.layout.count) +
                          " thrusters but the firmware's layout (" + sc.firmware.thrusters_file + ") has " +
                          std::to_string(sc.core.thrusters.count) + ": ThrusterCmd slots would not match"});
  }
  if (plant_thrusters_ok && sc.esc_fault_thruster >= sc.plant_thrusters.layout.count) {
    errors.push_back(
        {path, "esc_fault.thruster",
         "the plant has only " + std::to_string(sc.plant_thrusters.layout.count) + " thrusters"});
  }
  if (firmware_ok && sc.duration_s > 0.0) {
    // The Arm frame must come after the supervisor left boot (boot_fresh_samples consecutive fresh samples,
    // ticks 0 … n−1) and before the end of the run, or the law never steps.
    const double dt = sc.dt();
    const std::uint64_t earliest = static_cast<std::uint64_t>(sc.firmware.boot_fresh_samples) + 1U;
    if (sc.armTick() < earliest) {
      errors.push_back(
          {path, "operator.arm_at_s",
           "must be >= (boot_fresh_samples + 1) * dt = " + shortest(static_cast<double>(earliest) * dt) +
               " s (the firmware is still booting before that), got " + shortest(sc.arm_at_s) + arm_line});
    } else if (sc.arm_at_s >= sc.duration_s) {
      errors.push_back({path, "operator.arm_at_s",
                        "must be shorter than scenario.duration_s (the law would never run), got " +
                            shortest(sc.arm_at_s) + arm_line});
    }
  }
  return config::Loaded<Scenario>::fromParts(std::move(sc), std::move(errors));
}

}  // namespace auv::sim
