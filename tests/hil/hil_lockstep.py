#!/usr/bin/python3
"""hil_lockstep.py — group a: lock-step identity (requirements: a lock-step HIL run over vcan gives
the offline run's results bit for bit, and its candump -L log decodes with the DBC; docs/realtime-and-can.md
§8).

Host: auv_offline runs the paper scenario (config/scenarios/npsauv_paper.toml), controller nn, for
DURATION_S. Bus (vcan-run): candump -L, auv_fw --timing lock_step --telemetry, auv_sim --mode lockstep
--plant-csv for the same duration (operator auto: Disarm at tick 0, Arm at 0.05 s). Host checks:
  1. auv_fw's telemetry == <offline>/nn_fw.csv and auv_sim's plant CSV == <offline>/nn_plant.csv, byte for byte;
  2. the candump log, decoded by tests/hil/dbc.py (DBC only, not the production codec): every frame has a
     known ID, its DBC length, FD/BRS as the DBC says, a right CRC, zero reserved bits, values in range, and
     each sender's alive counters go +1 mod 16 without a gap;
  3. telemetry vs bus: for every telemetry row, NavState(Tick = row tick) decodes to eta_m/nu_m to a small
     fraction of the LSB; the ThrusterCmd answering it (NavTick = row tick) carries the row's readiness and
     Cmd_i = cmd_i within the int16 quantisation (1/32767); while armed, exactly one Engaged answer per tick;
     readiness Engaged <=> state armed;
  4. ControllerStatus: State runs boot -> disarmed -> armed and never fault, agrees with the readiness of
     the ThrusterCmd sent before it, FaultFlags carry no fatal bit, Tick advances by status_every, and
     the frame count equals the summary's status_sent;
  5. auv_sim applied what was on the bus: plant CSV cmd_i = the decoded Cmd_i of the Engaged answer to
     that tick;
  6. the summaries: auv_sim ran DURATION_S x 1000 ticks, auv_fw answered them, no rejects anywhere.
DURATION_S = 8 s: 8000 lock-step round trips, about 30-90 s of bus time in User-Mode Linux on this VM
(a round trip costs 3-10 ms there), so one boot stays well under the 2-minute budget.
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hilrun  # noqa: E402

DURATION_S = 8.0
TELEMETRY_EVERY = 20  # config/firmware/npsauv_paper.toml [telemetry] every
STATUS_EVERY = 10
FATAL_CORE = 0x1 | 0x2 | 0x10  # core::kFaultNonFiniteInput | kFaultNonFiniteOutput | kFaultNoThrusters
DOF = ["x", "y", "z", "phi", "theta", "psi"]
NU = ["u", "v", "w", "p", "q", "r"]
NAV_SIGNALS = ["PosX", "PosY", "PosZ", "Roll", "Pitch", "Yaw", "VelU", "VelV", "VelW", "RateP", "RateQ", "RateR"]
OURS = {0x010, 0x100, 0x110, 0x180, 0x300}


def run_guest(ctx, duration_s, ready_timeout_s=60.0, sim_timeout_s=200, fw_stop_timeout_s=15.0, fw_env=None):
    """The CAN part of a lock-step run: candump, auv_fw (through ctx.fw_prefix, e.g. qemu-user), then auv_sim
    for duration_s; every process stopped within its bound; the outcome saved for the host part."""
    procs = hilrun.Procs(ctx.work)
    bus = hilrun.Bus(ctx.ifname)
    dump, _ = ctx.start_candump(procs)
    time.sleep(0.3)
    fw = ctx.start_fw(procs, env=fw_env)
    info = {"fw_ready": hilrun.wait_fw_ready(ctx, bus, fw, timeout=ready_timeout_s)}
    t0 = time.time()
    sim = ctx.start_sim(procs, duration_s)
    info["sim_rc"] = procs.wait(sim, sim_timeout_s)
    info["sim_seconds"] = time.time() - t0
    if info["sim_rc"] is None:
        procs.stop(sim, timeout=5)
    time.sleep(0.2)
    info["fw_rc"], info["fw_stopped"] = procs.stop(fw, timeout=fw_stop_timeout_s)
    time.sleep(0.3)
    procs.stop_logger(dump)
    bus.close()
    ctx.save_guest(info)


def guest(ctx):
    run_guest(ctx, DURATION_S)


def frames_by_id(frames):
    out = {}
    for f in frames:
        out.setdefault(f.can_id, []).append(f)
    return out


def check_log(ctx, frames, t):
    """Per-frame E2E/DBC checks and counter sequences. Returns the frames grouped by ID."""
    d = ctx.dbc
    bad = []
    for f in frames:
        if f.can_id not in OURS or f.extended or f.error or f.rtr:
            bad.append(f"unexpected frame {f.line()}")
            continue
        m = d.messages[f.can_id]
        if f.fd != m.fd or (f.fd and bool(f.flags & 1) != m.brs):
            bad.append(f"{m.name}: FD={f.fd} flags={f.flags:X}, the DBC says FD={m.fd} BRS={m.brs}: {f.line()}")
        bad += [f"{p} in {f.line()[:80]}" for p in m.check(f.data)]
    t.expect(not bad, f"every frame on the bus is a DBC frame with right length, format, CRC and ranges; "
                      f"{len(bad)} are not, first: {bad[:3]}")
    by = frames_by_id(frames)
    for can_id, fr in sorted(by.items()):
        jumps = dbc.counter_problems(fr, d.messages[can_id].name if can_id in d.messages else hex(can_id))
        t.expect(not jumps, f"0x{can_id:03X}: alive counter +1 mod 16 per frame over {len(fr)} frames; "
                            f"{len(jumps)} jumps, first (index, previous, counter): {jumps[:3]}")
    return by


def check_telemetry_vs_bus(ctx, rows, header, by, t):
    d = ctx.dbc
    col = {n: i for i, n in enumerate(header)}
    navs = {}
    nav_mismatch = []
    for f in by.get(0x110, []):
        dec = d["NavState"].decode(f.data)
        k = dec["_raw"]["Tick"]
        if k in navs and navs[k][0][2:] != f.data[2:]:  # bytes 0-1 (CRC, counter) differ on a resend
            nav_mismatch.append(k)
        navs.setdefault(k, (f.data, dec))
    t.expect(not nav_mismatch, f"a resent NavState carries the same sample; ticks resent with other data: "
                               f"{nav_mismatch[:5]}")
    answers = {}
    for f in by.get(0x100, []):
        dec = d["ThrusterCmd"].decode(f.data)
        answers.setdefault(dec["_raw"]["NavTick"], []).append(dec)
    cmd_sig = d["ThrusterCmd"].signals["Cmd0"]
    n_cmd = len([h for h in header if h.startswith("cmd_")])
    probs = []
    for r in rows:
        k = int(r[col["tick"]])
        state, readiness = int(r[col["state"]]), int(r[col["readiness"]])
        if (state == hilrun.STATE_ARMED) != (readiness == 1):
            probs.append(f"tick {k}: state {state} with readiness {readiness} (Engaged iff armed)")
        if k not in navs:
            probs.append(f"tick {k}: telemetry row but no NavState with Tick {k} on the bus")
            continue
        dec = navs[k][1]
        names = [f"eta_m_{x}" for x in DOF] + [f"nu_m_{x}" for x in NU]
        for sig, cname in zip(NAV_SIGNALS, names):
            v = float(r[col[cname]])
            lsb = d["NavState"].signals[sig].factor
            if abs(v - dec[sig]) > 1e-3 * lsb:
                probs.append(f"tick {k}: {cname} = {v} in the telemetry, NavState.{sig} on the bus decodes to "
                             f"{dec[sig]} (raw {dec['_raw'][sig]}, LSB {lsb})")
        ans = answers.get(k, [])
        if not ans:
            probs.append(f"tick {k}: no ThrusterCmd with NavTick {k} on the bus")
            continue
        a = ans[0]
        if a["Readiness"] != readiness:
            probs.append(f"tick {k}: telemetry readiness {readiness}, ThrusterCmd Readiness {a['Readiness']}")
        if state == hilrun.STATE_ARMED:
            engaged = [x for x in ans if x["Readiness"] == 1]
            if len(engaged) != 1:
                probs.append(f"tick {k}: armed, expected exactly one Engaged ThrusterCmd, saw {len(engaged)}")
        for i in range(n_cmd):
            c = float(r[col[f"cmd_{i}"]])
            got = a[f"Cmd{i}"]
            if abs(got - c) > cmd_sig.factor * (1 + 1e-9):
                probs.append(f"tick {k}: cmd_{i} = {c} in the telemetry, Cmd{i} on the bus = {got} "
                             f"(raw {a['_raw'][f'Cmd{i}']}), more than one LSB (1/32767) apart")
        for i in range(n_cmd, 8):
            if a["_raw"][f"Cmd{i}"] != 0:
                probs.append(f"tick {k}: unused slot Cmd{i} = raw {a['_raw'][f'Cmd{i}']}, expected 0")
    t.expect(rows, "auv_fw wrote telemetry rows")
    t.expect(not probs, f"telemetry agrees with the bus for all {len(rows)} rows; {len(probs)} disagreements, "
                        f"first: {probs[:4]}")
    return navs, answers


def check_plant_vs_bus(ctx, answers, t):
    """auv_sim applied what was on the bus: the plant CSV's cmd_i of tick k equals Cmd_i of the Engaged
    ThrusterCmd with NavTick k as dbc.py decodes it (raw x 1/32767, to 1e-12)."""
    header, rows = hilrun.read_csv(ctx.path("sim_plant.csv")) if os.path.exists(ctx.path("sim_plant.csv")) \
        else ([], [])
    col = {n: i for i, n in enumerate(header)}
    probs, n = [], 0
    for r in rows:
        k = int(r[col["tick"]])
        engaged = [a for a in answers.get(k, []) if a["Readiness"] == 1]
        if not engaged:
            continue
        n += 1
        for i in range(8):
            name = f"cmd_{i}"
            if name in col and abs(float(r[col[name]]) - engaged[0][f"Cmd{i}"]) > 1e-12:
                probs.append(f"tick {k}: plant {name} = {r[col[name]]}, the bus's Cmd{i} decodes to "
                             f"{engaged[0][f'Cmd{i}']}")
    t.expect(n > 0.9 * len(rows), f"plant CSV rows with an Engaged answer on the bus (> 90 % of {len(rows)}), "
                                  f"got {n}")
    t.expect(not probs, f"auv_sim applied the commands on the bus (plant cmd_i = decoded Cmd_i) in all {n} rows; "
                        f"{len(probs)} differ, first {probs[:3]}")


def check_status(ctx, frames, fw_sum, t):
    d = ctx.dbc
    states, ticks, probs = [], [], []
    readiness = [None] * len(frames)  # Readiness of the last ThrusterCmd at or before frame i
    nxt = [None] * len(frames)        # ... and of the first one at or after it
    last = None
    for i, f in enumerate(frames):
        if f.can_id == 0x100:
            last = d["ThrusterCmd"].decode(f.data)["Readiness"]
        readiness[i] = last
    last = None
    for i in range(len(frames) - 1, -1, -1):
        if frames[i].can_id == 0x100:
            last = d["ThrusterCmd"].decode(frames[i].data)["Readiness"]
        nxt[i] = last
    for i, f in enumerate(frames):
        if f.can_id != 0x300:
            continue
        s = d["ControllerStatus"].decode(f.data)
        st = s["State"]
        states.append(st)
        ticks.append(s["_raw"]["Tick"])
        armed = st == hilrun.STATE_ARMED
        # On the iteration of a transition the status may go out before that state's first command (an
        # Arm read in an iteration without a new sample sends no command): either neighbour may agree.
        if readiness[i] is not None and armed != (readiness[i] == 1) and armed != (nxt[i] == 1):
            probs.append(f"status State {hilrun.STATE_NAMES.get(st)} between ThrusterCmds with Readiness "
                         f"{readiness[i]} and {nxt[i]}")
        if s["_raw"]["FaultFlags"] & FATAL_CORE:
            probs.append(f"status FaultFlags 0x{s['_raw']['FaultFlags']:X} has a fatal core bit")
    t.expect(states, "ControllerStatus frames on the bus")
    seq = [s for i, s in enumerate(states) if i == 0 or s != states[i - 1]]
    t.expect(seq in ([0, 1, 2], [1, 2]), f"ControllerStatus.State goes boot -> disarmed -> armed, seen sequence "
                                         f"{[hilrun.STATE_NAMES.get(s, s) for s in seq]}")
    t.expect(not probs, f"ControllerStatus agrees with the commands; {len(probs)} problems, first {probs[:3]}")
    steps = {b - a for a, b in zip(ticks, ticks[1:])}
    t.expect(steps <= {STATUS_EVERY}, f"ControllerStatus.Tick advances by {STATUS_EVERY} per frame, "
                                      f"steps seen {sorted(steps)[:5]}")
    t.expect(hilrun.kv_int(fw_sum, "status_sent") == len(states),
             f"summary status_sent = frames on the bus ({len(states)}), got {fw_sum.get('status_sent')}")


def check_clean_run(ctx, by, fw_sum, sim_sum, ticks, t):
    """A clean lock-step run of `ticks` samples: every tick on the bus without a gap, every sample answered,
    armed at the end, no reject or send error in either summary."""
    t.expect(hilrun.kv_int(sim_sum, "ticks") == ticks, f"auv_sim ran {ticks} ticks, summary ticks="
                                                       f"{sim_sum.get('ticks')}")
    nav_ticks = sorted({ctx.dbc["NavState"].decode(f.data)["_raw"]["Tick"] for f in by.get(0x110, [])})
    t.expect(nav_ticks == list(range(len(nav_ticks))) and len(nav_ticks) >= ticks,
             f"NavState ticks 0..{ticks - 1} without a gap on the bus, saw {len(nav_ticks)} distinct "
             f"(first {nav_ticks[:3]}, last {nav_ticks[-3:]})")
    t.expect(hilrun.kv_int(fw_sum, "answers") >= ticks - 1,
             f"auv_fw answered every sample (≥ {ticks - 1}), summary answers={fw_sum.get('answers')}")
    t.expect(fw_sum.get("state") == "armed", f"auv_fw armed at the end, summary state={fw_sum.get('state')}")
    for k in ("nav_bad_length", "nav_bad_crc", "nav_counter_jump", "nav_out_of_range", "rx_unknown_id",
              "tx_would_block", "tx_errors", "faults", "op_rejected"):
        t.expect(hilrun.kv_int(fw_sum, k) == 0, f"auv_fw summary {k}=0 in a clean run, got {fw_sum.get(k)}")
    for k in ("cmd_bad_length", "cmd_bad_crc", "cmd_counter_jump", "cmd_out_of_range", "tx_errors"):
        t.expect(hilrun.kv_int(sim_sum, k) == 0, f"auv_sim summary {k}=0 in a clean run, got {sim_sum.get(k)}")


def host(ctx):
    t = ctx.check
    off = ctx.path("offline")
    if not ctx.reuse:
        t0 = time.time()
        r = hilrun.subprocess.run([ctx.offline, "-s", ctx.scenario, "-o", off, "-c", "nn",
                                   "--duration-s", str(DURATION_S)], capture_output=True, text=True, timeout=300)
        t.note(f"auv_offline {DURATION_S} s: exit {r.returncode} in {time.time() - t0:.1f} s")
        t.expect(r.returncode == 0, f"auv_offline exits 0, got {r.returncode}: {r.stderr[-500:]}")
    info = ctx.guest(timeout_s=240)
    t.note(f"lock-step run: {info.get('sim_seconds', 0):.1f} s on the bus for {DURATION_S} s simulated")
    t.expect(info.get("sim_rc") == 0, f"auv_sim exits 0 at the end of the duration, got {info.get('sim_rc')}")
    t.expect(info.get("fw_rc") == 0 and info.get("fw_stopped"),
             f"auv_fw exits 0 on SIGINT, got {info.get('fw_rc')} (stopped by itself: {info.get('fw_stopped')})")
    for mine, theirs in (("fw.csv", "nn_fw.csv"), ("sim_plant.csv", "nn_plant.csv")):
        a, b = ctx.path(mine), os.path.join(off, theirs)
        if t.expect(os.path.exists(a) and os.path.exists(b), f"{a} and {b} exist"):
            diff = hilrun.first_difference(a, b)
            t.expect(diff is None, f"{mine} (HIL) == {theirs} (auv_offline) byte for byte: {diff}")
    frames = dbc.parse_candump(open(ctx.path("candump.out"), encoding="utf-8").read())
    drops = hilrun.candump_drops(ctx.path("candump.out"))
    t.note(f"candump: {len(frames)} frames, {drops} dropped")
    t.expect(drops == 0, f"candump lost no frame (the log is compared with the telemetry), it reports {drops}")
    by = check_log(ctx, frames, t)
    header, rows = hilrun.read_csv(ctx.path("fw.csv")) if os.path.exists(ctx.path("fw.csv")) else ([], [])
    _, answers = check_telemetry_vs_bus(ctx, rows, header, by, t)
    check_plant_vs_bus(ctx, answers, t)
    fw_sum = hilrun.read_kv(ctx.path("fw.summary")) if os.path.exists(ctx.path("fw.summary")) else {}
    sim_sum = hilrun.read_kv(ctx.path("sim.summary")) if os.path.exists(ctx.path("sim.summary")) else {}
    check_status(ctx, frames, fw_sum, t)
    ticks = int(round(DURATION_S * 1000))
    check_clean_run(ctx, by, fw_sum, sim_sum, ticks, t)
    rows_expected = len([k for k in range(ticks) if k % TELEMETRY_EVERY == 0])
    t.expect(abs(len(rows) - rows_expected) <= 1, f"telemetry rows: one per {TELEMETRY_EVERY} ticks "
                                                  f"(≈ {rows_expected}), got {len(rows)}")
    t.note(f"summary: answers={fw_sum.get('answers')} resends={sim_sum.get('resends')} "
           f"worst_step_us={fw_sum.get('worst_step_us')}")


if __name__ == "__main__":
    hilrun.main(host, guest, needs=("fw", "sim", "offline"))
