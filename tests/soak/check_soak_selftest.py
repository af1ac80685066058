#!/usr/bin/env python3
"""check_soak_selftest.py — check_soak.py must pass a good window table and fail each broken one (weights
growing, error growing, a non-finite tick, memory growing, a rejected frame). Python 3 standard library."""
import csv
import os
import subprocess
import sys
import tempfile

DOF = ["x", "y", "z", "phi", "theta", "psi"]
HEAD = (["window", "t_start_s", "t_end_s", "samples"] + [f"rms_{d}" for d in DOF] + [f"rms_nav_{d}" for d in DOF]
        + ["z_norm_max", "max_abs_tau", "thrust_limit_fraction", "rate_limit_fraction", "nonfinite", "rss_kib",
           "nav_rejects", "cmd_rejects", "fault_ticks"])


def table(**last):
    rows = []
    for i in range(3):
        r = {"window": i, "t_start_s": 60 + 600 * i, "t_end_s": 660 + 600 * i, "samples": 600000,
             "z_norm_max": 12.5, "max_abs_tau": 900.0, "thrust_limit_fraction": 0, "rate_limit_fraction": 0,
             "nonfinite": 0, "rss_kib": 5500, "nav_rejects": 0, "cmd_rejects": 0, "fault_ticks": 0}
        for d in DOF:
            r[f"rms_{d}"] = 0.01
            r[f"rms_nav_{d}"] = 0.005
        rows.append(r)
    rows[-1].update(last)
    return rows


def run(checker, rows):
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False, newline="") as f:
        w = csv.DictWriter(f, fieldnames=HEAD)
        w.writeheader()
        w.writerows(rows)
        path = f.name
    try:
        return subprocess.run([sys.executable, checker, path], capture_output=True, text=True).returncode
    finally:
        os.unlink(path)


def main():
    checker = sys.argv[1]
    cases = {
        "good": (table(), 0),
        "weights grow 5 %": (table(z_norm_max=13.2), 1),
        "true-state error grows 40 % in y (navigation drift)": (table(rms_y=0.014), 0),
        "true-state error grows 60 % in y": (table(rms_y=0.016), 1),
        "nav error grows 30 % in x": (table(rms_nav_x=0.0065), 1),
        "nav error grows in psi": (table(rms_nav_psi=0.01), 1),
        "a non-finite tick": (table(nonfinite=1), 1),
        "memory grows 2 MiB": (table(rss_kib=5500 + 2048), 1),
        "a rejected NavState": (table(nav_rejects=1), 1),
        "a fault tick": (table(fault_ticks=3), 1),
    }
    bad = [name for name, (rows, want) in cases.items() if run(checker, rows) != want]
    for name in bad:
        print(f"check_soak.py gave the wrong verdict on: {name}")
    print("selftest: " + ("PASS" if not bad else "FAIL"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
