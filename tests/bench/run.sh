#!/usr/bin/env bash
# run.sh <build dir> — `make bench` (docs/benchmarks.md): every Google Benchmark program with repetitions
# (medians are the figures to quote; CoreBench prints the NN's GFLOP/s next to the measured peak), the tail
# of the control-core step (auv_core_tail: p50/p99/p99.9/max over 10⁶ steps of a saturating closed loop,
# and instructions per step under callgrind when valgrind is installed), then the interleaved loop-jitter
# benchmark (jitter/run.sh). Results go to <build dir>/bench-results/.
# Environment: CORE_TAIL_STEPS (default 1000000), CORE_TAIL_CALLGRIND=0 skips callgrind, and jitter/run.sh's
# JITTER_ROUNDS, JITTER_SECONDS, JITTER_PRIORITY, JITTER_E2E.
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

# The tail of ControlCore::step; only the step is timed, never the plant.
tail_bin=$build/tests/bench/auv_core_tail
echo "== auv_core_tail"
"$tail_bin" --steps "${CORE_TAIL_STEPS:-1000000}" --json "$out/core_tail.json"
if [ "${CORE_TAIL_CALLGRIND:-1}" != 0 ] && command -v valgrind >/dev/null; then
  # Instructions retired inside ControlCore::step (and what it calls) only: --toggle-collect.
  cg_steps=4000
  valgrind --tool=callgrind --toggle-collect='auv::core::ControlCore::step*' \
    --callgrind-out-file="$out/core_tail.callgrind" \
    "$tail_bin" --steps "$cg_steps" --warmup 0 --json "$out/core_tail_callgrind.json" \
    >/dev/null 2>"$out/core_tail_callgrind.log"
  ir=$(awk '/^(summary|totals):/ {print $2; exit}' "$out/core_tail.callgrind")
  calls=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["steps_called"])' \
    "$out/core_tail_callgrind.json")
  echo "instructions per ControlCore::step (callgrind, $calls steps over the 4 phases): $((ir / calls)), of which"
  callgrind_annotate --inclusive=yes "$out/core_tail.callgrind" 2>/dev/null | awk -v n="$calls" '
    /\?\?\?:auv::core::[A-Za-z]+::[A-Za-z]+\(/ && !/ControlCore::step\(/ {
      gsub(",", "", $1); name = $0; sub(/.*\?\?\?:/, "", name); sub(/\(.*/, "", name)
      printf "  %-44s %8d\n", name, $1 / n }' | head -8
else
  echo "(no valgrind: instructions per step not measured)"
fi
echo

# The loop-jitter benchmark (auv_jitter interleaved with cyclictest, end-to-end CAN latency).
"$(dirname "$0")/jitter/run.sh" "$build"
