#!/usr/bin/env python3
"""run_mutants.py — the mutation audit of the safety logic (tests/mutate/mutants.txt), one mutant at a time.

For each mutant: check that the working-tree file holds the original snippet exactly once, write the
mutated file in place, rebuild only the mutant's test targets in a dedicated build directory (build/mutate
by default, the release preset), restore the original file as soon as the build is done (in a finally:
also on a build error, Ctrl-C or SIGTERM), then run the ctest names that match the mutant's regex. A failing
test kills the mutant; all passing means it survived. Before the first mutant, the union of the targets is
built and every regex run on the unmutated tree: a test that fails there would "kill" every mutant.

Other engineers edit the same tree: the mutated file is on disk only for the build of one mutant, the tool
refuses to start when a snippet is missing or ambiguous, and a file that changed on disk while mutated is
not overwritten blindly (only our replacement is reverted inside it). Never commit while it runs.

Exit status: 0 every mutant killed; 1 a mutant survived (or did not compile, or the baseline failed);
2 usage or list error (nothing was touched).

Usage: tests/mutate/run_mutants.py [--build-dir build/mutate] [--list tests/mutate/mutants.txt]
                                   [--only ID[,ID...]] [--jobs 1] [--no-baseline]
"""

from __future__ import annotations

import argparse
import dataclasses
import fcntl
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


@dataclasses.dataclass
class Mutant:
    ident: str
    file: str
    desc: str
    targets: list[str]
    tests: str
    original: str
    replacement: str
    line: int  # where the block starts in the list (for messages)


class ListError(Exception):
    pass


def parse_list(path: Path) -> list[Mutant]:
    """The block format documented at the top of mutants.txt."""
    mutants: list[Mutant] = []
    cur: dict | None = None
    section = None  # None | "original" | "replacement"
    for n, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if cur is None:
            if not raw.strip() or raw.startswith("#"):
                continue
            m = re.fullmatch(r"mutant ([A-Za-z0-9-]+)", raw)
            if not m:
                raise ListError(f"{path}:{n}: expected 'mutant <id>', got {raw!r}")
            cur = {"ident": m.group(1), "line": n, "original": [], "replacement": []}
            section = None
            continue
        if raw == "end":
            for key in ("file", "desc", "targets", "tests"):
                if key not in cur:
                    raise ListError(f"{path}:{cur['line']}: mutant {cur['ident']} has no '{key}:'")
            if not cur["original"]:
                raise ListError(f"{path}:{cur['line']}: mutant {cur['ident']} has an empty original")
            mutants.append(
                Mutant(
                    ident=cur["ident"],
                    file=cur["file"],
                    desc=cur["desc"],
                    targets=cur["targets"].split(),
                    tests=cur["tests"],
                    original="".join(line + "\n" for line in cur["original"]),
                    replacement="".join(line + "\n" for line in cur["replacement"]),
                    line=cur["line"],
                )
            )
            cur = None
            continue
        if raw in ("original:", "replacement:"):
            section = raw[:-1]
            continue
        if section is not None and (raw == "|" or raw.startswith("| ")):
            cur[section].append(raw[2:])
            continue
        m = re.fullmatch(r"(file|desc|targets|tests): (.+)", raw)
        if m and section is None:
            cur[m.group(1)] = m.group(2).strip()
            continue
        raise ListError(f"{path}:{n}: unexpected line in mutant {cur['ident']}: {raw!r}")
    if cur is not None:
        raise ListError(f"{path}: mutant {cur['ident']} has no 'end'")
    idents = [m.ident for m in mutants]
    dupes = {i for i in idents if idents.count(i) > 1}
    if dupes:
        raise ListError(f"{path}: duplicate ids {sorted(dupes)}")
    return mutants


def check_snippets(mutants: list[Mutant]) -> list[str]:
    """Every original must occur exactly once in its working-tree file."""
    problems = []
    for m in mutants:
        p = ROOT / m.file
        if not p.is_file():
            problems.append(f"{m.ident}: {m.file} does not exist")
            continue
        count = p.read_text(encoding="utf-8").count(m.original)
        if count != 1:
            problems.append(f"{m.ident}: the original occurs {count} times in {m.file} (must be exactly once)")
        if m.original == m.replacement:
            problems.append(f"{m.ident}: the replacement is the original")
    return problems


class Interrupted(Exception):
    pass


def _on_signal(signum, _frame):
    raise Interrupted(f"signal {signum}")


