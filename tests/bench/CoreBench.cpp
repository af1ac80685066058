// CoreBench.cpp — cost of one control period on this machine: NN step (forward + update), allocation for
// 8 thrusters (free and saturated), and the whole core step; the NN step's GFLOP/s next to the machine's
// double-precision peak measured in the same run (PeakFlops.hpp). Run: `make bench` (never a test
// assertion). These are medians of many steps; the tail of the core step is auv_core_tail's
// (docs/benchmarks.md §2).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "PeakFlops.hpp"
#include "TestLayouts.hpp"
#include "allocation/AllocationTestLayouts.hpp"
#include "core/ControlCore.hpp"
#include "core/allocation/ThrustCurve.hpp"
#include "core/nn/NnParams.hpp"

namespace auv::core {
namespace {

// Floating-point operations of one NN-mode NnController::step (firmware/core/nn/NnController.cpp), counted
// from the dimensions: n̄ = kNnInputsBar = 31 inputs incl. bias, N_h = kNnHidden = 60, N̄_h = 61 incl. bias,
// m = kDof = 6. A dot product of length n is n multiplies + (n − 1) adds = 2n − 1; a multiply-add is 2.
// The logistic's exp is the core's own arithmetic (firmware/core/nn/PortableExp.hpp) and is counted; sin/cos
// (6), remainder (2) and sqrt (4) are not, so GFLOP/s is a lower bound of the work.
constexpr std::int64_t dotFlops(std::int64_t n) {
  return 2 * n - 1;
}
constexpr std::int64_t kXb = kNnInputsBar;  // n̄ = 31
constexpr std::int64_t kH = kNnHidden;      // N_h = 60
constexpr std::int64_t kHb = kNnHiddenBar;  // N̄_h = 61
constexpr std::int64_t kM = kDof;           // m = 6
// One logistic σ = 1/(1 + exp(−z)): negate 1; n = round(x/ln 2) 3; r = x − n·ln 2 (two parts) 4; the
// degree-13 Horner polynomial 26; ·2ⁿ 1; 1 + e and the division 2.
constexpr std::int64_t kLogisticFlops = 1 + 3 + 4 + 26 + 1 + 2;  // 37
constexpr std::int64_t kNnForwardFlops = 30  // J(η): the 3×3 rotation (~22) and the Euler-rate transform (~8)
                                         + kM * dotFlops(kM)  // η̇ = J(η)ν, 6×6 product: 66
                                         + 4 * kM  // e = ηd − η, ė = η̇d − η̇, r = ė + Λ⊙e: 24
                                         + (kXb - 1)            // x ⊙ input_scale: 30
                                         + kH * dotFlops(kXb)   // z = V̂ᵀx̄: 60·61 = 3 660
                                         + kH * kLogisticFlops  // σ(z): 2 220
                                         + kM * dotFlops(kHb)   // f̂ = Ŵᵀσ̄: 6·121 = 726
                                         + 3       // Kz(‖Ẑ‖_F + Z_B) from the cached squared norms
                                         + 5 * kM  // τ_η = s ⊙ (f̂ + Kv⊙r + k·r): 30
                                         + kM * dotFlops(kM)  // τ = Jᵀτ_η: 66
                                         + kM;        // nn_output = s ⊙ f̂: 6      → forward 6 861
constexpr std::int64_t kNnUpdateFlops = dotFlops(kM)  // ‖r‖: 11
                                        + 8  // dt·f, dt·g, the two e-modification factors 1 − dt·κ·f·‖r‖
                                        + kHb * dotFlops(kM)  // Ŵr, all 61 rows: 671
                                        + 7 * kH  // σ′ = σ(1−σ), a = dt·f(σ − σ′z), b = dt·g·σ′⊙(Ŵr): 420
                                        // The updated norms from the identities (no pass over the weights):
                                        + 2              // k·‖Ŵ‖, k·‖V̂‖
                                        + (3 * kHb - 1)  // Σ(aᵢ‖r‖)²: 182
                                        + dotFlops(kHb)  // aᵀ(Ŵr): 121
                                        + dotFlops(kH)   // bᵀz: 119
                                        + dotFlops(kXb)  // ‖x̄‖²: 61
                                        + dotFlops(kH)   // ‖b‖²: 119
                                        + 11             // the two sums of three terms
                                        + 1  // ‖Ŵ⁺‖² + ‖V̂⁺‖² (the finiteness guard)
                                        + 3 * kHb * kM  // Ŵ⁺ = keep·Ŵ + a rᵀ: 1 098
                                        + 3 * kXb * kH;  // V̂⁺ = keep·V̂ + x̄ bᵀ: 5 580  → update 8 404
constexpr std::int64_t kNnStepFlops = kNnForwardFlops + kNnUpdateFlops;  // 15 265
static_assert(kNnStepFlops == 15'265, "recount the flops when the NN dimensions or the step change");

/// Google Benchmark prints this as FLOPS=…/s (a rate over the CPU time of the loop).
benchmark::Counter flopRate(const benchmark::State& state, std::int64_t flops_per_iteration) {
  return benchmark::Counter(
      static_cast<double>(flops_per_iteration) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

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
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
    const ControllerOutput out = c.step(ref, measurementAt(tick++));
    benchmark::DoNotOptimize(out.tau_body.data());
  }
  if (mode == ControllerMode::kNn) {
    state.counters["FLOPS"] = flopRate(state, kNnStepFlops);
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
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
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
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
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
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
    const CoreOutput& out = core.step(measurementAt(tick), tick);
    ++tick;
    benchmark::DoNotOptimize(out.allocation.command.data());
  }
}
BENCHMARK(BM_ControlCoreStep);

// The floor: the machine's double-precision peak in this run (PeakFlops.hpp). BM_PeakDp/scalar is what the
// core as built can reach (scalar Eigen, no FMA); build_simd the build's own vector width; avx2_fma and
// avx512_fma what -march flags would allow (skipped where the CPU lacks them).
void BM_PeakDp(benchmark::State& state, bench::PeakKernel kernel) {
  if (!bench::peakKernelAvailable(kernel)) {
    state.SkipWithError("not supported by this CPU or build");
    return;
  }
  constexpr std::uint64_t kRounds = 10'000U;
  std::uint64_t flops = 0U;
  double sink = 0.0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop variable of Google Benchmark
    flops += bench::runPeakKernel(kernel, kRounds, sink);
    benchmark::DoNotOptimize(sink);
  }
  state.counters["FLOPS"] = benchmark::Counter(static_cast<double>(flops), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PeakDp, scalar, bench::PeakKernel::kScalar);
BENCHMARK_CAPTURE(BM_PeakDp, build_simd, bench::PeakKernel::kBuildSimd);
BENCHMARK_CAPTURE(BM_PeakDp, avx2_fma, bench::PeakKernel::kAvx2Fma);
BENCHMARK_CAPTURE(BM_PeakDp, avx512_fma, bench::PeakKernel::kAvx512Fma);

}  // namespace
}  // namespace auv::core

BENCHMARK_MAIN();
