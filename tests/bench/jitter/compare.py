#!/usr/bin/python3
"""compare.py <jitter results dir> — the jitter tables of `make bench` (docs/benchmarks.md §1).

The directory holds what tests/bench/jitter/run.sh wrote, rounds interleaved A B A B …:
  round_<i>_loop.json        auv_jitter: the firmware loop's wake-up latency (1 µs bins)
  round_<i>_step.json        auv_jitter: the loop's step time, read → step → write (bin_ns, 0.1 µs)
  round_<i>_cyclictest.json  cyclictest at the same interval and priority (1 µs bins; missing where it
                             could not run: no SCHED_FIFO permission)
  e2e_e2e.json, e2e.backend  end-to-end NavState → ThrusterCmd over vcan ("host" or "uml"), when measured
All have cyclictest's JSON shape (thread.0.histogram; auv_jitter adds bin_ns, default 1000).

Reported: per round and as the median over rounds, p50/p99/p99.9/max/avg of the loop and of cyclictest;
the ratio loop/cyclictest computed pair by pair (round i with round i), its median and range; the step time
(p50/p99/p99.9/max) and overruns per round and their median; the end-to-end latency with its backend.
Writes jitter_latency.png (loop vs cyclictest, all rounds merged, log counts) and jitter_step.png."""
import glob
import json
import math
import os
import re
import statistics
import sys

FIGURES = ("p50", "p99", "p99.9", "max", "avg")


def load(path):
    """Histogram (bin index → count; bin k spans [k, k+1)·bin_us µs) and the summary of one JSON file."""
    with open(path) as f:
        d = json.load(f)
    t = d["thread"]["0"]
    bin_us = float(d.get("bin_ns", 1000)) / 1000.0
    hist = {int(k): int(v) for k, v in t["histogram"].items()}
    overflow = int(t.get("overflow", 0) or 0)
    n = sum(hist.values()) + overflow

    def pct(p):
        # Lower edge of the bin holding the nearest-rank p-quantile; inf when it lies in the overflow.
        target = math.ceil(p * n)
        seen = 0
        for k in sorted(hist):
            seen += hist[k]
            if seen >= target:
                return k * bin_us
        return math.inf

    s = {"n": n, "min": float(t["min"]), "avg": float(t["avg"]), "p50": pct(0.5), "p99": pct(0.99),
         "p99.9": pct(0.999), "max": float(t["max"]), "overruns": d.get("overruns"), "bin_us": bin_us}
    return hist, s


def ratio(a, b):
    return a / b if b > 0 and math.isfinite(a) and math.isfinite(b) else math.nan


def fmt(x, width=8, digits=1):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return f"{'-':>{width}}"
    if isinstance(x, float) and math.isinf(x):
        return f"{'>10ms':>{width}}"
    return f"{x:{width}.{digits}f}"


def rounds_in(d):
    found = []
    for p in glob.glob(os.path.join(d, "round_*_loop.json")):
        i = int(re.search(r"round_(\d+)_loop\.json$", p).group(1))
        c = os.path.join(d, f"round_{i}_cyclictest.json")
        s = os.path.join(d, f"round_{i}_step.json")
        found.append((i, p, c if os.path.exists(c) else None, s if os.path.exists(s) else None))
    return sorted(found)


def merge(hists):
    m = {}
    for h in hists:
        for k, v in h.items():
            m[k] = m.get(k, 0) + v
    return m


