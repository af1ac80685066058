#!/usr/bin/env bash
# run.sh <build dir> [seconds] — the loop-jitter benchmark (docs/realtime-and-can.md §9): auv_jitter and
# cyclictest (rt-tests) at the same interval (1 ms) and SCHED_FIFO priority (80), one after the other in the
# same run, then the table.
# The end-to-end CAN latency runs on the host's vcan when it has one, otherwise inside User-Mode Linux
# (tests/hil/vcan-run) — where it is a functional figure only: UML time is not real time
# (docs/realtime-and-can.md §6).
set -euo pipefail
build=${1:-build/release}
seconds=${2:-${JITTER_SECONDS:-10}}
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=$build/bench-results
mkdir -p "$out"
jitter=$build/tests/bench/auv_jitter
loops=$((seconds * 1000))

echo "== jitter: auv_jitter loop, ${seconds} s at 1 kHz, SCHED_FIFO 80"
"$jitter" --seconds "$seconds" -p 80 -i 1000 --json "$out/jitter"
echo "== jitter: cyclictest, same interval and priority"
cyclictest -m -q -t1 -p80 -i1000 -l "$loops" -h 10000 --histfile=/dev/null --json="$out/cyclictest.json" >/dev/null
e2e=()
echo "== jitter: end-to-end NavState -> ThrusterCmd over vcan"
if "$root/tests/hil/vcan-run" --timeout $((seconds * 3 + 60)) -- bash -c \
    "\"$jitter\" --seconds $seconds -p 80 -i 1000 --json \"$out/jitter_vcan\" --e2e \"\$AUV_CAN_IF\" && echo backend=\$AUV_HIL_BACKEND > \"$out/jitter_vcan.backend\""; then
  e2e=("$out/jitter_vcan_e2e.json")
  echo "(vcan backend: $(cat "$out/jitter_vcan.backend"); 'uml' figures are functional only)"
fi
echo
/usr/bin/python3 "$root/tests/bench/jitter/compare.py" "$out/jitter_loop.json" "$out/cyclictest.json" "${e2e[@]}"
