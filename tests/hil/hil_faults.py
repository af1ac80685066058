#!/usr/bin/python3
"""hil_faults.py — group e: faults — simulator killed, link down/up, e-stop, re-arm (requirement: zero
thrust within the configured bound, then a re-arm is needed; docs/architecture.md §7).

Three scenarios in one vcan-run boot, each with fresh processes, auv_fw in lock-step:
  kill     auv_sim (operator auto) is SIGKILLed while auv_fw is armed. Lock-step is chosen because its nav
           timeout (lock_step_nav_timeout_s = 0.5 s, config/firmware/npsauv_paper.toml) is far above the
           scheduling noise of User-Mode Linux (round trips of 2-30 ms on this VM), so the measured reaction
           is the configured bound and not an artefact; the free-running 20 ms bound is within UML's noise.
           Expected, from the candump log: the last NavState, then within 0.5 s + margin (0.25 s under
           UML, 0.05 s on a host vcan) a ControllerStatus State = fault and ThrusterCmd Standby zeros (and
           nothing Engaged after the last NavState's answer); auv_fw does not crash, exits 0 on SIGINT, and
           its summary says state=fault with the NavStale reason.
  link     `ip link set <if> down`, 0.2 s, `up` while armed: the summary reports link_down_events >= 1 and
           reconnects >= 1, link_up=1, and NavState/ThrusterCmd traffic resumes (answers with NavTicks past
           the outage; auv_sim completes its run). Under UML the two `ip` processes make the outage ~1 s,
           longer than the nav timeout, so auv_fw correctly faults (stale navigation); the test (operator
           --none) then sends Disarm + Arm and expects Engaged commands again: recovery to tracking.
           candump exits on ENETDOWN (can-utils 2020.11), so this scenario watches the bus through the
           test's own socket, which survives the outage.
  estop    auv_sim --operator none; the test is the operator and sends EStopArm with cansend (CRC and
           alive counter from dbc.py): Disarm, Arm -> armed and Engaged; EStop -> the next ThrusterCmd
           frames are Standby zeros and ControllerStatus is fault (at most the one answer already in
           flight is Engaged); an Arm alone does not resume (still fault, Standby, an arm refusal counted);
           Disarm then Arm resumes Engaged commands.
"""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hilrun  # noqa: E402

NAV_TIMEOUT_S = 0.5  # config/firmware/npsauv_paper.toml [safety] lock_step_nav_timeout_s


def wait_tick(ctx, bus, at_least, timeout):
    r = bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(ctx.dbc, f) >= at_least, timeout)
    return r is not None


def wait_state(ctx, bus, state, timeout, start=0):
    r = bus.wait_for(lambda f: f[1] == 0x300 and hilrun.status_state(ctx.dbc, f) == state, timeout, start)
    return r


def scenario_kill(ctx, procs, bus, info):
    dump, _ = ctx.start_candump(procs, "kill_can")
    time.sleep(0.3)
    fw = ctx.start_fw(procs, "kill_fw")
    if not hilrun.wait_fw_ready(ctx, bus, fw):
        return
    sim = ctx.start_sim(procs, 60, "kill_sim")
    info["kill_armed"] = wait_state(ctx, bus, hilrun.STATE_ARMED, 60) is not None
    info["kill_reached_tick"] = wait_tick(ctx, bus, 500, 60)
    mark = bus.count()
    sim.send_signal(signal.SIGKILL)
    info["kill_t"] = time.time()
    sim.wait()
    r = wait_state(ctx, bus, hilrun.STATE_FAULT, 10, mark)
    info["kill_fault_seen_s"] = (r[0][0] - info["kill_t"]) if r else None
    time.sleep(1.0)
    info["kill_fw_alive"] = fw.poll() is None
    info["kill_fw_rc"], info["kill_fw_stopped"] = procs.stop(fw)
    time.sleep(0.2)
    procs.stop_logger(dump)