def run(cmd: list[str], log, timeout: float | None = None) -> int:
    log.write(f"$ {' '.join(cmd)}\n")
    log.flush()
    try:
        return subprocess.run(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, timeout=timeout).returncode
    except subprocess.TimeoutExpired:
        log.write(f"timed out after {timeout} s\n")
        return 124


def build(build_dir: Path, targets: list[str], jobs: int, log) -> int:
    return run(["cmake", "--build", str(build_dir), "-j", str(jobs), "--target", *targets], log)


def list_tests(build_dir: Path, regex: str) -> list[str]:
    """The ctest names matching regex."""
    listing = subprocess.run(
        ["ctest", "--test-dir", str(build_dir), "-N", "-R", regex], cwd=ROOT, capture_output=True, text=True
    )
    return re.findall(r"^\s*Test\s+#\d+: (\S+)\s*$", listing.stdout, flags=re.M)


def test_executables(build_dir: Path, regex: str) -> set[str]:
    """The programs (CMake target names: every test program here is named after its target) that the ctest
    names matching regex run. A test program the list forgot would otherwise run stale from an earlier
    mutant's build."""
    out = subprocess.run(
        ["ctest", "--test-dir", str(build_dir), "--show-only=json-v1", "-R", regex], cwd=ROOT,
        capture_output=True, text=True,
    ).stdout
    try:
        tests = json.loads(out).get("tests", [])
    except json.JSONDecodeError:
        return set()
    return {Path(t["command"][0]).name for t in tests if t.get("command")}


def ctest(build_dir: Path, regex: str, jobs: int, log, test_timeout: int) -> tuple[int, int]:
    """(exit status, number of tests that matched)."""
    listing = subprocess.run(
        ["ctest", "--test-dir", str(build_dir), "-N", "-R", regex], cwd=ROOT, capture_output=True, text=True
    )
    m = re.search(r"Total Tests: (\d+)", listing.stdout)
    count = int(m.group(1)) if m else 0
    if count == 0:
        return 0, 0
    rc = run(
        ["ctest", "--test-dir", str(build_dir), "-R", regex, "-j", str(jobs), "--timeout", str(test_timeout),
         "--output-on-failure"],
        log,
    )
    return rc, count


