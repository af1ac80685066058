#!/usr/bin/python3
"""alloc_control.py — positive control of the LD_PRELOAD allocation counter (tests/tools/alloc_count): runs
AllocCountControl under the shim and checks the shim's report against the allocations the program states it
made in threads named auv_fw_loop (every interposed function once, malloc/free through operator new/delete,
a prctl-named thread, and nothing from the main thread or after the rename). Without this, the "0
allocations in auv_fw's loop" of hil_noheap.py would also be what a broken shim reports.

usage: alloc_control.py <libauv_alloc_count.so> <AllocCountControl>
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hilrun  # noqa: E402


def main():
    shim, prog = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory(prefix="alloc_control.") as tmp:
        report = os.path.join(tmp, "report")
        env = dict(os.environ, LD_PRELOAD=os.path.abspath(shim), AUV_ALLOC_REPORT=report)
        r = subprocess.run([prog], env=env, capture_output=True, text=True, timeout=60)
        t = hilrun.Check("alloc_control")
        t.expect(r.returncode == 0, f"AllocCountControl exits 0, it exited {r.returncode}: {r.stderr}")
        expected = hilrun.parse_kv(r.stdout)
        got = hilrun.read_kv(report) if os.path.exists(report) else {}
        t.expect(bool(got), f"the shim writes its report to $AUV_ALLOC_REPORT ({report}); no file")
        t.expect(got.get("thread") == "auv_fw_loop", f"report thread=auv_fw_loop, got {got.get('thread')}")
        for k, v in expected.items():
            t.expect(got.get(k) == v, f"{k}: the program made {v} such calls in auv_fw_loop threads, "
                                      f"the shim counted {got.get(k)}")
        total = int(got.get("total_allocs", "0"))
        t.expect(total >= int(expected.get("allocs", "0")) + 8,
                 f"total_allocs counts every thread (≥ 12 + 8 made outside auv_fw_loop), got {total}")
        print("report:", " ".join(f"{k}={v}" for k, v in got.items()))
        # Without the shim the program still runs (the control does not depend on it).
        r2 = subprocess.run([prog], capture_output=True, text=True, timeout=60)
        t.expect(r2.returncode == 0, f"AllocCountControl without the shim exits 0, got {r2.returncode}")
        sys.exit(t.finish())


if __name__ == "__main__":
    main()
