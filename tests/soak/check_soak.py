#!/usr/bin/env python3
"""check_soak.py — the soak's pass/fail rules on auv_offline's per-window table (<out>/<controller>_windows.csv,
written with --window-s): the weights stay bounded (max ‖Ẑ‖_F of the last window ≤ that of the first, within a
tolerance), the tracking error does not grow from the first window to the last (against the true state and
against the navigation solution, per DOF), nothing is non-finite, the process's resident memory is flat after
the first window, and the offline loop rejected no frame and never faulted. Prints the table and each rule's
figures; exit 0 if every rule holds, 1 if one fails, 2 on unusable input. Python 3 standard library only.
Used by `make soak` (6 h) and the CI's one-hour version (tests/soak/CMakeLists.txt)."""
import argparse
import csv
import sys

DOF = ["x", "y", "z", "phi", "theta", "psi"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("windows_csv")
    ap.add_argument("--min-windows", type=int, default=2, help="fewer windows is unusable input")
    ap.add_argument("--weight-tolerance", type=float, default=1.01,
                    help="last window's max ‖Ẑ‖_F ≤ this × the first's (1.01: 1 %% of round-off and noise)")
    ap.add_argument("--growth-tolerance", type=float, default=1.25,
                    help="error against the navigation solution (what the controller acts on): last window's "
                         "RMS ≤ this × the first's, per DOF (the current is a random process: one window's RMS "
                         "varies by some 10 %% from the next)")
    ap.add_argument("--true-growth-tolerance", type=float, default=1.5,
                    help="error against the true state: last window's RMS ≤ this × the first's, per DOF. Looser, "
                         "because it holds the navigation error the controller cannot see: the vehicle "
                         "scenario's position drift (σ 2 cm, τ 60 s) has about 30 independent samples per hour: "
                         "an hour's mean square of it has a relative standard deviation of √(2τ/T) = 18 %%, the "
                         "ratio of two hours' RMS about 13 %%; 1.5 is nearly 4 of them (docs/simulator.md §8)")
    ap.add_argument("--memory-tolerance-kib", type=int, default=1024,
                    help="resident memory at the end ≤ after the first window + this [KiB]")
    a = ap.parse_args()
    try:
        with open(a.windows_csv, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"check_soak: {e}", file=sys.stderr)
        return 2
    if len(rows) < a.min_windows:
        print(f"check_soak: {a.windows_csv}: {len(rows)} windows, need at least {a.min_windows}", file=sys.stderr)
        return 2
    num = lambda r, k: float(r[k])
    print(f"{'window':>6} {'t [s]':>14} {'max|Z|':>8} " + " ".join(f"{'nav ' + d:>11}" for d in DOF) + f" {'RSS KiB':>9}")
    for r in rows:
        print(f"{r['window']:>6} {num(r, 't_start_s'):6.0f}-{num(r, 't_end_s'):<7.0f} {num(r, 'z_norm_max'):8.3f} "
              + " ".join(f"{num(r, 'rms_nav_' + d):11.3e}" for d in DOF) + f" {r['rss_kib']:>9}")
    first, last = rows[0], rows[-1]
    failures = []

    z0, z1 = num(first, "z_norm_max"), num(last, "z_norm_max")
    print(f"weights: max ‖Ẑ‖_F first {z0:.4f}, last {z1:.4f} (ratio {z1 / z0 if z0 else float('inf'):.4f})")
    if not z1 <= a.weight_tolerance * z0:
        failures.append(f"weights grew: last window's max ‖Ẑ‖_F {z1:.4f} > {a.weight_tolerance} × {z0:.4f}")

    for kind in ("rms_", "rms_nav_"):
        tol = a.true_growth_tolerance if kind == "rms_" else a.growth_tolerance
        ratios = []
        for d in DOF:
            e0, e1 = num(first, kind + d), num(last, kind + d)
            ratio = e1 / e0 if e0 > 0 else (0.0 if e1 == 0 else float("inf"))
            ratios.append(ratio)
            if not ratio <= tol:
                failures.append(f"{kind}{d} grew: last window {e1:.4e} > {tol} × first {e0:.4e}")
        label = "true state" if kind == "rms_" else "navigation"
        print(f"error, last/first window, vs {label}: " + ", ".join(f"{d} {r:.3f}" for d, r in zip(DOF, ratios)))

    bad = [r["window"] for r in rows if int(r["nonfinite"]) != 0]
    if bad:
        failures.append(f"non-finite error, τ or weights in windows {', '.join(bad)}")

    rss = [int(r["rss_kib"]) for r in rows]
    if rss[0] <= 0:
        failures.append("resident memory unknown (/proc/self/statm unreadable)")
    else:
        print(f"memory: resident {rss[0]} KiB after the first window, {rss[-1]} KiB at the end, max {max(rss)} KiB")
        if max(rss) - rss[0] > a.memory_tolerance_kib:
            failures.append(f"memory grew by {max(rss) - rss[0]} KiB after the first window "
                            f"(> {a.memory_tolerance_kib} KiB)")

    for key in ("nav_rejects", "cmd_rejects", "fault_ticks"):
        if int(last[key]) != 0:
            failures.append(f"{key} = {last[key]} (the offline loop must reject and fault nothing)")
    print(f"rejects: nav {last['nav_rejects']}, cmd {last['cmd_rejects']}; fault ticks {last['fault_ticks']}")

    for m in failures:
        print(f"FAIL: {m}")
    print("soak: " + ("PASS" if not failures else f"FAIL ({len(failures)})"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
