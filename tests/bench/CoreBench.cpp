// CoreBench.cpp — cost of one control period on this machine: NN step (forward + update), allocation for
// 8 thrusters (free and saturated), and the whole core step. Run: `make bench` (never a test assertion).
#include <benchmark/benchmark.h>

#include <cmath>

#include "TestLayouts.hpp"
#include "allocation/AllocationTestLayouts.hpp"
#include "core/ControlCore.hpp"
#include "core/allocation/ThrustCurve.hpp"

namespace auv::core {
namespace {

Measurement measurementAt(std::uint64_t tick) {
  const Scalar t = static_cast<Scalar>(tick) * 1e-3;
  Measurement m;
  m.eta << 0.2 * std::sin(t), 0.1 * std::cos(t), 0.05, 0.01, -0.02, 0.3 * std::sin(0.5 * t);
  m.nu << 0.1, 0.0, 0.01, 0.0, 0.001, 0.05;
  return m;
}

CoreParams benchParams() {
  CoreParams p{};
  p.reference.mode = ReferenceMode::kSquareWave;
  p.reference.square.amplitude << 1.0, 0.5, 0.3, 0.05, 0.05, 0.2;
  p.reference.square.period_s << 8.0, 10.0, 6.0, 5.0, 7.0, 9.0;
  p.controller.kv = Vector6::Constant(30.0);
  p.controller.init_v_range = 0.1;
  p.thrusters = test::eightThrusterLayout(40.0, 32.0, 0.0);
  return p;
}

void controllerBench(benchmark::State& state, ControllerMode mode) {
  NnControllerParams p = benchParams().controller;
  p.mode = mode;
  NnController c;
  c.init(p);
  ReferenceSample ref;
  ref.eta_d << 1.0, 0.5, 0.2, 0.0, 0.0, 0.3;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    const ControllerOutput out = c.step(ref, measurementAt(tick++));
    benchmark::DoNotOptimize(out.tau_body.data());
  }
}
void BM_NnControllerStep(benchmark::State& state) {
  controllerBench(state, ControllerMode::kNn);
}
void BM_NnControllerStepPdOnly(benchmark::State& state) {
  controllerBench(state, ControllerMode::kPd);
}
BENCHMARK(BM_NnControllerStep);
BENCHMARK(BM_NnControllerStepPdOnly);

void allocationBench(benchmark::State& state, Scalar scale,
                     const ThrusterLayout& layout = test::eightThrusterLayout(40.0, 32.0, 0.0)) {
  ControlAllocator a;
  if (!a.init(layout, AllocationParams{})) {
    state.SkipWithError("layout rejected");
    return;
  }
  Vector6 tau;
  tau << 20.0, -10.0, 15.0, 1.0, -0.5, 2.0;
  tau *= scale;
  Scalar k = 0.0;
  for (auto _ : state) {
    k += 1e-4;
    const AllocationResult r = a.allocate(tau * (1.0 + 0.01 * std::sin(k)));
    benchmark::DoNotOptimize(r.command.data());
  }
}
void BM_Allocation8Feasible(benchmark::State& state) {
  allocationBench(state, 1.0);
}
void BM_Allocation8Saturated(benchmark::State& state) {
  allocationBench(state, 8.0);
}
BENCHMARK(BM_Allocation8Feasible);
BENCHMARK(BM_Allocation8Saturated);
// Same wrenches on the BlueROV2 Heavy with T200 curves (the command inverse is not closed-form there).
void BM_Allocation8T200Feasible(benchmark::State& state) {
  allocationBench(state, 1.0, test::blueRov2Heavy());
}
void BM_Allocation8T200Saturated(benchmark::State& state) {
  allocationBench(state, 8.0, test::blueRov2Heavy());
}
BENCHMARK(BM_Allocation8T200Feasible);
BENCHMARK(BM_Allocation8T200Saturated);

// One T200 thrust → command inverse, thrust swept over the whole forward/reverse range.
void BM_ThrustToCommandT200(benchmark::State& state) {
  const ThrusterParams p = test::blueRov2Heavy().thrusters[0];
  Scalar k = 0.0;
  for (auto _ : state) {
    k += 1e-3;
    Scalar c = thrustToCommand(p, 45.0 * std::sin(k));
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ThrustToCommandT200);

void BM_ControlCoreStep(benchmark::State& state) {
  ControlCore core;
  if (!core.init(benchParams(), Vector6::Zero())) {
    state.SkipWithError("init failed");
    return;
  }
  std::uint64_t tick = 0;
  for (auto _ : state) {
    const CoreOutput& out = core.step(measurementAt(tick), tick);
    ++tick;
    benchmark::DoNotOptimize(out.allocation.command.data());
  }
}
BENCHMARK(BM_ControlCoreStep);

}  // namespace
}  // namespace auv::core

BENCHMARK_MAIN();
