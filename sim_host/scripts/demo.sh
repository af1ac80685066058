#!/usr/bin/env bash
# demo.sh <build dir> — `make demo`: the paper's experiment (config/scenarios/npsauv_paper.toml)
#   1. offline: nn / pd / ct in one process each (every signal through the CAN codec, in-process bus);
#   2. over CAN: auv_sim and auv_fw as separate processes in lock-step on vcan — the host's when it has one,
#      otherwise inside User-Mode Linux (tests/hil/vcan-run) — the NN controller as it would be flashed;
#   3. the CAN run compared byte for byte with the offline nn run, the metrics table, the paper's figures.
# DEMO_SCENARIO, DEMO_OUT and DEMO_DURATION_S (shorter runs) override the defaults.
set -euo pipefail
build=${1:-build/release}
root=$(cd "$(dirname "$0")/../.." && pwd)
scenario=${DEMO_SCENARIO:-$root/config/scenarios/npsauv_paper.toml}
name=$(basename "$scenario" .toml)
out=${DEMO_OUT:-$root/out/$name}
duration=${DEMO_DURATION_S:-}
rm -rf "$out/offline" "$out/can"
mkdir -p "$out"

# The firmware file the scenario names ([scenario] firmware = "...", relative to the scenario).
fw_rel=$(sed -n 's/^firmware *= *"\([^"]*\)".*/\1/p' "$scenario" | head -n1)
[[ -n $fw_rel ]] || { echo "demo.sh: $scenario names no firmware file" >&2; exit 1; }
firmware=$(cd "$(dirname "$scenario")" && realpath -m "$fw_rel")

echo "== 1/3 offline closed loop: nn, pd, ct (${duration:+$duration s}${duration:-full scenario length})"
"$build/sim_host/offline/auv_offline" --scenario "$scenario" --out "$out/offline" ${duration:+--duration-s "$duration"} \
  > "$out/offline_metrics.md"

echo "== 2/3 over CAN: auv_sim + auv_fw (lock-step) on vcan"
start=$(date +%s)
"$root/tests/hil/vcan-run" --timeout 1800 -- bash -c \
  "echo \"   vcan backend: \$AUV_HIL_BACKEND (\$AUV_CAN_IF)\"; \"$root/sim_host/scripts/hil_pair.sh\" \"$build\" \"$scenario\" \"$firmware\" \"$out/can\" $duration" \
  | sed 's/^/   /'
echo "   wall time $(( $(date +%s) - start )) s"

echo "== 3/3 results"
same=1
cmp -s "$out/can/fw.csv" "$out/offline/nn_fw.csv" || same=0
cmp -s "$out/can/plant.csv" "$out/offline/nn_plant.csv" || same=0
if [[ $same == 1 ]]; then
  echo "   CAN run == offline nn run, byte for byte: firmware telemetry ($(wc -l < "$out/can/fw.csv") rows) and plant CSV"
else
  echo "   WARNING: the CAN run differs from the offline nn run (cmp $out/can/fw.csv $out/offline/nn_fw.csv)"
fi
echo
cat "$out/offline_metrics.md"
echo
transient=$(sed -n 's/^transient_s *= *\([0-9.]*\).*/\1/p' "$scenario" | head -n1)
[[ -n $duration && -n $transient ]] && awk -v d="$duration" -v t="$transient" 'BEGIN{exit !(t>=d)}' && transient=0
/usr/bin/python3 "$root/sim_host/scripts/join_hil.py" "$out/can/fw.csv" "$out/can/plant.csv" "$out/can/nn_can.csv" "${transient:-0}"
echo
echo "Files: $out/offline/{nn,pd,ct}.csv, $out/offline/metrics.md, $out/can/{fw,plant,nn_can}.csv, $out/can/*_summary.txt"
echo "Figures (paper Figs. 3-16; nn_can = the run over CAN):"
/usr/bin/python3 "$root/sim_host/scripts/plot_run.py" "$out/plots" "$out/can/nn_can.csv" "$out/offline/pd.csv" \
  "$out/offline/ct.csv" | sed 's/^/  /'
[[ $same == 1 ]]
