// Scenario.cpp — see Scenario.hpp. One parameter table per section (config/ParamTable.hpp), then the checks
// between keys and against the files the scenario names.
#include "sim_host/offline/Scenario.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "config/ConfigPath.hpp"
#include "config/ParamTable.hpp"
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

using config::Param;
using config::ParamKind;
using Oc = OceanCurrentParams;
using Sn = SensorNoiseParams;

constexpr std::string_view kPose = "m (x, y, z), rad (φ, θ, ψ)";
constexpr std::string_view kRates = "m/s (u, v, w), rad/s (p, q, r)";
constexpr std::string_view kTimes = "s (per state)";

constexpr std::array<Param<Scenario>, 8> kScenarioRows{{
    config::text<&Scenario::name>("name", Presence::kRequired, "short name, used for output folders"),
    config::text<&Scenario::description>("description", Presence::kOptional, "one line for reports", true),
    config::choice<&Scenario::vehicle, kVehicles>("vehicle", Presence::kRequired, "the simulated plant"),
    config::number<&Scenario::duration_s>("duration_s", Presence::kRequired,
                                          NumberCheck::leftOpen(0.0, 86400.0), "s", "simulated time"),
    config::withRangeNote(
        config::number<&Scenario::transient_s>("transient_s", Presence::kOptional, NumberCheck::nonNegative(),
                                               "s", "metrics ignore t < transient_s"),
        ">= 0, < duration_s"),
    config::text<&Scenario::firmware_file>("firmware", Presence::kRequired,
                                           "firmware file (config/firmware/), relative to this file"),
    config::text<&Scenario::thrusters_file>("thrusters", Presence::kRequired,
                                            "the plant's true thruster file, relative to this file"),
    config::documented<Scenario>("controllers", ParamKind::kString, Presence::kOptional, "",
                                 "controllers to run, an array of strings",
                                 "1 to 3 of \"nn\", \"pd\", \"ct\""),
}};

constexpr std::array<Param<Scenario>, 4> kPlantRows{{
    config::choice<&Scenario::variant, kVariants>("variant", Presence::kOptional, "NPS AUV model variant"),
    config::integer<&Scenario::plant_substeps>("substeps", Presence::kOptional, 1, 100, "-",
                                               "RK4 steps per control period"),
    config::numbers<&Scenario::initial_eta>("initial_eta", Presence::kOptional, NumberCheck::anyFinite(),
                                            kPose, "start pose"),
    config::numbers<&Scenario::initial_nu>("initial_nu", Presence::kOptional, NumberCheck::anyFinite(),
                                           kRates, "start velocity (body)"),
}};

constexpr std::array<Param<Scenario>, 3> kThrusterModelRows{{
    config::choice<&Scenario::thruster_dynamics, kDynamics>("dynamics", Presence::kOptional,
                                                            "thrust response to a command"),
    config::number<&Scenario::thruster_time_constant_s>("time_constant_s", Presence::kOptional,
                                                        NumberCheck::nonNegative(), "s",
                                                        "first-order lag (dynamics = \"first_order\")"),
    config::number<&Scenario::command_timeout_s>("command_timeout_s", Presence::kOptional,
                                                 NumberCheck::nonNegative(), "s",
                                                 "ESC failsafe: zero thrust without a command for this long"),
}};

