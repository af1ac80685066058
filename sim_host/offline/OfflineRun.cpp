// OfflineRun.cpp — see OfflineRun.hpp.
#include "sim_host/offline/OfflineRun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "app/ControllerNode.hpp"
#include "app/EscStack.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "sim_host/offline/ComputedTorque.hpp"
#include "sim_host/offline/PlantCsv.hpp"
#include "sim_host/offline/SimNode.hpp"
#include "telemetry/TelemetryCsv.hpp"

namespace auv::sim {

namespace {
std::uint32_t rejects(const protocol::RxCounters& c) {
  return c.bad_length + c.bad_crc + c.counter_jump + c.out_of_range + c.unknown_id;
}
}  // namespace

OfflineTick offlineTick(hal::InProcessBus& bus, SimNode& sim, app::ControllerNode& node, std::uint64_t k,
                        std::uint64_t now_ns) {
  bus.setTimeNs(now_ns);
  sim.publish(k);
  const app::NodeTelemetry& tel = node.tick(now_ns, app::LoopTiming{});
  const bool answered = sim.receive(k);
  sim.advance(k);
  return OfflineTick{tel, answered};
}

OfflineRunResult runOffline(const Scenario& scenario, ControllerKind kind, const std::string& csv_path) {
  OfflineOutputs out;
  out.combined_csv = csv_path;
  return runOffline(scenario, kind, out);
}

OfflineRunResult runOffline(const Scenario& scenario, ControllerKind kind, const OfflineOutputs& out) {
  OfflineRunResult result;
  const std::unique_ptr<PlantModel> plant =
      scenario.vehicle == VehicleKind::kNpsAuv ? makeNpsAuvPlant(scenario.variant) : makeBlueRov2HeavyPlant();
  hal::InProcessBus bus;
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  if (!bus.attach(fw_port) || !bus.attach(sim_port)) {
    result.error = "in-process bus refused a port";
    return result;
  }

  SimNode sim(scenario, *plant, sim_port);

  // The law starts at the firmware's rest pose, as in auv_fw; the node resets it at the measured pose
  // when it arms. Every controller is the control core; computed torque gets the exact plant as its model.
  core::CoreParams params = scenario.core;
  params.controller.mode = kind == ControllerKind::kNn   ? core::ControllerMode::kNn
                           : kind == ControllerKind::kPd ? core::ControllerMode::kPd
                                                         : core::ControllerMode::kComputedTorque;
  const PlantCtModel ct_model(*plant, sim.current());
  const auto law = std::make_unique<app::CoreControlLaw>();
  if (!law->init(params, scenario.firmware.initial_eta, &ct_model)) {
    result.error = "thruster layout rejected by the allocator";
    return result;
  }
  app::EscStack esc(scenario.firmware.esc, scenario.core.thrusters.count, true);
  app::ControllerNode node(fw_port, *law, esc.output(),
                           scenario.firmware.nodeConfig(config::LoopTiming::kLockStep), esc.health());

  const double dt = scenario.dt();
  const int n = scenario.core.thrusters.count;
  RunRecorder rec(out.combined_csv, scenario.core.thrusters, dt, scenario.transient_s, scenario.duration_s,
                  scenario.csv_period_s);
  rec.setWindow(out.window_s, scenario.duration_s);
  if (!rec.ok()) {
    result.error = "cannot write " + out.combined_csv;
    return result;
  }
  std::unique_ptr<telemetry::TelemetryCsv> fw_csv;
  if (!out.fw_csv.empty()) {
    fw_csv =
        std::make_unique<telemetry::TelemetryCsv>(out.fw_csv, n, dt, scenario.firmware.telemetry_every, true);
    if (!fw_csv->ok()) {
      result.error = "cannot write " + out.fw_csv;
      return result;
    }
  }
  PlantCsv plant_csv(out.plant_csv, sim.thrusterCount(), dt, scenario.firmware.telemetry_every);
  if (!plant_csv.ok()) {
    result.error = "cannot write " + out.plant_csv;
    return result;
  }

  const auto ticks = static_cast<std::uint64_t>(std::llround(scenario.duration_s / dt));
  const core::CoreOutput idle{};
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t ticks_run = ticks;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const auto now_ns = static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * dt * 1e9));
    const OfflineTick t = offlineTick(bus, sim, node, k, now_ns);
    const app::NodeTelemetry& tel = t.node;
    if (fw_csv) {
      fw_csv->add(tel);
    }
    plant_csv.add(k, sim.eta(), sim.nu(), sim.thrusts(), sim.lastCommand());
    rec.add(k, tel.stepped ? tel.output : idle, sim.eta(), sim.nu(), sim.thrusts(), tel.measurement.eta);
    result.unanswered_ticks += t.answered ? 0U : 1U;
    result.node_fault_ticks += tel.state == app::SupervisorState::kFault ? 1U : 0U;
    if (tel.stepped) {
      ++result.law_steps;
      result.first_step_tick = std::min(result.first_step_tick, k);
    } else if (result.first_step_tick == OfflineRunResult::kNever) {
      result.max_abs_cmd_before_arm =
          std::max({result.max_abs_cmd_before_arm, tel.command.cwiseAbs().maxCoeff(),
                    sim.lastCommand().cwiseAbs().maxCoeff()});
    }
    if (sim.divergence().diverged()) {
      result.divergence = sim.divergence();  // a result, not an error: stop here and report it
      ticks_run = k + 1U;
      break;
    }
  }
  const auto stop = std::chrono::steady_clock::now();

  result.metrics = rec.finish();
  if (fw_csv) {
    if (!fw_csv->close()) {
      result.error = "write failed: " + out.fw_csv;
      return result;
    }
  }
  result.plant_rows = plant_csv.rows();
  if (!plant_csv.close()) {
    result.error = "write failed: " + out.plant_csv;
    return result;
  }
  result.ticks = ticks_run;
  result.wall_s = std::chrono::duration<double>(stop - start).count();
  result.realtime_factor = result.wall_s > 0.0 ? static_cast<double>(ticks_run) * dt / result.wall_s : 0.0;
  result.nav_rejects = rejects(node.navCounters());
  result.cmd_rejects = rejects(sim.commandCounters());
  result.nav_out_of_range_sent = sim.stats().nav_out_of_range;
  result.final_state = node.last().state;
  result.ok = true;
  return result;
}

}  // namespace auv::sim
