// OfflineRun.cpp — see OfflineRun.hpp.
#include "sim_host/offline/OfflineRun.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "sim_host/offline/CtControlLaw.hpp"
#include "sim_host/offline/SimNode.hpp"

namespace auv::sim {

namespace {
std::uint32_t rejects(const protocol::RxCounters& c) {
  return c.bad_length + c.bad_crc + c.counter_jump + c.out_of_range + c.unknown_id;
}
}  // namespace

const core::CoreOutput* offlineTick(hal::InProcessBus& bus, SimNode& sim, app::ControllerNode& node,
                                    std::uint64_t k, std::uint64_t now_ns) {
  bus.setTimeNs(now_ns);
  sim.publish(k);
  const core::CoreOutput* out = node.service(now_ns);
  sim.receive(k);
  sim.advance(k);
  return out;
}

OfflineRunResult runOffline(const Scenario& scenario, ControllerKind kind, const std::string& csv_path) {
  OfflineRunResult result;
  const std::unique_ptr<PlantModel> plant = scenario.vehicle == VehicleKind::kNpsAuv
                                                ? makeNpsAuvPlant(scenario.variant)
                                                : makeBlueRov2HeavyPlant();
  hal::InProcessBus bus;
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  if (!bus.attach(fw_port) || !bus.attach(sim_port)) {
    result.error = "in-process bus refused a port";
    return result;
  }

  SimNode sim(scenario, *plant, sim_port);

  core::CoreParams params = scenario.core;
  std::unique_ptr<app::ControlLaw> law;
  if (kind == ControllerKind::kCt) {
    auto ct = std::make_unique<CtControlLaw>(*plant, sim.current());
    if (!ct->init(params, scenario.initial_eta)) {
      result.error = "thruster layout rejected by the allocator";
      return result;
    }
    law = std::move(ct);
  } else {
    params.controller.mode = kind == ControllerKind::kNn ? core::ControllerMode::kNn : core::ControllerMode::kPd;
    auto core_law = std::make_unique<app::CoreControlLaw>();
    if (!core_law->init(params, scenario.initial_eta)) {
      result.error = "thruster layout rejected by the allocator";
      return result;
    }
    law = std::move(core_law);
  }
  const auto nav_timeout_ns = static_cast<std::uint64_t>(scenario.nav_timeout_s * 1e9);
  app::ControllerNode node(fw_port, *law, nav_timeout_ns);

  RunRecorder rec(csv_path, scenario.core.thrusters.count, scenario.core.controller.dt_s, scenario.transient_s,
                  scenario.duration_s, scenario.csv_period_s);
  if (!rec.ok()) {
    result.error = "cannot write " + csv_path;
    return result;
  }

  const double dt = scenario.core.controller.dt_s;
  const auto ticks = static_cast<std::uint64_t>(std::llround(scenario.duration_s / dt));
  const core::CoreOutput idle{};
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const auto now_ns = static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * dt * 1e9));
    const core::CoreOutput* out = offlineTick(bus, sim, node, k, now_ns);
    rec.add(k, out != nullptr ? *out : idle, sim.eta(), sim.nu(), sim.thrusts());
  }
  const auto stop = std::chrono::steady_clock::now();

  result.metrics = rec.finish();
  result.ticks = ticks;
  result.wall_s = std::chrono::duration<double>(stop - start).count();
  result.realtime_factor = result.wall_s > 0.0 ? scenario.duration_s / result.wall_s : 0.0;
  result.nav_rejects = rejects(node.navCounters());
  result.cmd_rejects = rejects(sim.commandCounters());
  result.ok = true;
  return result;
}

}  // namespace auv::sim