constexpr std::array<Param<Oc>, 12> kCurrentRows{{
    config::choice<&Oc::mode, kCurrentModes>("mode", Presence::kRequired, "constant or Gauss-Markov current"),
    config::number<&Oc::speed_m_s>("speed_m_s", Presence::kRequired, NumberCheck::closed(0.0, 5.0), "m/s",
                                   "mean horizontal speed"),
    config::number<&Oc::direction_rad>("direction_rad", Presence::kRequired, NumberCheck::anyFinite(), "rad",
                                       "mean direction"),
    config::number<&Oc::vertical_m_s>("vertical_m_s", Presence::kOptional, NumberCheck::closed(-1.0, 1.0),
                                      "m/s", "vertical speed (NED down)"),
    config::number<&Oc::speed_time_constant_s>("speed_time_constant_s", Presence::kOptional,
                                               NumberCheck::positive(), "s",
                                               "time constant of the speed process"),
    config::number<&Oc::speed_sigma_m_s>("speed_sigma_m_s", Presence::kOptional, NumberCheck::nonNegative(),
                                         "m/s", "stationary std of the speed"),
    config::withRangeNote(
        config::number<&Oc::speed_min_m_s>("speed_min_m_s", Presence::kOptional, NumberCheck::nonNegative(),
                                           "m/s", "lowest speed"),
        ">= 0, <= speed_max_m_s"),
    config::number<&Oc::speed_max_m_s>("speed_max_m_s", Presence::kOptional, NumberCheck::nonNegative(),
                                       "m/s", "highest speed"),
    config::number<&Oc::direction_time_constant_s>("direction_time_constant_s", Presence::kOptional,
                                                   NumberCheck::positive(), "s",
                                                   "time constant of the direction process"),
    config::number<&Oc::direction_sigma_rad>("direction_sigma_rad", Presence::kOptional,
                                             NumberCheck::nonNegative(), "rad",
                                             "stationary std of the direction"),
    config::number<&Oc::direction_max_deviation_rad>("direction_max_deviation_rad", Presence::kOptional,
                                                     NumberCheck::nonNegative(), "rad",
                                                     "bound of the direction's deviation from its mean"),
    config::integer<&Oc::seed>("seed", Presence::kOptional, 0, INT64_MAX, "-", "seed of the current's PRNG"),
}};

constexpr std::array<Param<Sn>, 10> kNoiseRows{{
    config::numbers<&Sn::eta_sigma>("eta_sigma", Presence::kOptional, NumberCheck::nonNegative(), kPose,
                                    "std of the η noise"),
    config::numbers<&Sn::eta_bias>("eta_bias", Presence::kOptional, NumberCheck::anyFinite(), kPose,
                                   "constant η bias"),
    config::numbers<&Sn::nu_sigma>("nu_sigma", Presence::kOptional, NumberCheck::nonNegative(), kRates,
                                   "std of the ν noise"),
    config::numbers<&Sn::nu_bias>("nu_bias", Presence::kOptional, NumberCheck::anyFinite(), kRates,
                                  "constant ν bias"),
    config::integer<&Sn::seed>("seed", Presence::kOptional, 0, INT64_MAX, "-", "seed of the noise PRNG"),
    config::numbers<&Sn::eta_drift_sigma>("eta_drift_sigma", Presence::kOptional, NumberCheck::nonNegative(),
                                          kPose,
                                          "stationary std of the slowly varying η error (Gauss–Markov)"),
    config::numbers<&Sn::eta_drift_tau_s>("eta_drift_tau_s", Presence::kOptional, NumberCheck::positive(),
                                          kTimes, "correlation time of the η drift"),
    config::numbers<&Sn::nu_drift_sigma>("nu_drift_sigma", Presence::kOptional, NumberCheck::nonNegative(),
                                         kRates,
                                         "stationary std of the slowly varying ν error (Gauss–Markov)"),
    config::numbers<&Sn::nu_drift_tau_s>("nu_drift_tau_s", Presence::kOptional, NumberCheck::positive(),
                                         kTimes, "correlation time of the ν drift"),
    config::integer<&Sn::drift_seed>("drift_seed", Presence::kOptional, 0, INT64_MAX, "-",
                                     "seed of the drift's PRNG"),
}};

constexpr std::array<Param<PlantEnvelope>, 5> kEnvelopeRows{{
    config::number<&PlantEnvelope::max_position_m>("max_position_m", Presence::kOptional,
                                                   NumberCheck::positive(), "m",
                                                   "|x|, |y|, |z| beyond it: diverged"),
    config::number<&PlantEnvelope::max_speed_m_s>("max_speed_m_s", Presence::kOptional,
                                                  NumberCheck::positive(), "m/s",
                                                  "linear speed beyond it: diverged"),
    config::number<&PlantEnvelope::max_rate_rad_s>("max_rate_rad_s", Presence::kOptional,
                                                   NumberCheck::positive(), "rad/s",
                                                   "angular rate beyond it: diverged"),
    config::number<&PlantEnvelope::max_roll_rad>("max_roll_rad", Presence::kOptional, NumberCheck::positive(),
                                                 "rad", "|roll| beyond it: diverged (capsized)"),
    config::number<&PlantEnvelope::max_pitch_rad>("max_pitch_rad", Presence::kOptional,
                                                  NumberCheck::closed(0.01, 1.55), "rad",
                                                  "|pitch| at it: diverged (Euler singularity at pi/2)"),
}};

