// PeakFlops.hpp — the machine's double-precision peak, measured: register-resident kernels of independent
// multiply/add (or fused multiply-add) chains, so that nothing but the floating-point ports limits them.
// CoreBench reports each next to the NN step's GFLOP/s, which shows the distance between the core and the
// floor of this machine (docs/benchmarks.md §3).
//
//   kScalar      one double per instruction, mul and add apart: what the core computes with as built
//                (AUV_PORTABLE_FLOAT: scalar Eigen, -ffp-contract=off; CMakeLists.txt)
//   kBuildSimd   the widest vector the build's own flags allow (SSE2's two lanes on x86-64 without -march),
//                mul and add apart (-ffp-contract=off forbids fusing them)
//   kAvx2Fma     256-bit fused multiply-add (what -march=haswell or later would allow)
//   kAvx512Fma   512-bit fused multiply-add (what -march=skylake-avx512 or later would allow)
// The last two are compiled for their ISA through function attributes and only run when the CPU has it.
#pragma once

#include <cstdint>

namespace auv::bench {

enum class PeakKernel : std::uint8_t { kScalar, kBuildSimd, kAvx2Fma, kAvx512Fma };

/// True when this build has the kernel and this CPU can run it.
[[nodiscard]] bool peakKernelAvailable(PeakKernel kernel);

/// Run `rounds` rounds of the kernel; returns the number of double-precision flops done (a fused
/// multiply-add counts 2, a multiply or an add 1) and writes a checksum to `sink` so nothing is elided.
/// Returns 0 for an unavailable kernel. O(rounds).
[[nodiscard]] std::uint64_t runPeakKernel(PeakKernel kernel, std::uint64_t rounds, double& sink);

}  // namespace auv::bench