def restore(path: Path, original_text: str, mutated_text: str, m: Mutant) -> str | None:
    """Put the original back. Returns a warning if someone else changed the file meanwhile."""
    now = path.read_text(encoding="utf-8")
    if now == mutated_text:
        path.write_text(original_text, encoding="utf-8")
        return None
    # Edited while mutated: revert only our replacement, keep their edit.
    if m.replacement and now.count(m.replacement) == 1:
        path.write_text(now.replace(m.replacement, m.original, 1), encoding="utf-8")
        return f"{m.file} changed on disk while mutated: reverted the mutant inside the new content"
    if not m.replacement and now.count(m.original) == 0 and now == original_text.replace(m.original, "", 1):
        path.write_text(original_text, encoding="utf-8")
        return None
    return f"{m.file} changed on disk while mutated and the mutant could not be located: CHECK IT BY HAND"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build-dir", default="build/mutate")
    ap.add_argument("--list", default="tests/mutate/mutants.txt")
    ap.add_argument("--only", default="", help="comma-separated mutant ids")
    ap.add_argument("--jobs", type=int, default=1, help="build and ctest parallelism (default 1)")
    ap.add_argument("--no-baseline", action="store_true", help="skip the unmutated build and run")
    ap.add_argument("--test-timeout", type=int, default=300, help="per-test timeout [s]")
    args = ap.parse_args()

    try:
        mutants = parse_list(ROOT / args.list)
    except ListError as e:
        print(f"run_mutants: {e}", file=sys.stderr)
        return 2
    if args.only:
        wanted = set(args.only.split(","))
        unknown = wanted - {m.ident for m in mutants}
        if unknown:
            print(f"run_mutants: unknown ids {sorted(unknown)}", file=sys.stderr)
            return 2
        mutants = [m for m in mutants if m.ident in wanted]
    problems = check_snippets(mutants)
    if problems:
        print("run_mutants: refusing to start (nothing was changed):", file=sys.stderr)
        for p in problems:
            print(f"  {p}", file=sys.stderr)
        return 2

    build_dir = (ROOT / args.build_dir).resolve()
    if not (build_dir / "CMakeCache.txt").is_file():
        r = subprocess.run(["cmake", "--preset", "release", "-B", str(build_dir)], cwd=ROOT,
                           stdout=subprocess.DEVNULL)
        if r.returncode != 0:
            print(f"run_mutants: cannot configure {build_dir}", file=sys.stderr)
            return 2
    lock = open(build_dir / "run_mutants.lock", "w")  # noqa: SIM115 (held for the whole run)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        print(f"run_mutants: another run holds {build_dir}/run_mutants.lock", file=sys.stderr)
        return 2
    log_path = build_dir / "run_mutants.log"
    signal.signal(signal.SIGTERM, _on_signal)
    signal.signal(signal.SIGINT, _on_signal)
    t_start = time.monotonic()
    results: list[tuple[Mutant, str, float]] = []
    warnings: list[str] = []
    with open(log_path, "w", encoding="utf-8") as log:
        if not args.no_baseline:
            targets = sorted({t for m in mutants for t in m.targets})
            print(f"baseline: building {len(targets)} targets in {build_dir} ...", flush=True)
            if build(build_dir, targets, args.jobs, log) != 0:
                print(f"run_mutants: the unmutated tree does not build (see {log_path})", file=sys.stderr)
                return 1
            # CMake's regex engine allows only 9 groups: run the union as a list of exact names.
            names = sorted({n for rgx in {m.tests for m in mutants} for n in list_tests(build_dir, rgx)})
            regex = "|".join("^" + re.sub(r"([][.*+?^$(){}|\\])", r"\\\1", n) + "$" for n in names)
            rc, count = ctest(build_dir, regex, args.jobs, log, args.test_timeout) if names else (1, 0)
            if rc != 0 or count == 0:
                print(f"run_mutants: the unmutated tree fails its tests ({count} matched; see {log_path})",
                      file=sys.stderr)
                return 1
            print(f"baseline: {count} tests pass ({time.monotonic() - t_start:.0f} s)", flush=True)

        for i, m in enumerate(mutants, start=1):
            t0 = time.monotonic()
            path = ROOT / m.file
            original_text = path.read_text(encoding="utf-8")
            if original_text.count(m.original) != 1:  # changed since the start check
                results.append((m, "skipped (snippet no longer unique)", 0.0))
                continue
            mutated_text = original_text.replace(m.original, m.replacement, 1)
            # The listed targets plus every program the regex's tests run (found before mutating).
            targets = sorted(set(m.targets) | test_executables(build_dir, m.tests))
            log.write(f"\n===== mutant {m.ident} ({m.file}) =====\n")
            try:
                path.write_text(mutated_text, encoding="utf-8")
                build_rc = build(build_dir, targets, args.jobs, log)
            except Interrupted:
                warning = restore(path, original_text, mutated_text, m)
                print(f"interrupted: {m.file} restored" + (f" ({warning})" if warning else ""), file=sys.stderr)
                return 130
            finally:
                warning = restore(path, original_text, mutated_text, m) if path.read_text(
                    encoding="utf-8") != original_text else None
                if warning:
                    warnings.append(warning)
            if build_rc != 0:
                verdict = "INVALID (does not compile)"
            else:
                try:
                    rc, count = ctest(build_dir, m.tests, args.jobs, log, args.test_timeout)
                except Interrupted:
                    print("interrupted (no file was mutated at that moment)", file=sys.stderr)
                    return 130
                if count == 0:
                    verdict = "INVALID (no test matches)"
                else:
                    verdict = "killed" if rc != 0 else "SURVIVED"
            dt = time.monotonic() - t0
            results.append((m, verdict, dt))
            print(f"[{i:2d}/{len(mutants)}] {verdict:<26} {dt:5.0f} s  {m.ident}", flush=True)

    total = time.monotonic() - t_start
    killed = sum(1 for _, v, _ in results if v == "killed")
    bad = [(m, v) for m, v, _ in results if v != "killed"]
    print(f"\n{killed}/{len(results)} mutants killed in {total:.0f} s (log: {log_path})")
    for m, v in bad:
        print(f"  {v}: {m.ident} — {m.desc}")
    for w in warnings:
        print(f"  WARNING: {w}")
    # The build directory's objects of the last mutated file are out of date with the restored source;
    # the next build there recompiles them (the restore gives the file a new mtime).
    return 0 if not bad and not warnings else 1


if __name__ == "__main__":
    sys.exit(main())
