#!/usr/bin/env bash
# demo.sh <build dir> — `make demo`: the paper's experiment (config/scenarios/npsauv_paper.toml) in the offline
# closed loop (core + plant in one process, every signal through the CAN codec), nn / pd / ct side by side;
# prints the metrics table and writes the paper's figure set as PNG.
set -euo pipefail
build=${1:-build/release}
root=$(cd "$(dirname "$0")/../.." && pwd)
scenario=${DEMO_SCENARIO:-$root/config/scenarios/npsauv_paper.toml}
name=$(basename "$scenario" .toml)
out=${DEMO_OUT:-$root/out/$name}
mkdir -p "$out"

"$build/sim_host/offline/auv_offline" --scenario "$scenario" --out "$out"
echo
echo "CSV and metrics: $out/{nn,pd,ct}.csv, $out/metrics.md"
echo "Figures (paper Figs. 3-16):"
/usr/bin/python3 "$root/sim_host/scripts/plot_run.py" "$out/plots" "$out"/nn.csv "$out"/pd.csv "$out"/ct.csv | sed 's/^/  /'
