// FirmwareConfig.cpp — see FirmwareConfig.hpp. One parameter table per section (ParamTable.hpp); the
// loop period and the named files are handled after the tables are read.
#include "config/FirmwareConfig.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <vector>

#include "config/ConfigPath.hpp"
#include "config/ControllerConfig.hpp"
#include "config/ParamTable.hpp"
#include "config/ThrusterConfig.hpp"
#include "config/TomlFile.hpp"
#include "config/TomlReader.hpp"
#include "config/TrajectoryConfig.hpp"

namespace auv::config {

namespace {

using F = FirmwareConfig;

constexpr std::array<EnumName<LoopTiming>, 2> kTimings{
    {{"free_running", LoopTiming::kFreeRunning}, {"lock_step", LoopTiming::kLockStep}}};

constexpr std::size_t kMaxInterfaceName = 15U;  // IFNAMSIZ − 1 (Linux <net/if.h>)

constexpr std::array<Param<F>, 1> kRoot{{
    documented<F>("include", ParamKind::kString, Presence::kOptional, "",
                  "a file this one is laid over (keys here win); relative to this file; see "
                  "docs/configuration.md",
                  "a file, up to 4 nested, no cycles"),
}};

constexpr std::array<Param<F>, 5> kFirmware{{
    text<&F::name>("name", Presence::kRequired, "name of the configuration (logs, telemetry)"),
    text<&F::controller_file>("controller", Presence::kRequired,
                              "controller file (config/controller/), relative to the file that states it"),
    text<&F::thrusters_file>("thrusters", Presence::kRequired,
                             "the controller's thruster file (config/vehicles/), relative to the file that "
                             "states it"),
    text<&F::trajectory_file>("trajectory", Presence::kRequired,
                              "trajectory file (config/trajectories/), relative to the file that states it"),
    numbers<&F::initial_eta>("initial_eta", Presence::kOptional, NumberCheck::anyFinite(),
                             "m (x, y, z), rad (φ, θ, ψ)", "reference rest pose until the first arming"),
}};

constexpr std::array<Param<F>, 1> kCan{{
    withRangeNote(text<&F::can_interface>("interface", Presence::kOptional, "SocketCAN interface of the bus"),
                  "1 to 15 characters (Linux IFNAMSIZ)"),
}};

constexpr std::array<Param<F>, 5> kLoop{{
    integer<&F::rate_hz>("rate_hz", Presence::kRequired, kMinLoopRate_hz, kMaxLoopRate_hz, "Hz",
                         "control loop rate, stated only here: the controller's, trajectory's and "
                         "allocation's dt_s are 1/rate_hz"),
    choice<&F::timing, kTimings>("timing", Presence::kOptional,
                                 "free-running on the vehicle's clock, or lock-step with a simulator "
                                 "(auv_fw --timing overrides)"),
    integer<&F::fifo_priority>("fifo_priority", Presence::kOptional, 0, 99, "-",
                               "SCHED_FIFO priority of the loop thread; 0 = no SCHED_FIFO"),
    integer<&F::cpu>("cpu", Presence::kOptional, -1, 1023, "-",
                     "CPU the loop thread is pinned to; -1 = none"),
    number<&F::lock_step_poll_s>("lock_step_poll_s", Presence::kOptional, NumberCheck::leftOpen(0.0, 0.1),
                                 "s",
                                 "longest wait for a frame in lock-step before the supervisor looks again"),
}};

constexpr std::array<Param<F>, 5> kSafety{{
    withRangeNote(
        number<&F::nav_timeout_s>("nav_timeout_s", Presence::kOptional, NumberCheck::leftOpen(0.0, 10.0), "s",
                                  "NavState older than this is stale: fault when armed"),
        "in (0, 10], > 1/rate_hz"),
    withRangeNote(
        number<&F::stall_timeout_s>("stall_timeout_s", Presence::kOptional, NumberCheck::leftOpen(0.0, 10.0),
                                    "s", "no completed iteration for this long: fault"),
        "in (0, 10], > 1/rate_hz"),
    integer<&F::boot_fresh_samples>("boot_fresh_samples", Presence::kOptional, 0,
                                    app::SupervisorConfig::kMaxBootFreshSamples, "-",
                                    "consecutive fresh NavState samples before boot → disarmed"),
    number<&F::lock_step_nav_timeout_s>("lock_step_nav_timeout_s", Presence::kOptional,
                                        NumberCheck::leftOpen(0.0, 60.0), "s",
                                        "nav_timeout_s in lock-step (the simulator sets the pace)"),
    number<&F::lock_step_stall_timeout_s>("lock_step_stall_timeout_s", Presence::kOptional,
                                          NumberCheck::leftOpen(0.0, 60.0), "s",
                                          "stall_timeout_s in lock-step"),
}};

constexpr std::array<Param<F>, 2> kTelemetry{{
    integer<&F::telemetry_every>("every", Presence::kOptional, 1, 1'000'000, "-",
                                 "one CSV row per N answered samples (lock-step) or iterations"),
    integer<&F::status_every>("status_every", Presence::kOptional, 1, 1000, "-",
                              "ControllerStatus frame every N iterations"),
}};

struct SectionOf {
  std::string_view name;
  Presence presence;
  std::span<const Param<F>> rows;
  std::string_view doc;
};

constexpr std::array<SectionOf, 5> kSections{{
    {"firmware", Presence::kRequired, kFirmware, ""},
    {"can", Presence::kOptional, kCan, ""},
    {"loop", Presence::kRequired, kLoop, ""},
    {"safety", Presence::kOptional, kSafety,
     "Free-running bounds; the supervisor faults on stale navigation or a stalled loop."},
    {"telemetry", Presence::kOptional, kTelemetry, ""},
}};

std::uint64_t toNs(double s) {
  return static_cast<std::uint64_t>(std::llround(s * 1e9));
}

}  // namespace

app::ControllerNodeConfig FirmwareConfig::nodeConfig(LoopTiming t) const {
  app::ControllerNodeConfig c;
  const bool lock = t == LoopTiming::kLockStep;
  c.lock_step = lock;
  c.supervisor.nav_timeout_ns = toNs(lock ? lock_step_nav_timeout_s : nav_timeout_s);
  c.supervisor.stall_timeout_ns = toNs(lock ? lock_step_stall_timeout_s : stall_timeout_s);
  c.supervisor.boot_fresh_samples = boot_fresh_samples;
  c.status_every = status_every;
  return c;
}

Loaded<FirmwareConfig> loadFirmware(const std::string& path) {
  std::vector<ConfigError> errors;
  FirmwareConfig fw;
  fw.file = path;
  const std::optional<toml::table> doc = parseTomlFileWithIncludes(path, errors);
  if (!doc) {
    return Loaded<FirmwareConfig>::failure(std::move(errors));
  }
  TomlReader root(*doc, path, "", errors);
  // Where each named file and the rate were written (an included file, or this one).
  std::array<std::string, 3> named_in{path, path, path};
  std::optional<LoopPeriod> loop;
  std::array<std::string, 2> safety_at{path, path};  // files of nav_timeout_s, stall_timeout_s
  std::array<std::string, 2> safety_line;            // " (line N)" of them
  for (const SectionOf& s : kSections) {
    std::optional<TomlReader> t = root.table(s.name, s.presence);
    if (!t) {
      continue;
    }
    std::array<bool, 5> ok{};
    readParams(*t, s.rows, fw, ok);
    if (s.name == "firmware") {
      named_in = {t->sourceOf("controller"), t->sourceOf("thrusters"), t->sourceOf("trajectory")};
    } else if (s.name == "can" && ok[0] && fw.can_interface.size() > kMaxInterfaceName) {
      t->error("interface", "longer than 15 characters (Linux IFNAMSIZ)" + t->lineOf("interface"));
    } else if (s.name == "safety") {
      safety_at = {t->sourceOf("nav_timeout_s"), t->sourceOf("stall_timeout_s")};
      safety_line = {t->lineOf("nav_timeout_s"), t->lineOf("stall_timeout_s")};
    } else if (s.name == "loop" && ok[0] && t->has("rate_hz")) {
      loop = LoopPeriod{periodOfRate(fw.rate_hz), "loop.rate_hz = " + std::to_string(fw.rate_hz) + " in " +
                                                      t->sourceOf("rate_hz") + t->lineOf("rate_hz")};
    }
    t->finish();
  }
  root.finish();

  const LoopPeriod* period = loop ? &*loop : nullptr;
  if (!fw.controller_file.empty()) {
    fw.controller_file = resolveBeside(named_in[0], fw.controller_file);
    takeNamedFile(loadController(fw.controller_file, period), fw.core.controller, errors, path,
                  "firmware.controller", fw.controller_file);
  }
  if (!fw.trajectory_file.empty()) {
    fw.trajectory_file = resolveBeside(named_in[2], fw.trajectory_file);
    takeNamedFile(loadTrajectory(fw.trajectory_file, period), fw.core.reference, errors, path,
                  "firmware.trajectory", fw.trajectory_file);
  }
  if (!fw.thrusters_file.empty()) {
    fw.thrusters_file = resolveBeside(named_in[1], fw.thrusters_file);
    ThrusterConfig tc;
    if (takeNamedFile(loadThrusters(fw.thrusters_file, period), tc, errors, path, "firmware.thrusters",
                      fw.thrusters_file)) {
      fw.core.thrusters = tc.layout;
      fw.core.allocation = tc.allocation;
    }
  }
  if (errors.empty() && loop) {
    // The supervisor's bounds must leave room for at least one period, or every tick would be a fault.
    const double dt = loop->dt_s;
    const std::string bound =
        "must be longer than the loop period 1/rate_hz = " + formatNumber(dt) + " s, got ";
    if (fw.nav_timeout_s <= dt) {
      errors.push_back(
          {safety_at[0], "safety.nav_timeout_s", bound + formatNumber(fw.nav_timeout_s) + safety_line[0]});
    }
    if (fw.stall_timeout_s <= dt) {
      errors.push_back({safety_at[1], "safety.stall_timeout_s",
                        bound + formatNumber(fw.stall_timeout_s) + safety_line[1]});
    }
  }
  return Loaded<FirmwareConfig>::fromParts(std::move(fw), std::move(errors));
}

void printFirmwareSchema(std::ostream& out) {
  const F d{};
  printSection<F>(out, "Top level", "", kRoot, d);
  for (const SectionOf& s : kSections) {
    const std::string title = "`[" + std::string(s.name) + "]`" +
                              (s.presence == Presence::kRequired ? " (required)" : " (optional)");
    printSection<F>(out, title, s.doc, s.rows, d);
  }
}

}  // namespace auv::config