def scenario_link(ctx, procs, bus, info):
    fw = ctx.start_fw(procs, "link_fw")
    if not hilrun.wait_fw_ready(ctx, bus, fw):
        return
    sim = ctx.start_sim(procs, 5, "link_sim", operator="none")
    op = hilrun.EStopArmSender(ctx, bus)
    wait_tick(ctx, bus, 1, 30)
    op.send(hilrun.CMD_DISARM, via="socket")
    wait_tick(ctx, bus, 40, 30)
    op.send(hilrun.CMD_ARM, via="socket")
    info["link_armed"] = wait_state(ctx, bus, hilrun.STATE_ARMED, 60) is not None
    wait_tick(ctx, bus, 800, 60)
    last = bus.last(0x110)
    info["link_tick_at_down"] = hilrun.nav_tick(ctx.dbc, last) if last else -1
    info["link_down_t"] = time.time()
    info["link_down_rc"] = subprocess.run(["ip", "link", "set", ctx.ifname, "down"], timeout=20).returncode
    time.sleep(0.2)
    info["link_up_rc"] = subprocess.run(["ip", "link", "set", ctx.ifname, "up"], timeout=20).returncode
    info["link_up_t"] = time.time()
    t_up = info["link_up_t"]
    # Frames carry kernel receive times: "after the link came up" is a time comparison (the monitor may lag).
    r = bus.wait_for(lambda f: f[1] == 0x100 and f[0] > t_up, 20)
    info["link_resumed_s"] = (r[0][0] - t_up) if r else None
    # The state once the nav timeout has passed since the link came up (a stale fault would show by then).
    r = bus.wait_for(lambda f: f[1] == 0x300 and f[0] > t_up + NAV_TIMEOUT_S + 0.2, 20)
    info["link_state_after"] = hilrun.status_state(ctx.dbc, r[0]) if r else None
    if info["link_state_after"] != hilrun.STATE_ARMED:
        # Recovery to tracking: an outage longer than the nav timeout faults the firmware (correctly); the
        # operator's Disarm + Arm must bring it back to armed, Engaged commands.
        t_dis = time.time()
        op.send(hilrun.CMD_DISARM, via="socket")
        bus.wait_for(lambda f: f[1] == 0x300 and f[0] > t_dis and
                     hilrun.status_state(ctx.dbc, f) == hilrun.STATE_DISARMED, 20)
        time.sleep(0.1)
        op.send(hilrun.CMD_ARM, via="socket")
    t_arm = time.time()
    r = bus.wait_for(lambda f: f[1] == 0x100 and f[0] > t_arm and
                     ctx.dbc["ThrusterCmd"].decode(f[2])["Readiness"] == 1, 20)
    info["link_engaged_again"] = r is not None
    info["link_sim_rc"] = procs.wait(sim, 120)
    if info["link_sim_rc"] is None:
        procs.stop(sim, timeout=5)
    time.sleep(0.2)
    info["link_fw_rc"], info["link_fw_stopped"] = procs.stop(fw)
    navs = [f[0] for f in bus.since(0, 0x110)]
    gaps = [(b - a, a) for a, b in zip(navs, navs[1:])]
    info["link_nav_gap_s"], info["link_nav_gap_at"] = max(gaps) if gaps else (None, None)
    bus.dump(ctx.path("link_bus.log"))


