// PeakFlops.cpp — see PeakFlops.hpp. Each kernel keeps its chains in registers: a chain is one accumulator
// updated every round, the chains are independent, and there are more of them than the floating-point
// pipelines hold in flight (latency 4 cycles × 2 ports = 8 on current x86 cores), so the ports, not the
// dependencies, set the rate. The multipliers stay within (1 − 1e-10, 1]: nothing over- or underflows.
#include "PeakFlops.hpp"

#include <array>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace auv::bench {
namespace {

constexpr double kMul = 0.9999999999;  // a chain multiplied by it for 10⁹ rounds keeps 90 % of its value
constexpr double kAdd = 1e-10;         // fixed point of x ← kMul·x + kAdd is 1.0

/// kChains multiply chains and kChains add chains of type V (double or a GCC vector of kLanes doubles).
/// mul and add apart: the build has -ffp-contract=off, so this is all the code it compiles can do.
template <typename V, int kLanes>
std::uint64_t mulAddChains(std::uint64_t rounds, double& sink) {
  constexpr int kChains = 6;  // 6 + 6 = 12 registers + 2 constants: fits SSE2's 16
  std::array<V, kChains> p{};
  std::array<V, kChains> s{};
  const V m = V{} + kMul;
  const V a = V{} + kAdd;
  for (int i = 0; i < kChains; ++i) {
    p[static_cast<std::size_t>(i)] = V{} + 1.0;
  }
  for (std::uint64_t r = 0; r < rounds; ++r) {
    for (std::size_t i = 0; i < kChains; ++i) {
      p[i] *= m;
      s[i] += a;
    }
  }
  V total = V{};
  for (std::size_t i = 0; i < kChains; ++i) {
    total += p[i] + s[i];
  }
  if constexpr (kLanes == 1) {
    sink = total;
  } else {
    sink = total[0];
  }
  return rounds * static_cast<std::uint64_t>(2 * kChains * kLanes);
}

#if defined(__AVX512F__)
constexpr int kBuildBytes = 64;
#elif defined(__AVX__)
constexpr int kBuildBytes = 32;
#else
constexpr int kBuildBytes = 16;  // SSE2 (x86-64 baseline), NEON; lowered to scalar where there is none
#endif
using BuildVector = double __attribute__((vector_size(kBuildBytes)));
constexpr int kBuildLanes = kBuildBytes / static_cast<int>(sizeof(double));

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) std::uint64_t fma256(std::uint64_t rounds, double& sink) {
  constexpr std::size_t kChains = 10;  // > 8 in flight
  __m256d acc[kChains];  // NOLINT: a std::array drops the vector type's attributes (GCC -Wignored-attributes)
  const __m256d m = _mm256_set1_pd(kMul);
  const __m256d a = _mm256_set1_pd(kAdd);
  for (__m256d& x : acc) {
    x = _mm256_set1_pd(1.0);
  }
  for (std::uint64_t r = 0; r < rounds; ++r) {
    for (__m256d& x : acc) {
      x = _mm256_fmadd_pd(x, m, a);
    }
  }
  __m256d total = _mm256_setzero_pd();
  for (const __m256d& x : acc) {
    total = _mm256_add_pd(total, x);
  }
  std::array<double, 4> lanes{};
  _mm256_storeu_pd(lanes.data(), total);
  sink = lanes[0];
  return rounds * kChains * 4U * 2U;  // 4 lanes, FMA = 2 flops
}

__attribute__((target("avx512f"))) std::uint64_t fma512(std::uint64_t rounds, double& sink) {
  constexpr std::size_t kChains = 12;  // > 8 in flight, 14 of 32 registers
  __m512d acc[kChains];                // NOLINT: as in fma256
  const __m512d m = _mm512_set1_pd(kMul);
  const __m512d a = _mm512_set1_pd(kAdd);
  for (__m512d& x : acc) {
    x = _mm512_set1_pd(1.0);
  }
  for (std::uint64_t r = 0; r < rounds; ++r) {
    for (__m512d& x : acc) {
      x = _mm512_fmadd_pd(x, m, a);
    }
  }
  __m512d total = _mm512_setzero_pd();
  for (const __m512d& x : acc) {
    total = _mm512_add_pd(total, x);
  }
  std::array<double, 8> lanes{};
  _mm512_storeu_pd(lanes.data(), total);
  sink = lanes[0];
  return rounds * kChains * 8U * 2U;  // 8 lanes, FMA = 2 flops
}
#endif

}  // namespace

bool peakKernelAvailable(PeakKernel kernel) {
  switch (kernel) {
    case PeakKernel::kScalar:
    case PeakKernel::kBuildSimd:
      return true;
#if defined(__x86_64__)
    case PeakKernel::kAvx2Fma:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case PeakKernel::kAvx512Fma:
      return __builtin_cpu_supports("avx512f");
#endif
    default:
      return false;
  }
}

std::uint64_t runPeakKernel(PeakKernel kernel, std::uint64_t rounds, double& sink) {
  if (!peakKernelAvailable(kernel)) {
    return 0U;
  }
  switch (kernel) {
    case PeakKernel::kScalar:
      return mulAddChains<double, 1>(rounds, sink);
    case PeakKernel::kBuildSimd:
      return mulAddChains<BuildVector, kBuildLanes>(rounds, sink);
#if defined(__x86_64__)
    case PeakKernel::kAvx2Fma:
      return fma256(rounds, sink);
    case PeakKernel::kAvx512Fma:
      return fma512(rounds, sink);
#endif
    default:
      return 0U;
  }
}

}  // namespace auv::bench
