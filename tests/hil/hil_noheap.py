#!/usr/bin/python3
"""hil_noheap.py — group g: the real auv_fw makes no heap allocation in its loop after start-up
(requirement: a test proves that the firmware loop makes no heap allocation after start-up, on the real
binary, counted; docs/architecture.md §5).

auv_fw runs under LD_PRELOAD=tests/tools/alloc_count (libauv_alloc_count.so): every malloc, calloc,
realloc, reallocarray, aligned_alloc, posix_memalign, memalign, valloc, pvalloc (operator new reaches
malloc) made by a thread named `auv_fw_loop` is counted; the contract names the loop thread so from the end
of its start-up until the loop ends (then `auv_fw_exit`). The counter's positive control is the CTest
hil.alloc_count.control. Two runs in one vcan-run boot, each with the simulator (not under the shim):
  lockstep   auv_fw lock-step + auv_sim lockstep for LOCKSTEP_S (operator auto: armed from 0.05 s): the
             law steps on every sample, telemetry rows go through the ring to the CSV thread;
  realtime   auv_fw free-running + auv_sim realtime for REALTIME_S: the absolute-deadline path, overruns,
             and (UML is slow) stale-navigation faults, all in the loop thread.
Checks per run: the shim's report exists, saw allocations at all (total_allocs > 0: it was loaded),
allocs = 0 for auv_fw_loop; the thread list of the running process (/proc/<pid>/task/*/comm, read while it
runs) shows a thread named auv_fw_loop (so 0 is not because the name never existed); auv_fw iterated
(lock-step: steps ≥ 90 % of the ticks, armed; free-running: iterations > 0) and exited 0.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hilrun  # noqa: E402

LOCKSTEP_S = 3.0
REALTIME_S = 2.0
NAV_STALE = 1 << 8  # firmware/app/SupervisorState.hpp kReasonNavStale
LOOP_STALL = 1 << 13  # kReasonLoopStall


def thread_names(pid):
    names = set()
    try:
        for tid in os.listdir(f"/proc/{pid}/task"):
            try:
                with open(f"/proc/{pid}/task/{tid}/comm", encoding="utf-8") as f:
                    names.add(f.read().strip())
            except OSError:
                pass
    except OSError:
        pass
    return names


def one_run(ctx, procs, name, timing, sim_mode, duration, info):
    bus = hilrun.Bus(ctx.ifname)
    env = {"LD_PRELOAD": os.path.abspath(ctx.shim), "AUV_ALLOC_REPORT": ctx.path(name + ".alloc")}
    fw = ctx.start_fw(procs, name + "_fw", timing=timing, env=env)
    names = set()
    if hilrun.wait_fw_ready(ctx, bus, fw):
        sim = ctx.start_sim(procs, duration, name + "_sim", mode=sim_mode)
        while sim.poll() is None:
            names |= thread_names(fw.pid)
            time.sleep(0.2)
        info[name + "_sim_rc"] = sim.returncode
    names |= thread_names(fw.pid)
    info[name + "_threads"] = sorted(names)
    info[name + "_fw_rc"], _ = procs.stop(fw)
    bus.close()


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    info = {}
    one_run(ctx, procs, "lockstep", "lock_step", "lockstep", LOCKSTEP_S, info)
    one_run(ctx, procs, "realtime", "free_running", "realtime", REALTIME_S, info)
    ctx.save_guest(info)


def host(ctx):
    info = ctx.guest(timeout_s=240)
    t = ctx.check
    for name, duration in (("lockstep", LOCKSTEP_S), ("realtime", REALTIME_S)):
        rep_path = ctx.path(name + ".alloc")
        rep = hilrun.read_kv(rep_path) if os.path.exists(rep_path) else {}
        s = hilrun.read_kv(ctx.path(name + "_fw.summary")) if os.path.exists(ctx.path(name + "_fw.summary")) else {}
        t.note(f"{name}: shim report {' '.join(f'{k}={v}' for k, v in rep.items())}; threads seen "
               f"{info.get(name + '_threads')}; iterations {s.get('iterations')} steps {s.get('steps')} state "
               f"{s.get('state')}")
        t.expect(rep, f"{name}: the allocation counter wrote its report ({rep_path})")
        t.expect(hilrun.kv_int(rep, "total_allocs") > 0,
                 f"{name}: the shim was loaded (it counted start-up allocations), total_allocs "
                 f"{rep.get('total_allocs')}")
        t.expect("auv_fw_loop" in info.get(name + "_threads", []),
                 f"{name}: auv_fw has a thread named auv_fw_loop while it runs, threads seen "
                 f"{info.get(name + '_threads')}")
        t.expect(hilrun.kv_int(rep, "allocs") == 0,
                 f"{name}: no heap allocation in auv_fw_loop after start-up, counted {rep.get('allocs')} "
                 f"({', '.join(f'{k} {v}' for k, v in rep.items() if k not in ('thread', 'allocs', 'total_allocs') and v != '0')})")
        t.expect(info.get(name + "_fw_rc") == 0, f"{name}: auv_fw exits 0 under the shim, got "
                                                 f"{info.get(name + '_fw_rc')}")
        t.expect(info.get(name + "_sim_rc") == 0, f"{name}: auv_sim exits 0, got {info.get(name + '_sim_rc')}")
        if name == "lockstep":
            # The law must have run armed. A guest pause longer than the lock-step timeouts (0.5 s,
            # config/firmware/npsauv_paper.toml [safety]) faults the firmware on stale navigation or a loop stall:
            # that is the supervisor doing its job on a starved User-Mode Linux, not a heap question, so such a
            # run passes when the law still stepped for at least 1 s of samples (then it is reported as a note).
            # Any other fault reason fails.
            steps = hilrun.kv_int(s, "steps")
            reasons = hilrun.kv_int(s, "fault_reasons")
            timing_only = reasons != 0 and (reasons & ~(NAV_STALE | LOOP_STALL)) == 0
            full = steps >= 0.9 * duration * 1000 and s.get("state") == "armed"
            starved = s.get("state") == "fault" and timing_only and steps >= 1000
            t.note(f"lockstep: fault_reasons 0x{reasons:x} faults {s.get('faults')} stalls {s.get('stalls')} "
                   f"nav_stale {s.get('nav_stale')} worst_step_us {s.get('worst_step_us')}")
            if starved:
                t.note("lockstep: the guest was starved (stale navigation / loop stall fault after "
                       f"{steps} armed steps); the loop's fault path ran under the shim too")
            t.expect(full or starved,
                     f"lockstep: auv_fw stepped the law armed (steps ≥ {0.9 * duration * 1000:.0f}, state "
                     f"armed; or ≥ 1000 steps then a timing-only fault), got {steps}, {s.get('state')}, "
                     f"fault_reasons 0x{reasons:x}")
        else:
            t.expect(hilrun.kv_int(s, "iterations") > 0, f"realtime: auv_fw iterated, got {s.get('iterations')}")


if __name__ == "__main__":
    hilrun.main(host, guest, needs=("fw", "sim", "shim"))
