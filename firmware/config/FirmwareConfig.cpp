// FirmwareConfig.cpp — see FirmwareConfig.hpp.
#include "config/FirmwareConfig.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <vector>

#include "config/ConfigPath.hpp"
#include "config/ControllerConfig.hpp"
#include "config/ThrusterConfig.hpp"
#include "config/TomlFile.hpp"
#include "config/TomlReader.hpp"
#include "config/TrajectoryConfig.hpp"

namespace auv::config {

namespace {

constexpr std::array<EnumName<LoopTiming>, 2> kTimings{
    {{"free_running", LoopTiming::kFreeRunning}, {"lock_step", LoopTiming::kLockStep}}};

constexpr std::size_t kMaxInterfaceName = 15U;  // IFNAMSIZ − 1 (Linux <net/if.h>)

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
  const std::optional<toml::table> doc = parseTomlFile(path, errors);
  if (!doc) {
    return Loaded<FirmwareConfig>::failure(std::move(errors));
  }
  TomlReader root(*doc, path, "", errors);
  if (std::optional<TomlReader> f = root.table("firmware", Presence::kRequired)) {
    f->readString("name", fw.name, Presence::kRequired);
    f->readString("controller", fw.controller_file, Presence::kRequired);
    f->readString("thrusters", fw.thrusters_file, Presence::kRequired);
    f->readString("trajectory", fw.trajectory_file, Presence::kRequired);
    f->readVector("initial_eta", fw.initial_eta, Presence::kOptional);
    f->finish();
  }
  if (std::optional<TomlReader> c = root.table("can", Presence::kOptional)) {
    if (c->readString("interface", fw.can_interface, Presence::kOptional) &&
        fw.can_interface.size() > kMaxInterfaceName) {
      c->error("interface", "longer than 15 characters (Linux IFNAMSIZ)");
    }
    c->finish();
  }
  if (std::optional<TomlReader> l = root.table("loop", Presence::kOptional)) {
    l->readEnum("timing", fw.timing, Presence::kOptional, kTimings);
    l->readInt("fifo_priority", fw.fifo_priority, Presence::kOptional, 0, 99);
    l->readInt("cpu", fw.cpu, Presence::kOptional, -1, 1023);
    l->readDouble("lock_step_poll_s", fw.lock_step_poll_s, Presence::kOptional,
                  NumberCheck::leftOpen(0.0, 0.1));
    l->finish();
  }
  if (std::optional<TomlReader> s = root.table("safety", Presence::kOptional)) {
    s->readDouble("nav_timeout_s", fw.nav_timeout_s, Presence::kOptional, NumberCheck::leftOpen(0.0, 10.0));
    s->readDouble("stall_timeout_s", fw.stall_timeout_s, Presence::kOptional,
                  NumberCheck::leftOpen(0.0, 10.0));
    std::int64_t boot = fw.boot_fresh_samples;
    s->readInt("boot_fresh_samples", boot, Presence::kOptional, 0,
               app::SupervisorConfig::kMaxBootFreshSamples);
    fw.boot_fresh_samples = static_cast<std::uint32_t>(boot);
    s->readDouble("lock_step_nav_timeout_s", fw.lock_step_nav_timeout_s, Presence::kOptional,
                  NumberCheck::leftOpen(0.0, 60.0));
    s->readDouble("lock_step_stall_timeout_s", fw.lock_step_stall_timeout_s, Presence::kOptional,
                  NumberCheck::leftOpen(0.0, 60.0));
    s->finish();
  }
  if (std::optional<TomlReader> t = root.table("telemetry", Presence::kOptional)) {
    std::int64_t every = fw.telemetry_every;
    t->readInt("every", every, Presence::kOptional, 1, 1'000'000);
    fw.telemetry_every = static_cast<std::uint32_t>(every);
    std::int64_t status = fw.status_every;
    t->readInt("status_every", status, Presence::kOptional, 1, 1000);
    fw.status_every = static_cast<std::uint32_t>(status);
    t->finish();
  }
  root.finish();

  if (!fw.controller_file.empty()) {
    fw.controller_file = resolveBeside(path, fw.controller_file);
    takeNamedFile(loadController(fw.controller_file), fw.core.controller, errors, path, "firmware.controller",
                  fw.controller_file);
  }
  if (!fw.trajectory_file.empty()) {
    fw.trajectory_file = resolveBeside(path, fw.trajectory_file);
    takeNamedFile(loadTrajectory(fw.trajectory_file), fw.core.reference, errors, path, "firmware.trajectory",
                  fw.trajectory_file);
  }
  if (!fw.thrusters_file.empty()) {
    fw.thrusters_file = resolveBeside(path, fw.thrusters_file);
    ThrusterConfig tc;
    if (takeNamedFile(loadThrusters(fw.thrusters_file), tc, errors, path, "firmware.thrusters",
                      fw.thrusters_file)) {
      fw.core.thrusters = tc.layout;
      fw.core.allocation = tc.allocation;
    }
  }
  if (errors.empty()) {
    const double dt = fw.core.controller.dt_s;
    if (fw.core.reference.dt_s != dt || fw.core.allocation.dt_s != dt) {
      errors.push_back(
          {path, "firmware",
           "controller, trajectory and allocation dt_s must be equal (the loop period is one tick)"});
    }
    // The supervisor's stall bound must leave room for at least one period, or every tick would be a stall.
    if (fw.stall_timeout_s <= dt) {
      errors.push_back(
          {path, "safety.stall_timeout_s", "must be longer than the loop period (controller dt_s)"});
    }
    if (fw.nav_timeout_s <= dt) {
      errors.push_back(
          {path, "safety.nav_timeout_s", "must be longer than the loop period (controller dt_s)"});
    }
  }
  return Loaded<FirmwareConfig>::fromParts(std::move(fw), std::move(errors));
}

}  // namespace auv::config
