#!/usr/bin/env bash
# run.sh <build dir> — `make bench`: every Google Benchmark program with repetitions; medians are the figures
# to quote. Results also go to <build dir>/bench/*.json.
set -euo pipefail
build=${1:-build/release}
out=$build/bench-results
mkdir -p "$out"
for b in "$build"/tests/bench/*Bench; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  echo "== $name"
  "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
       --benchmark_out="$out/$name.json" --benchmark_out_format=json
done

# The loop-jitter benchmark (auv_jitter next to cyclictest, end-to-end CAN latency).
"$(dirname "$0")/jitter/run.sh" "$build"
