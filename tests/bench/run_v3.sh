#!/usr/bin/env bash
# run_v3.sh — the benchmarks that the instruction set moves, built with the x86-64-v3 preset (AVX2 + FMA,
# contraction on: CMakePresets.json, docs/benchmarks.md §5), after the default build's figures (run.sh).
# The preset gives up the same-bits-on-every-target property, so it is for measuring only: no test runs in it.
# Skipped, with a message, where the CPU lacks AVX2 or FMA. Results: build/x86-64-v3/bench-results/.
# Environment: JOBS (build jobs, 2), V3_FILTER (which benchmarks).
set -euo pipefail
if ! grep -qw avx2 /proc/cpuinfo || ! grep -qw fma /proc/cpuinfo; then
  echo "(x86-64-v3: this CPU lacks AVX2 or FMA; skipped)"
  exit 0
fi
cmake --preset x86-64-v3 >/dev/null
cmake --build build/x86-64-v3 --target CoreBench PlantBench -j "${JOBS:-2}"
out=build/x86-64-v3/bench-results
mkdir -p "$out"
for b in CoreBench PlantBench; do
  echo "== $b (x86-64-v3: AVX2 + FMA)"
  "build/x86-64-v3/tests/bench/$b" --benchmark_filter="${V3_FILTER:-NnController|Allocation|ControlCore|OfflineTick|Rk4|PeakDp}" \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/$b.json" --benchmark_out_format=json
done