constexpr std::array<Param<Scenario>, 1> kOutputRows{{
    config::number<&Scenario::csv_period_s>("csv_period_s", Presence::kOptional,
                                            NumberCheck::closed(0.001, 10.0), "s",
                                            "one combined-CSV row every csv_period_s"),
}};

constexpr std::array<Param<Scenario>, 3> kEscFaultRows{{
    config::integer<&Scenario::esc_fault_thruster>("thruster", Presence::kRequired, 0,
                                                   core::kMaxThrusters - 1, "-",
                                                   "the thruster that fails (index into the plant's list)"),
    config::withRangeNote(
        config::number<&Scenario::esc_fault_at_s>("at_s", Presence::kRequired, NumberCheck::nonNegative(),
                                                  "s", "time of the failure"),
        ">= 0, < duration_s"),
    config::boolean<&Scenario::esc_fault_silent>(
        "silent", Presence::kOptional,
        "DroneCAN ESCs: the failed ESC also stops sending esc.Status (default: it keeps reporting, its "
        "error_count rising every report)"),
}};

using Pm = PlantMismatch;
// Ranges: wide enough for any campaign spread (docs/campaign.md §2 draws ±25 %), narrow enough that a typo
// (a percentage for a factor, centimetres for metres) is refused.
constexpr NumberCheck kScaleRange = NumberCheck::closed(0.25, 4.0);
constexpr NumberCheck kThrustGainRange = NumberCheck::closed(0.0, 2.0);

constexpr std::array<Param<Pm>, 7> kMismatchRows{{
    config::number<&Pm::mass_scale>("mass_scale", Presence::kOptional, kScaleRange, "-",
                                    "rigid-body mass factor (weight and buoyancy follow: still trimmed)"),
    config::numbers<&Pm::inertia_scale>("inertia_scale", Presence::kOptional, kScaleRange, "- (Ix, Iy, Iz)",
                                        "moment-of-inertia factors"),
    config::number<&Pm::added_mass_scale>("added_mass_scale", Presence::kOptional, kScaleRange, "-",
                                          "factor on every added-mass term"),
    config::number<&Pm::damping_scale>("damping_scale", Presence::kOptional, kScaleRange, "-",
                                       "factor on every velocity-dependent hydrodynamic load"),
    config::number<&Pm::xg_offset_m>("xg_offset_m", Presence::kOptional, NumberCheck::closed(-0.5, 0.5), "m",
                                     "CG moved forward"),
    config::number<&Pm::yg_offset_m>("yg_offset_m", Presence::kOptional, NumberCheck::closed(-0.5, 0.5), "m",
                                     "CG moved to starboard"),
    config::number<&Pm::zg_scale>("zg_scale", Presence::kOptional, NumberCheck::closed(0.0, 3.0), "-",
                                  "factor on the vertical CG-CB distance (roll/pitch restoring)"),
}};

constexpr std::array<Param<Scenario>, 2> kOperatorRows{{
    config::boolean<&Scenario::operator_enabled>(
        "enabled", Presence::kOptional, "the simulator sends EStopArm Disarm at tick 0 and Arm at arm_at_s"),
    config::withRangeNote(
        config::number<&Scenario::arm_at_s>("arm_at_s", Presence::kOptional, NumberCheck::positive(), "s",
                                            "time of the Arm frame"),
        ">= (boot_fresh_samples + 1)/rate_hz, < duration_s"),
}};

constexpr std::array<config::EnumName<NavGlitchKind>, 3> kGlitchKinds{
    {{"jump", NavGlitchKind::kJump},
     {"freeze", NavGlitchKind::kFreeze},
     {"velocity", NavGlitchKind::kVelocity}}};