def scenario_estop(ctx, procs, bus, info):
    dump, _ = ctx.start_candump(procs, "estop_can")
    time.sleep(0.3)
    fw = ctx.start_fw(procs, "estop_fw")
    if not hilrun.wait_fw_ready(ctx, bus, fw):
        return
    sim = ctx.start_sim(procs, 6, "estop_sim", operator="none")
    op = hilrun.EStopArmSender(ctx)
    steps = {}
    wait_tick(ctx, bus, 1, 30)
    op.send(hilrun.CMD_DISARM)
    wait_tick(ctx, bus, 40, 30)
    mark = bus.count()
    op.send(hilrun.CMD_ARM)
    steps["armed"] = wait_state(ctx, bus, hilrun.STATE_ARMED, 20, mark) is not None
    last = bus.last(0x110)
    k = hilrun.nav_tick(ctx.dbc, last) if last else 0
    wait_tick(ctx, bus, k + 300, 60)
    mark = bus.count()
    op.send(hilrun.CMD_ESTOP)
    steps["fault_after_estop"] = wait_state(ctx, bus, hilrun.STATE_FAULT, 20, mark) is not None
    last = bus.last(0x110)
    k = hilrun.nav_tick(ctx.dbc, last) if last else 0
    wait_tick(ctx, bus, k + 300, 60)
    op.send(hilrun.CMD_ARM)  # an Arm alone: must not resume
    last = bus.last(0x110)
    k = hilrun.nav_tick(ctx.dbc, last) if last else 0
    wait_tick(ctx, bus, k + 300, 60)
    mark = bus.count()
    op.send(hilrun.CMD_DISARM)
    steps["disarmed"] = wait_state(ctx, bus, hilrun.STATE_DISARMED, 20, mark) is not None
    last = bus.last(0x110)
    k = hilrun.nav_tick(ctx.dbc, last) if last else 0
    wait_tick(ctx, bus, k + 50, 60)
    mark = bus.count()
    op.send(hilrun.CMD_ARM)
    steps["rearmed"] = wait_state(ctx, bus, hilrun.STATE_ARMED, 20, mark) is not None
    info["estop_steps"] = steps
    info["estop_sent"] = op.sent
    info["estop_sim_rc"] = procs.wait(sim, 120)
    if info["estop_sim_rc"] is None:
        procs.stop(sim, timeout=5)
    time.sleep(0.2)
    info["estop_fw_rc"], info["estop_fw_stopped"] = procs.stop(fw)
    time.sleep(0.2)
    procs.stop_logger(dump)


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    info = {}
    for name, fn in (("kill", scenario_kill), ("link", scenario_link), ("estop", scenario_estop)):
        t0 = time.time()
        bus = hilrun.Bus(ctx.ifname)  # a fresh recording per scenario (ticks start again at 0)
        try:
            fn(ctx, procs, bus, info)
        finally:
            procs.stop_all()
            bus.close()
            info[name + "_seconds"] = time.time() - t0
            ctx.save_guest(info)


def summary(ctx, name):
    p = ctx.path(name + ".summary")
    return hilrun.read_kv(p) if os.path.exists(p) else {}


def log(ctx, name):
    p = ctx.path(name + "dump.out")
    return dbc.parse_candump(open(p, encoding="utf-8").read()) if os.path.exists(p) else []


def standby_zeros(dec):
    return dec["Readiness"] == 0 and all(dec["_raw"][f"Cmd{i}"] == 0 for i in range(8))


def check_kill(ctx, info, t):
    d = ctx.dbc
    margin = 0.05 if info.get("backend") == "host" else 0.25
    t.expect(info.get("kill_armed"), "kill: auv_fw armed (ControllerStatus armed) before the kill")
    t.expect(info.get("kill_fw_alive"), "kill: auv_fw still running 1 s after the fault (no crash)")
    t.expect(info.get("kill_fw_rc") == 0 and info.get("kill_fw_stopped"),
             f"kill: auv_fw exits 0 on SIGINT, got {info.get('kill_fw_rc')}")
    s = summary(ctx, "kill_fw")
    t.expect(s.get("state") == "fault", f"kill: summary state=fault, got {s.get('state')}")
    t.expect(hilrun.kv_int(s, "fault_reasons", 0) & hilrun.REASON_NAV_STALE,
             f"kill: fault_reasons has NavStale (bit 8), got {s.get('fault_reasons')}")
    frames = log(ctx, "kill_can")
    navs = [f for f in frames if f.can_id == 0x110]
    if not t.expect(navs, "kill: NavState frames in the candump log"):
        return
    t_last = navs[-1].ts
    after = [f for f in frames if f.ts > t_last]
    cmds = [(f.ts, d["ThrusterCmd"].decode(f.data)) for f in after if f.can_id == 0x100]
    stats = [(f.ts, d["ControllerStatus"].decode(f.data)) for f in after if f.can_id == 0x300]
    last_tick = d["NavState"].decode(navs[-1].data)["_raw"]["Tick"]
    late_engaged = [c for ts, c in cmds if c["Readiness"] == 1 and c["_raw"]["NavTick"] != last_tick]
    t.expect(not late_engaged, f"kill: no Engaged ThrusterCmd after the last NavState except its own answer, "
                               f"saw {len(late_engaged)}")
    fault = next((ts for ts, s_ in stats if s_["State"] == hilrun.STATE_FAULT), None)
    standby = next((ts for ts, c in cmds if standby_zeros(c)), None)
    bound = NAV_TIMEOUT_S + margin
    for what, ts in (("ControllerStatus State=fault", fault), ("ThrusterCmd Standby zeros", standby)):
        if t.expect(ts is not None, f"kill: {what} on the bus after the last NavState"):
            dt = ts - t_last
            t.note(f"kill: {what} {dt * 1000:.0f} ms after the last NavState (bound {NAV_TIMEOUT_S * 1000:.0f} ms "
                   f"+ {margin * 1000:.0f} ms margin)")
            t.expect(NAV_TIMEOUT_S - 0.1 <= dt <= bound,
                     f"kill: {what} within [{NAV_TIMEOUT_S - 0.1:.2f}, {bound:.2f}] s of the last NavState "
                     f"(lock_step_nav_timeout_s), measured {dt:.3f} s")
    if standby is not None:
        nonzero = [c for ts, c in cmds if ts >= standby and not standby_zeros(c)]
        t.expect(not nonzero, f"kill: every ThrusterCmd after the first Standby is Standby zeros, "
                              f"{len(nonzero)} are not")


