#!/usr/bin/python3
"""hil_txqueue.py — group f: a full transmit queue never blocks the loop (requirement: a full TX
queue, txqueuelen 1, never blocks the loop and the drops are counted; docs/realtime-and-can.md §8).

vcan-run --txqueuelen 1 --module sch_tbf. vcan itself is IFF_NO_QUEUE and hands frames on inside send(),
so it never refuses one even with txqueuelen 1 (tests/hil/README.md); as in
tests/hal/linux/SocketCanTxQueueTest.cpp the test puts a token-bucket qdisc on the interface
(`tc qdisc replace dev <if> root tbf rate 8kbit burst 1600 limit 1600`: a slow bus with a queue of a few
frames), so the firmware's 1 kHz ThrusterCmd + 100 Hz ControllerStatus stream fills it at once and sends
fail with ENOBUFS/EAGAIN.
Two free-running auv_fw runs of RUN_S (--duration-s, no simulator: boot state, Standby zeros every
iteration) in the same boot: `free` (the qdisc as vcan-run made it) and `full` (tbf). Checks:
  * `full` ends by itself within RUN_S + 10 s (never hangs) and exits 0;
  * tx_would_block counted (≥ half of the frames it tried to send) and tx_errors = 0, link_up = 1: a drop
    is not a link error;
  * the loop kept its rate: iterations(full) ≥ 0.8 x iterations(free) and iterations + overruns = RUN_S x
    1000 ±10 % in both (every period run or counted as skipped); `free` has no drops.
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hilrun  # noqa: E402

RUN_S = 3.0


def run_fw(ctx, procs, name, info):
    t0 = time.time()
    fw = ctx.start_fw(procs, name, timing="free_running", extra=["--duration-s", str(RUN_S)])
    rc = procs.wait(fw, RUN_S + 10)
    info[name + "_s"] = time.time() - t0
    info[name + "_exited_itself"] = rc is not None
    if rc is None:
        rc, _ = procs.stop(fw, sig=9)
    info[name + "_rc"] = rc


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    info = {}
    info["txqueuelen"] = open(f"/sys/class/net/{ctx.ifname}/tx_queue_len", encoding="utf-8").read().strip()
    run_fw(ctx, procs, "free", info)
    tc = subprocess.run(["tc", "qdisc", "replace", "dev", ctx.ifname, "root", "tbf", "rate", "8kbit", "burst",
                         "1600", "limit", "1600"], capture_output=True, text=True, timeout=30)
    info["tc_rc"], info["tc_err"] = tc.returncode, tc.stderr
    run_fw(ctx, procs, "full", info)
    ctx.save_guest(info)


def host(ctx):
    info = ctx.guest(["--txqueuelen", "1", "--module", "sch_tbf"], timeout_s=120)
    t = ctx.check
    t.expect(info.get("txqueuelen") == "1", f"the interface has txqueuelen 1, got {info.get('txqueuelen')}")
    t.expect(info.get("tc_rc") == 0, f"tc qdisc replace ... tbf works, exit {info.get('tc_rc')}: {info.get('tc_err')}")
    runs = {}
    for name in ("free", "full"):
        p = ctx.path(name + ".summary")
        runs[name] = s = hilrun.read_kv(p) if os.path.exists(p) else {}
        t.expect(info.get(name + "_exited_itself") and info.get(name + "_rc") == 0,
                 f"{name}: auv_fw ends by itself after --duration-s {RUN_S} (within +10 s: no hang) with exit 0; "
                 f"exit {info.get(name + '_rc')} after {info.get(name + '_s', 0):.1f} s")
        it, ov = hilrun.kv_int(s, "iterations"), hilrun.kv_int(s, "overruns")
        t.note(f"{name}: iterations {it}, overruns {ov}, tx_would_block {s.get('tx_would_block')}, tx_errors "
               f"{s.get('tx_errors')}, worst_step_us {s.get('worst_step_us')}, {info.get(name + '_s', 0):.1f} s")
        t.expect(abs((it + ov) / (RUN_S * 1000) - 1) <= 0.10,
                 f"{name}: iterations + overruns = {RUN_S * 1000:.0f} periods ±10 %, got {it} + {ov}")
        t.expect(hilrun.kv_int(s, "tx_errors") == 0 and s.get("link_up") == "1",
                 f"{name}: tx_errors = 0 and link_up = 1 (a full queue is a drop, not a link error), got "
                 f"{s.get('tx_errors')}, {s.get('link_up')}")
    free, full = runs["free"], runs["full"]
    t.expect(hilrun.kv_int(free, "tx_would_block") == 0,
             f"free: no drops without the tbf qdisc, tx_would_block {free.get('tx_would_block')}")
    it_full, it_free = hilrun.kv_int(full, "iterations"), hilrun.kv_int(free, "iterations")
    sends = it_full * 1.1  # one ThrusterCmd per iteration + a ControllerStatus every 10th
    t.expect(hilrun.kv_int(full, "tx_would_block") >= 0.5 * sends,
             f"full: the refused sends are counted: tx_would_block ≥ half of ≈ {sends:.0f} sends, got "
             f"{full.get('tx_would_block')}")
    t.expect(it_full >= 0.8 * it_free, f"full: the loop keeps its rate, iterations ≥ 0.8 x {it_free} (free), got "
                                       f"{it_full}")


if __name__ == "__main__":
    hilrun.main(host, guest, needs=("fw",))
