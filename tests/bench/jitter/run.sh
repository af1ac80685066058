#!/usr/bin/env bash
# run.sh <build dir> [seconds] — the loop-jitter benchmark (docs/realtime-and-can.md §9, docs/benchmarks.md §1):
# auv_jitter (the firmware loop) and cyclictest (rt-tests, an empty loop) at the same interval (1 ms) and
# SCHED_FIFO priority, interleaved A B A B … for JITTER_ROUNDS rounds, so a machine that changes speed
# during the run shifts both sides of every pair instead of deciding the comparison. Every round's JSON is
# kept in <build dir>/bench-results/jitter/; compare.py reports the median over rounds, the pairwise
# ratios loop/cyclictest, the loop's step time and overruns, and draws the histograms (PNG, same folder).
# The end-to-end CAN latency runs once, on the host's vcan when it has one, otherwise inside User-Mode Linux
# (tests/hil/vcan-run) — where it is a functional figure only: UML time is not real time
# (docs/realtime-and-can.md §6). Where SCHED_FIFO is not permitted everything runs at SCHED_OTHER with a
# warning, and the figures then measure the scheduler, not the loop.
#
# Environment: JITTER_ROUNDS (default 5), JITTER_SECONDS (each run, default 4; the 2nd argument wins),
# JITTER_PRIORITY (default 80), JITTER_E2E=0 skips the end-to-end run.
set -euo pipefail
build=${1:-build/release}
seconds=${2:-${JITTER_SECONDS:-4}}
rounds=${JITTER_ROUNDS:-5}
priority=${JITTER_PRIORITY:-80}
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=$build/bench-results/jitter
mkdir -p "$out"
rm -f "$out"/round_*.json "$out"/cyclictest.err "$out"/e2e*.json "$out"/e2e.backend "$out"/*.png
jitter=$build/tests/bench/auv_jitter
loops=$((seconds * 1000))

lock=(-m)
cyc_policy=(-p"$priority")
if [ "$priority" -gt 0 ] && ! chrt -f "$priority" true 2>/dev/null; then
  echo "warning: SCHED_FIFO $priority is not permitted here (needs CAP_SYS_NICE or an rtprio limit):" \
       "running at SCHED_OTHER; the figures measure the scheduler, not the loop" >&2
  priority=0
fi
if [ "$priority" -eq 0 ]; then
  policy="SCHED_OTHER"
  lock=()  # mlockall may be refused as well; cyclictest would stop on it
  cyc_policy=(--policy=other -p0)  # cyclictest takes a bare -p0 for its default FIFO priority
else
  policy="SCHED_FIFO $priority"
fi

echo "== jitter: $rounds rounds of (auv_jitter loop ${seconds} s, cyclictest ${seconds} s) at 1 kHz, $policy"
for ((i = 1; i <= rounds; i++)); do
  echo "-- round $i/$rounds: auv_jitter"
  "$jitter" --seconds "$seconds" -p "$priority" -i 1000 --json "$out/round_${i}" | sed 's/^/   /'
  echo "-- round $i/$rounds: cyclictest"
  if ! cyclictest "${lock[@]}" -q -t1 "${cyc_policy[@]}" -i1000 -l "$loops" -h 10000 --histfile=/dev/null \
      --json="$out/round_${i}_cyclictest.json" >/dev/null 2>"$out/cyclictest.err"; then
    # rt-tests 2.x sets a scheduling policy even for --policy=other and stops when that is refused.
    echo "warning: cyclictest failed ($(head -1 "$out/cyclictest.err")): round $i has the loop only" >&2
    rm -f "$out/round_${i}_cyclictest.json"
  fi
done

if [ "${JITTER_E2E:-1}" != 0 ]; then
  echo "== jitter: end-to-end NavState -> ThrusterCmd over vcan (${seconds} s, once)"
  if "$root/tests/hil/vcan-run" --timeout $((seconds * 3 + 60)) -- bash -c \
      "\"$jitter\" --seconds $seconds -p $priority -i 1000 --json \"$out/e2e\" --e2e \"\$AUV_CAN_IF\" && echo \$AUV_HIL_BACKEND > \"$out/e2e.backend\""; then
    echo "(vcan backend: $(cat "$out/e2e.backend"); 'uml' figures are functional only)"
  else
    echo "warning: no end-to-end run (tests/hil/vcan-run failed)" >&2
  fi
fi
echo
/usr/bin/python3 "$root/tests/bench/jitter/compare.py" "$out"