def check_link(ctx, info, t):
    t.expect(info.get("link_down_rc") == 0 and info.get("link_up_rc") == 0,
             f"link: ip link set down/up work (exit {info.get('link_down_rc')}/{info.get('link_up_rc')})")
    t.expect(info.get("link_resumed_s") is not None,
             f"link: ThrusterCmd answers past NavTick {info.get('link_tick_at_down')} + 5 after the link came "
             f"up (traffic resumes), none within 20 s")
    if info.get("link_resumed_s") is not None:
        t.note(f"link: traffic resumed {info['link_resumed_s'] * 1000:.0f} ms after `ip link set up`")
    t.expect(info.get("link_sim_rc") == 0, f"link: auv_sim completes its run (exit 0), got {info.get('link_sim_rc')}")
    t.expect(info.get("link_fw_rc") == 0, f"link: auv_fw exits 0, got {info.get('link_fw_rc')}")
    s = summary(ctx, "link_fw")
    t.expect(hilrun.kv_int(s, "link_down_events") >= 1,
             f"link: summary link_down_events >= 1, got {s.get('link_down_events')}")
    t.expect(hilrun.kv_int(s, "reconnects") >= 1, f"link: summary reconnects >= 1, got {s.get('reconnects')}")
    t.expect(s.get("link_up") == "1", f"link: summary link_up=1 at the end, got {s.get('link_up')}")
    t.note(f"link: outage {info.get('link_up_t', 0) - info.get('link_down_t', 0):.2f} s from `ip link set down` "
           f"to `up` returning; longest NavState gap {info.get('link_nav_gap_s') or 0:.2f} s; state after "
           f"{hilrun.STATE_NAMES.get(info.get('link_state_after'))}; fault_reasons {s.get('fault_reasons')}")
    if info.get("link_state_after") != hilrun.STATE_ARMED:
        # auv_fw reopens its socket on a 100 ms retry after the link is back, so its own gap can exceed the
        # bus's by up to that much (+ UML latency): a fault needs a bus gap > nav timeout - 0.15 s.
        t.expect((info.get("link_nav_gap_s") or 0) > NAV_TIMEOUT_S - 0.15,
                 f"link: a fault after the outage only when navigation was away about as long as the nav "
                 f"timeout ({NAV_TIMEOUT_S} s - 0.15 s reconnect allowance); longest NavState gap on the bus "
                 f"{info.get('link_nav_gap_s')} s")
    t.expect(info.get("link_engaged_again"), "link: after the outage auv_fw tracks again (Engaged ThrusterCmds; "
                                            "after Disarm + Arm when the outage faulted it)")
    t.expect(s.get("state") == "armed", f"link: auv_fw armed at the end of the run, got {s.get('state')}")