constexpr std::array<Param<NavGlitch>, 4> kNavGlitchRows{{
    config::choice<&NavGlitch::kind, kGlitchKinds>("kind", Presence::kRequired,
                                                   "what goes wrong in the NavState the simulator sends"),
    config::withRangeNote(
        config::number<&NavGlitch::start_s>("start_s", Presence::kRequired, NumberCheck::nonNegative(), "s",
                                            "start of the glitch"),
        ">= 0, < scenario.duration_s"),
    config::number<&NavGlitch::duration_s>("duration_s", Presence::kRequired, NumberCheck::positive(), "s",
                                           "how long it lasts"),
    config::number<&NavGlitch::magnitude>("magnitude", Presence::kOptional, NumberCheck::anyFinite(),
                                          "m (jump) or m/s (velocity)",
                                          "added to x (jump) or to u (velocity); unused by freeze"),
}};

void readScenarioTable(TomlReader& s, Scenario& out) {
  config::readParams<Scenario>(s, kScenarioRows, out);
  if (out.transient_s >= out.duration_s && out.duration_s > 0.0) {
    s.error("transient_s", "must be shorter than duration_s");
  }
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
    config::readParams<Scenario>(*p, kPlantRows, sc);
    p->finish();
  }
  if (std::optional<TomlReader> t = root.table("thruster_model", Presence::kOptional)) {
    config::readParams<Scenario>(*t, kThrusterModelRows, sc);
    t->finish();
  }
  if (std::optional<TomlReader> c = root.table("current", Presence::kOptional)) {
    sc.current_enabled = true;
    OceanCurrentParams& cp = sc.current;
    config::readParams<Oc>(*c, kCurrentRows, cp);
    if (cp.speed_min_m_s > cp.speed_max_m_s) {
      c->error("speed_min_m_s", "must not exceed speed_max_m_s");
    }
    c->finish();
  }
  if (std::optional<TomlReader> n = root.table("noise", Presence::kOptional)) {
    config::readParams<Sn>(*n, kNoiseRows, sc.noise);
    n->finish();
  }
  if (std::optional<TomlReader> e = root.table("envelope", Presence::kOptional)) {
    config::readParams<PlantEnvelope>(*e, kEnvelopeRows, sc.envelope);
    e->finish();
  }
  if (std::optional<TomlReader> o = root.table("output", Presence::kOptional)) {
    config::readParams<Scenario>(*o, kOutputRows, sc);
    o->finish();
  }
  if (std::optional<TomlReader> f = root.table("esc_fault", Presence::kOptional)) {
    config::readParams<Scenario>(*f, kEscFaultRows, sc);
    if (sc.duration_s > 0.0 && sc.esc_fault_at_s >= sc.duration_s) {
      f->error("at_s", "must be shorter than scenario.duration_s");
    }
    f->finish();
  }
  for (TomlReader& g : root.tableArray("nav_glitch", Presence::kOptional, 0U, Scenario::kMaxNavGlitches)) {
    NavGlitch glitch;
    config::readParams<NavGlitch>(g, kNavGlitchRows, glitch);
    if (sc.duration_s > 0.0 && glitch.start_s >= sc.duration_s) {
      g.error("start_s", "must be shorter than scenario.duration_s");
    }
    g.finish();
    sc.nav_glitches.push_back(glitch);
  }
  // [mismatch] is read now; its thrust_gain (one entry per plant thruster) once the thruster file is loaded.
  std::optional<TomlReader> mismatch = root.table("mismatch", Presence::kOptional);
  if (mismatch) {
    config::readParams<Pm>(*mismatch, kMismatchRows, sc.mismatch);
  }
  std::string arm_line = " (the default)";
  if (std::optional<TomlReader> op = root.table("operator", Presence::kOptional)) {
    if (op->has("arm_at_s")) {
      arm_line = op->lineOf("arm_at_s");
    }
    config::readParams<Scenario>(*op, kOperatorRows, sc);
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
  if (mismatch) {
    if (!plant_thrusters_ok) {
      mismatch->ignore("thrust_gain");  // its length cannot be checked without the thruster file
    } else {
      static_cast<void>(mismatch->readNumbers("thrust_gain", sc.thrust_gain.data(),
                                              sc.plant_thrusters.layout.count, Presence::kOptional,
                                              kThrustGainRange));
    }
    mismatch->finish();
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
