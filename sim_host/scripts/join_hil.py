#!/usr/bin/python3
"""join_hil.py <fw.csv> <plant.csv> <out.csv> [transient_s] — one HIL run as one CSV: auv_fw's telemetry
(reference, requested/achieved wrench, commands, weight norms) joined by tick with auv_sim's plant CSV (true
η, ν, thrust), in the column layout of auv_offline's <controller>.csv so plot_run.py draws it next to the
offline runs. Prints the RMS tracking error per DOF after the transient (from the CSV rows, i.e. 50 Hz)."""
import csv
import math
import sys

DOF = ["x", "y", "z", "phi", "theta", "psi"]
NU = ["u", "v", "w", "p", "q", "r"]


def wrap(a):
    """Angle to (−π, π] (as core::wrapAngle)."""
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def main():
    fw_path, plant_path, out_path = sys.argv[1:4]
    transient = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
    with open(fw_path) as f:
        fw = {int(r["tick"]): r for r in csv.DictReader(f)}
    with open(plant_path) as f:
        plant_rows = list(csv.DictReader(f))
    n_thr = sum(1 for k in plant_rows[0] if k.startswith("thrust_"))
    head = ["tick", "t_s"] + [f"eta_d_{d}" for d in DOF] + [f"eta_{d}" for d in DOF] + [f"nu_{d}" for d in NU]
    head += [f"e_{d}" for d in DOF] + [f"tau_{i}" for i in range(6)] + [f"tau_ach_{i}" for i in range(6)]
    head += [f"thrust_{i}" for i in range(n_thr)] + [f"cmd_{i}" for i in range(n_thr)]
    head += ["w_norm", "v_norm", "saturated", "faults"]
    sq = [0.0] * 6
    n = 0
    joined = 0
    with open(out_path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(head)
        for p in plant_rows:
            tick = int(p["tick"])
            r = fw.get(tick)
            if r is None:
                continue
            joined += 1
            e = []
            for i, d in enumerate(DOF):
                diff = float(r[f"eta_d_{d}"]) - float(p[f"eta_{d}"])
                e.append(wrap(diff) if i >= 3 else diff)
            armed = r["state"] == "2"
            if float(p["t_s"]) >= transient and armed:
                for i in range(6):
                    sq[i] += e[i] ** 2
                n += 1
            row = [tick, p["t_s"]] + [r[f"eta_d_{d}"] for d in DOF] + [p[f"eta_{d}"] for d in DOF]
            row += [p[f"nu_{d}"] for d in NU] + [repr(x) for x in e]
            row += [r[f"tau_{i}"] for i in range(6)] + [r[f"tau_ach_{i}"] for i in range(6)]
            row += [p[f"thrust_{i}"] for i in range(n_thr)] + [r[f"cmd_{i}"] for i in range(n_thr)]
            row += [r["w_norm"], r["v_norm"], r["saturated"], r["status_flags"]]
            w.writerow(row)
    if n == 0:
        print(f"join_hil.py: no armed rows after {transient} s in {joined} joined rows", file=sys.stderr)
        return 1
    rms = [math.sqrt(s / n) for s in sq]
    print("| run | " + " | ".join(f"RMS e_{d}" for d in DOF) + " |")
    print("|---|" + "---|" * 6)
    print("| nn over CAN (HIL, 50 Hz rows) | " + " | ".join(f"{v:.4g}" for v in rms) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