def check_estop(ctx, info, t):
    d = ctx.dbc
    steps = info.get("estop_steps", {})
    for k, what in (("armed", "Disarm, Arm -> armed"), ("fault_after_estop", "EStop -> ControllerStatus fault"),
                    ("disarmed", "Disarm after the fault -> disarmed"), ("rearmed", "then Arm -> armed again")):
        t.expect(steps.get(k), f"estop: {what} (seen on the bus within 20 s)")
    frames = log(ctx, "estop_can")
    ops = [(f, d["EStopArm"].decode(f.data)) for f in frames if f.can_id == 0x010]
    t.expect([o["Command"] for _, o in ops] == [0, 1, 2, 1, 0, 1],
             f"estop: the test's EStopArm frames on the bus: Disarm Arm EStop Arm Disarm Arm, seen "
             f"{[o['Command'] for _, o in ops]}")
    if len(ops) != 6:
        return
    t.expect(all(not d["EStopArm"].check(f.data) for f, _ in ops) and
             not dbc.counter_problems([f for f, _ in ops], "EStopArm"),
             "estop: the test's EStopArm frames have right CRCs and consecutive counters (dbc.py)")
    ts = [f.ts for f, _ in ops]
    cmds = [(f.ts, d["ThrusterCmd"].decode(f.data)) for f in frames if f.can_id == 0x100]
    stats = [(f.ts, d["ControllerStatus"].decode(f.data)["State"]) for f in frames if f.can_id == 0x300]

    def between(seq, a, b):
        return [x for tt, x in seq if a < tt < b]

    armed_cmds = between(cmds, ts[1], ts[2])
    t.expect(any(c["Readiness"] == 1 for c in armed_cmds), "estop: Engaged ThrusterCmds while armed before the EStop")
    after_estop = between(cmds, ts[2], ts[4])
    engaged = [c for c in after_estop if c["Readiness"] == 1]
    t.expect(len(engaged) <= 1 and all(c["Readiness"] == 0 for c in after_estop[1:]),
             f"estop: after the EStop frame every ThrusterCmd is Standby (at most the one answer in flight "
             f"Engaged); {len(engaged)} Engaged of {len(after_estop)}")
    t.expect(all(standby_zeros(c) for c in after_estop[len(engaged):]),
             "estop: the Standby commands after the EStop are all zero")
    first = next((tt for tt, c in cmds if tt > ts[2] and standby_zeros(c)), None)
    if first is not None:
        t.note(f"estop: first Standby zero ThrusterCmd {(first - ts[2]) * 1000:.1f} ms after the EStop frame")
    st_after = between(stats, ts[2] + 0.05, ts[4])
    t.expect(st_after and all(s == hilrun.STATE_FAULT for s in st_after),
             f"estop: ControllerStatus fault from the EStop until the Disarm (also after the lone Arm), seen "
             f"{sorted(set(st_after))}")
    alone = between(cmds, ts[3], ts[4])
    t.expect(alone and all(standby_zeros(c) for c in alone),
             f"estop: an Arm alone does not resume: {len(alone)} ThrusterCmds between it and the Disarm, "
             f"{sum(1 for c in alone if not standby_zeros(c))} not Standby zeros")
    resumed = [c for tt, c in cmds if tt > ts[5] and c["Readiness"] == 1]
    t.expect(len(resumed) > 10, f"estop: Disarm then Arm resumes Engaged commands, {len(resumed)} Engaged after")
    s = summary(ctx, "estop_fw")
    t.expect(hilrun.kv_int(s, "estops") == 1, f"estop: summary estops=1, got {s.get('estops')}")
    t.expect(hilrun.kv_int(s, "arms") == 2, f"estop: summary arms=2, got {s.get('arms')}")
    t.expect(hilrun.kv_int(s, "arm_refusals") >= 1, f"estop: summary arm_refusals >= 1 (the lone Arm), got "
                                                     f"{s.get('arm_refusals')}")
    t.expect(s.get("state") == "armed", f"estop: summary state=armed at the end, got {s.get('state')}")
    t.expect(info.get("estop_sim_rc") == 0, f"estop: auv_sim completes (exit 0), got {info.get('estop_sim_rc')}")
    t.expect(info.get("estop_fw_rc") == 0, f"estop: auv_fw exits 0, got {info.get('estop_fw_rc')}")


def host(ctx):
    info = ctx.guest(timeout_s=300)
    t = ctx.check
    for n in ("kill", "link", "estop"):
        t.note(f"{n}: {info.get(n + '_seconds', 0):.1f} s")
    check_kill(ctx, info, t)
    check_link(ctx, info, t)
    check_estop(ctx, info, t)


if __name__ == "__main__":
    hilrun.main(host, guest)