def plot(path, series, xlabel, title):
    """Merged histograms as steps, log count axis, log µs axis (the tails span 3 decades).
    series: [(label, hist by bin index, bin_us)]."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"(no matplotlib: {os.path.basename(path)} not drawn)")
        return
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, hist, bin_us in series:
        if not hist:
            continue
        top = max(hist) + 1
        counts = [hist.get(k, 0) for k in range(top)]
        edges = [max(k, 0.5) * bin_us for k in range(top + 1)]  # bin 0 drawn from half a bin: log axis
        ax.stairs(counts, edges, label=f"{label}, n = {sum(counts)}", linewidth=1.0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("count")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit(__doc__)
    d = sys.argv[1]
    rounds = rounds_in(d)
    if not rounds:
        sys.exit(f"compare.py: no round_<i>_loop.json in {d}")
    loop, cyc, step = [], [], []
    for i, lp, cp, sp in rounds:
        loop.append(load(lp))
        cyc.append(load(cp) if cp else ({}, {f: math.nan for f in FIGURES}))
        step.append(load(sp) if sp else None)

    print(f"wake-up latency [µs], {len(rounds)} rounds interleaved (loop = auv_fw loop doing NN + allocation, "
          f"cyc = cyclictest, empty loop)")
    print(f"{'round':>5} {'n':>7} | " + " ".join(f"{'loop ' + f:>10} {'cyc ' + f:>9}" for f in FIGURES)
          + f" | {'overruns':>8}")
    for (i, *_), (_, ls), (_, cs) in zip(rounds, loop, cyc):
        print(f"{i:5d} {ls['n']:7d} | " + " ".join(f"{fmt(ls[f], 10)} {fmt(cs[f], 9)}" for f in FIGURES)
              + f" | {'-' if ls['overruns'] is None else ls['overruns']:>8}")
    print()
    print(f"{'figure':8} {'loop median':>12} {'cyc median':>11} {'ratio median':>13} {'ratio range':>17}")
    for f in FIGURES:
        lm = statistics.median(s[f] for _, s in loop)
        cvals = [s[f] for _, s in cyc if not math.isnan(s[f])]
        cm = statistics.median(cvals) if cvals else math.nan
        rs = [ratio(ls[f], cs[f]) for (_, ls), (_, cs) in zip(loop, cyc)]
        rs = [r for r in rs if not math.isnan(r)]
        if rs:
            rm, rr = f"{statistics.median(rs):13.3g}", f"{min(rs):7.3g} – {max(rs):7.3g}"
        else:
            rm, rr = f"{'-':>13}", f"{'-':>17}"
        print(f"{f:8} {fmt(lm, 12)} {fmt(cm, 11)} {rm} {rr:>17}")
    print("(ratio: loop/cyclictest of the same round, then the median and range over rounds; '-' where a "
          "cyclictest figure is 0 µs or missing)")
    if any(cp is None for _, _, cp, _ in rounds):
        print("warning: cyclictest is missing in some rounds (it could not run here): no comparison for them")

    have_step = [s for s in step if s]
    if have_step:
        print()
        print("loop step time, read → step → write [µs]")
        print(f"{'round':>5} {'n':>7} {'p50':>8} {'p99':>8} {'p99.9':>8} {'max':>8} {'overruns':>8}")
        rows = []
        for (i, *_), st in zip(rounds, step):
            if not st:
                continue
            _, s = st
            rows.append(s)
            print(f"{i:5d} {s['n']:7d} {fmt(s['p50'], 8)} {fmt(s['p99'], 8)} {fmt(s['p99.9'], 8)} "
                  f"{fmt(s['max'], 8)} {s['overruns']!s:>8}")
        med = {f: statistics.median(s[f] for s in rows) for f in ("p50", "p99", "p99.9", "max")}
        ov = [s["overruns"] for s in rows if s["overruns"] is not None]
        print(f"{'median':>5} {'':7} {fmt(med['p50'], 8)} {fmt(med['p99'], 8)} {fmt(med['p99.9'], 8)} "
              f"{fmt(med['max'], 8)} {fmt(float(statistics.median(ov)) if ov else None, 8, 0)}")
        print(f"(percentiles are bin lower edges, bins of {rows[0]['bin_us']:.1f} µs)")

    e2e = os.path.join(d, "e2e_e2e.json")
    if os.path.exists(e2e):
        backend_file = os.path.join(d, "e2e.backend")
        backend = open(backend_file).read().strip() if os.path.exists(backend_file) else "unknown"
        _, s = load(e2e)
        note = " — UML time is not real time: functional figure only" if backend == "uml" else ""
        print()
        print(f"end-to-end NavState → ThrusterCmd over vcan, backend {backend}{note} [µs]")
        print(f"{'n':>7} {'min':>7} {'avg':>7} {'p50':>6} {'p99':>6} {'p99.9':>6} {'max':>8} {'unanswered':>10}")
        print(f"{s['n']:7d} {fmt(s['min'], 7)} {fmt(s['avg'], 7)} {fmt(s['p50'], 6, 0)} {fmt(s['p99'], 6, 0)} "
              f"{fmt(s['p99.9'], 6, 0)} {fmt(s['max'], 8)} {s['overruns']!s:>10}")

    print()
    plot(os.path.join(d, "jitter_latency.png"),
         [(f"auv_fw loop ({len(loop)} rounds)", merge(h for h, _ in loop), 1.0),
          (f"cyclictest ({sum(1 for h, _ in cyc if h)} rounds)", merge(h for h, _ in cyc), 1.0)],
         "wake-up latency [µs]", "Wake-up latency at 1 kHz, all rounds merged")
    if have_step:
        plot(os.path.join(d, "jitter_step.png"),
             [(f"auv_fw loop step ({len(have_step)} rounds)", merge(h for h, _ in have_step),
               have_step[0][1]["bin_us"])],
             "step time, read → step → write [µs]", "Loop step time, all rounds merged")


if __name__ == "__main__":
    main()
