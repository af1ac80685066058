// PlantBench.cpp — the simulator's share of an offline tick: NPS AUV II and BlueROV2 Heavy ν̇ evaluations,
// one RK4 plant step (4 evaluations), and one whole closed-loop tick (sim publish → CAN codec → controller
// node → core → CAN codec → thrusters → RK4), from which the real-time factor follows (1 ms / tick time).
#include <benchmark/benchmark.h>

#include <memory>

#include "app/ControllerNode.hpp"
#include "hal/inproc/InProcessBus.hpp"
#include "hal/inproc/InProcessPort.hpp"
#include "sim_host/offline/OfflineRun.hpp"
#include "sim_host/offline/Scenario.hpp"
#include "sim_host/offline/SimNode.hpp"
#include "sim_host/plant/Rk4.hpp"

namespace auv::sim {
namespace {

core::Vector6 etaSample() {
  return (core::Vector6() << 1.0, -2.0, 3.0, 0.05, -0.03, 0.4).finished();
}
core::Vector6 nuSample() {
  return (core::Vector6() << 0.5, 0.05, -0.02, 0.01, 0.02, -0.03).finished();
}

void nuDotBench(benchmark::State& state, const PlantModel& plant) {
  const core::Vector6 eta = etaSample();
  core::Vector6 nu = nuSample();
  const core::Vector6 tau = (core::Vector6() << 100.0, 20.0, -50.0, 5.0, 10.0, -8.0).finished();
  CurrentSample c;
  c.mss = NpsCurrent{0.2, 0.7, 0.0};
  c.ned_m_s << 0.15, 0.13, 0.0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
    const core::Vector6 d = plant.nuDot(eta, nu, tau, c);
    benchmark::DoNotOptimize(d.data());
    nu[0] += 1e-12;
  }
}
void BM_NpsAuvNuDot(benchmark::State& s) {
  nuDotBench(s, *makeNpsAuvPlant(NpsVariant::kCorrected));
}
void BM_BlueRov2NuDot(benchmark::State& s) {
  nuDotBench(s, *makeBlueRov2HeavyPlant());
}
BENCHMARK(BM_NpsAuvNuDot);
BENCHMARK(BM_BlueRov2NuDot);

void BM_NpsAuvRk4Step1ms(benchmark::State& state) {
  const std::unique_ptr<PlantModel> plant = makeNpsAuvPlant(NpsVariant::kCorrected);
  State12 x;
  x << etaSample(), nuSample();
  const core::Vector6 tau = (core::Vector6() << 100.0, 20.0, -50.0, 5.0, 10.0, -8.0).finished();
  const CurrentSample c{};
  // The stage as SimNode::advance evaluates it: [η̇; ν̇] in one call.
  const auto f = [&](double, const State12& xs) -> State12 { return plant->derivative(xs, tau, c); };
  double t = 0.0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
    x = rk4Step(f, t, x, 1e-3);
    t += 1e-3;
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_NpsAuvRk4Step1ms);

/// One offline tick of the paper scenario (NN controller), everything as auv_offline runs it.
void BM_OfflineTickNpsPaperNn(benchmark::State& state) {
  config::Loaded<Scenario> l = loadScenario(std::string(AUV_CONFIG_DIR) + "/scenarios/npsauv_paper.toml");
  if (!l.ok()) {
    state.SkipWithError("scenario rejected");
    return;
  }
  const Scenario& sc = *l.value;
  const std::unique_ptr<PlantModel> plant = makeNpsAuvPlant(sc.variant);
  hal::InProcessBus bus;
  hal::InProcessPort fw_port;
  hal::InProcessPort sim_port;
  if (!bus.attach(fw_port) || !bus.attach(sim_port)) {
    state.SkipWithError("bus");
    return;
  }
  SimNode sim(sc, *plant, sim_port);
  app::CoreControlLaw law;
  if (!law.init(sc.core, sc.firmware.initial_eta)) {
    state.SkipWithError("core init");
    return;
  }
  app::ControllerNode node(fw_port, law, sc.firmware.nodeConfig(config::LoopTiming::kLockStep));
  // Boot and arm outside the timed loop (the scenario's operator arms at its arm tick), so every timed
  // tick is an armed one with a law step.
  std::uint64_t k = 0;
  for (; k <= sc.armTick(); ++k) {
    static_cast<void>(offlineTick(bus, sim, node, k, k * 1'000'000U));
  }
  if (!node.last().stepped) {
    state.SkipWithError("the node did not arm");
    return;
  }
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
    const std::uint64_t now_ns = k * 1'000'000U;
    const OfflineTick t = offlineTick(bus, sim, node, k, now_ns);
    benchmark::DoNotOptimize(&t.node);
    ++k;
  }
  state.counters["realtime_x"] =
      benchmark::Counter(1e-3 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OfflineTickNpsPaperNn);

}  // namespace
}  // namespace auv::sim

BENCHMARK_MAIN();
