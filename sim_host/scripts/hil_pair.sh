#!/usr/bin/env bash
# hil_pair.sh <build dir> <scenario.toml> <firmware.toml> <out dir> [duration_s] — one lock-step run over CAN:
# auv_fw and auv_sim as two processes on $AUV_CAN_IF (run it through tests/hil/vcan-run, which provides the
# interface on the host's vcan or inside User-Mode Linux). Writes <out>/fw.csv, plant.csv, fw_summary.txt,
# sim_summary.txt, fw.log, sim.log. Exit status: auv_sim's (0 = every tick answered), or auv_fw's if it failed.
set -uo pipefail
build=$1 scenario=$2 firmware=$3 out=$4 duration=${5:-}
ifname=${AUV_CAN_IF:?run through tests/hil/vcan-run}
mkdir -p "$out"
"$build/firmware/runtime/auv_fw" -c "$firmware" -i "$ifname" --timing lock_step \
  --telemetry "$out/fw.csv" --summary "$out/fw_summary.txt" > "$out/fw.log" 2>&1 &
fw=$!
"$build/sim_host/can/auv_sim" -s "$scenario" -i "$ifname" --mode lockstep --peer-wait-s 5 \
  ${duration:+--duration-s "$duration"} --plant-csv "$out/plant.csv" --summary "$out/sim_summary.txt" \
  > "$out/sim.log" 2>&1
sim_rc=$?
kill -TERM "$fw" 2>/dev/null
wait "$fw"
fw_rc=$?
cat "$out/sim.log" "$out/fw.log" | grep -E '^(auv_sim|auv_fw): (lockstep|stopped)' | cut -c1-200
if [[ $fw_rc != 0 ]]; then exit "$fw_rc"; fi
exit "$sim_rc"
