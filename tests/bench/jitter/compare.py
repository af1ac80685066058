#!/usr/bin/python3
"""compare.py <auv_jitter loop json> <cyclictest json> [<e2e json>] — the jitter table of `make bench`:
the firmware loop's wake-up latency next to cyclictest's at the same interval and priority (both JSON files
have cyclictest's shape: thread.0.histogram in µs), and the end-to-end CAN latency when measured."""
import json
import math
import sys


def stats(path):
    with open(path) as f:
        d = json.load(f)
    t = d["thread"]["0"]
    hist = {int(k): int(v) for k, v in t["histogram"].items()}
    n = sum(hist.values()) + int(t.get("overflow", 0) or 0)
    def pct(p):
        target = math.ceil(p * n)
        seen = 0
        for us in sorted(hist):
            seen += hist[us]
            if seen >= target:
                return us
        return float("inf")
    return {
        "n": n, "min": t["min"], "avg": t["avg"], "p50": pct(0.5), "p99": pct(0.99), "p99.9": pct(0.999),
        "max": t["max"], "overruns": d.get("overruns", "-"),
    }


def main():
    rows = [("auv_fw loop (NN+alloc work)", sys.argv[1]), ("cyclictest (empty loop)", sys.argv[2])]
    if len(sys.argv) > 3:
        rows.append(("e2e NavState->ThrusterCmd", sys.argv[3]))
    print(f"{'wake-up latency [µs]':30} {'n':>7} {'min':>6} {'avg':>7} {'p50':>5} {'p99':>5} {'p99.9':>6} {'max':>7} {'overruns':>8}")
    for name, path in rows:
        s = stats(path)
        print(f"{name:30} {s['n']:7d} {s['min']:6} {float(s['avg']):7.1f} {s['p50']:5} {s['p99']:5} {s['p99.9']:6} "
              f"{s['max']:7} {s['overruns']!s:>8}")


if __name__ == "__main__":
    main()
