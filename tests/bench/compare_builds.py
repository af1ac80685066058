#!/usr/bin/env python3
"""compare_builds.py — the same Google Benchmark programs of two builds, interleaved, in one run.

    compare_builds.py --before <build dir> --after <build dir> [--extra <label>=<build dir>] [--rounds 3]

For each round and each program (CoreBench, PlantBench) the before build runs, then the after build (then any
extra build), each with --benchmark_repetitions=5; a figure is the median of a build's per-round medians of
CPU time. Interleaving (A B A B …) means a machine that changes speed during the run moves both sides of
every pair; the ratio before/after is taken per round and its median and range printed. The table is the
one docs/benchmarks.md §6 keeps. A build that lacks a benchmark shows "—". Nothing is asserted: this is a
benchmark, not a test.
"""
import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

BENCHMARKS = [
    ("CoreBench", "BM_NnControllerStep"),
    ("CoreBench", "BM_Allocation8Feasible"),
    ("CoreBench", "BM_Allocation8Saturated"),
    ("CoreBench", "BM_Allocation8T200Saturated"),
    ("CoreBench", "BM_ControlCoreStep"),
    ("PlantBench", "BM_NpsAuvRk4Step1ms"),
    ("PlantBench", "BM_OfflineTickNpsPaperNn"),
]


def run_program(binary: Path, names):
    """{benchmark name: median CPU time [ns]} of one program run with five repetitions."""
    regex = "^(" + "|".join(names) + ")$"
    out = subprocess.run(
        [str(binary), f"--benchmark_filter={regex}", "--benchmark_repetitions=5",
         "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1.0, "us": 1e3, "ms": 1e6}[b["time_unit"]]
            medians[b["run_name"]] = b["cpu_time"] * scale
    return medians


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before", required=True, type=Path)
    ap.add_argument("--after", required=True, type=Path)
    ap.add_argument("--extra", action="append", default=[], help="label=<build dir>, measured after 'after'")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    builds = [("before", args.before), ("after", args.after)]
    for e in args.extra:
        label, _, path = e.partition("=")
        builds.append((label, Path(path)))
    programs = sorted({p for p, _ in BENCHMARKS})
    # results[label][benchmark] = [median of round 1, median of round 2, ...]
    results = {label: {} for label, _ in builds}
    for r in range(args.rounds):
        for prog in programs:
            names = [n for p, n in BENCHMARKS if p == prog]
            for label, build in builds:
                binary = build / "tests" / "bench" / prog
                if not binary.exists():
                    continue
                for name, ns in run_program(binary, names).items():
                    results[label].setdefault(name, []).append(ns)
        print(f"round {r + 1}/{args.rounds} done", file=sys.stderr)
    head = "| benchmark | " + " | ".join(f"{label} [ns]" for label, _ in builds) + \
        " | before/after: median (range) over rounds |"
    print(head)
    print("|" + "---|" * (len(builds) + 2))
    for _, name in BENCHMARKS:
        cells = []
        for label, _ in builds:
            v = results[label].get(name)
            cells.append(f"{statistics.median(v):.0f}" if v else "—")
        b, a = results["before"].get(name), results["after"].get(name)
        if b and a and len(b) == len(a):
            ratios = [x / y for x, y in zip(b, a)]
            ratio = f"{statistics.median(ratios):.2f}× ({min(ratios):.2f}–{max(ratios):.2f})"
        else:
            ratio = "—"
        print(f"| `{name}` | " + " | ".join(cells) + f" | {ratio} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
