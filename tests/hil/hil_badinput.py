#!/usr/bin/python3
"""hil_badinput.py — group d: bad input while a lock-step run goes on (requirement,
docs/protocol.md §5: random frames from cangen at high rate, frames with bad CRC, wrong DLC, counter jumps,
non-finite values — all rejected and counted, tracking continues).

Bus (vcan-run): candump -L, auv_fw (lock-step), auv_sim (lockstep, --operator none, RUN_S); the test is the
operator (Disarm at tick 1, Arm at tick 30). While armed:
  * cangen floods: random standard IDs, random data, 8 bytes, 1 ms gap (`cangen -g 1 -L 8 -n 1500`), and
    random data at the NavState ID with a wrong FD length (`cangen -f -b -I 110 -L 48 -D r -g 2 -n 500`).
    Lengths are chosen so no random frame can pass as one of ours (NavState 64, EStopArm 3, EscFeedback
    20 bytes): a random 64-byte NavState passes the CRC once in 256 and could then be taken as navigation;
  * cansend: a NavState with a bad CRC, a 48-byte NavState, a 2-byte EStopArm, an EStop with a bad CRC
    (must NOT stop the vehicle: it is not a valid frame), a NavState with a counter jump (copy of the
    simulator's latest frame, counter + 8, CRC right), an EscFeedback with a bad CRC.
Then, out of range: the NavState wire format is fixed-point int32 and cannot carry NaN or Inf; the wire's
"non-finite" is a raw value outside the DBC range (README: the encoder saturates, the decoder rejects),
e.g. INT32_MIN. Pairs are sent through the test's socket (back to back: the first frame of a pair jumps
the counter and re-syncs the channel, the second then passes the counter check and reaches the range
check; a pair is repeated until ControllerStatus.RxOutOfRange shows it counted): PosX raw 1 000 000 001
(just beyond ±100 km) and VelU raw INT32_MIN. An out-of-range sample is invalid navigation: rejected,
counted and reported, never acted on; the firmware goes on with the last valid sample (rejected and counted,
tracking continues, docs/architecture.md §7; invalid navigation that persisted would go stale and fault after
nav_timeout — firmware/app/Supervisor.hpp), so the run goes on armed to the end without a re-arm.
Checks (host):
  * the receive counters in auv_fw's summary equal what the README's receive rules (ID, length, CRC, alive
    counter with re-sync, range) give when applied by this test to the candump log of the frames auv_fw's
    kernel filter passes (standard, non-RTR IDs 0x110, 0x010, 0x180): nav_accepted, nav_bad_length,
    nav_bad_crc, nav_counter_jump, nav_out_of_range, op_accepted, op_rejected, esc_accepted, esc_rejected;
    and every injected kind was counted at least once in its counter;
  * tracking continued through the flood: every telemetry row from the Arm until the out-of-range frames
    is armed, with a position error below 0.01 m (100 x the clean run's ~1e-4 m), ControllerStatus armed
    right after the flood, no ThrusterCmd answers a NavTick the simulator did not send;
  * the out-of-range samples were counted and never reached the law (no telemetry row carries them), no
    fault (faults = 0, arms = 1), and the run completed armed (auv_sim exit 0, all RUN_S x 1000 ticks,
    telemetry rows armed to the end).
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hilrun  # noqa: E402

RUN_S = 5.0
OOR_POSX_RAW = 1_000_000_001
INT32_MIN = -(1 << 31)
POS_ERR_MAX_M = 0.01


def latest_nav(bus):
    f = bus.last(0x110)
    return bytearray(f[2]) if f else None


def cansend(ctx, info, what, can_id, data, fd):
    frame = f"{can_id:03X}##1{bytes(data).hex().upper()}" if fd else f"{can_id:03X}#{bytes(data).hex().upper()}"
    rc = subprocess.run(["cansend", ctx.ifname, frame], timeout=20).returncode
    info.setdefault("injected", []).append((what, rc))


def oor_pair(ctx, bus, signal, raw):
    """Two frames back to back: counter + 8 (a jump: re-syncs the channel), then + 9 (passes the counter
    check): both carry `signal` = raw, out of the DBC range."""
    base = latest_nav(bus)
    nav = ctx.dbc["NavState"]
    vals = nav.decode(base)["_raw"]
    c = base[1] & 0x0F
    for step in (8, 9):
        v = {k: x for k, x in vals.items() if k not in ("Crc", "AliveCounter")}
        v[signal] = raw
        bus.send(0x110, nav.encode(v, (c + step) & 0x0F, raw=True), fd=True)


def oor_counted(ctx, bus, signal, raw, target, info):
    """Send out-of-range pairs until ControllerStatus.RxOutOfRange reaches target (the simulator's next
    frame can slip between the two frames of a pair, or the monitor's latest counter be old: then the
    second frame is a counter jump, not a range reject). At most 5 pairs."""
    d = ctx.dbc
    for attempt in range(5):
        t_send = time.time()
        oor_pair(ctx, bus, signal, raw)
        r = bus.wait_for(lambda f: f[1] == 0x300 and f[0] > t_send + 0.05, 10)
        info.setdefault("oor_pairs", []).append(signal)
        if r and d["ControllerStatus"].decode(r[0][2])["_raw"]["RxOutOfRange"] >= target:
            return True
        time.sleep(0.05)
    return False


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    bus = hilrun.Bus(ctx.ifname)
    d = ctx.dbc
    info = {}
    dump, _ = ctx.start_candump(procs)
    time.sleep(0.3)
    fw = ctx.start_fw(procs)
    if not hilrun.wait_fw_ready(ctx, bus, fw):
        ctx.save_guest(info)
        return
    info["fw_ready_t"] = time.time()
    sim = ctx.start_sim(procs, RUN_S, operator="none")
    op = hilrun.EStopArmSender(ctx, bus)
    bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(d, f) >= 1, 30)
    op.send(hilrun.CMD_DISARM, via="socket")
    bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(d, f) >= 30, 30)
    info["arm_t"] = op.send(hilrun.CMD_ARM, via="socket")
    info["armed"] = bus.wait_for(lambda f: f[1] == 0x300 and f[0] > info["arm_t"] and
                                 hilrun.status_state(d, f) == hilrun.STATE_ARMED, 20) is not None
    bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(d, f) >= 200, 60)
    info["flood_t"] = time.time()
    gens = [procs.start("cangen_ids", ["cangen", ctx.ifname, "-g", "1", "-L", "8", "-n", "1500", "-i"]),
            procs.start("cangen_nav", ["cangen", ctx.ifname, "-f", "-b", "-I", "110", "-L", "48", "-D", "r",
                                       "-g", "2", "-n", "500", "-i"])]
    nav = latest_nav(bus)
    bad = bytearray(nav)
    bad[0] ^= 0x5A
    cansend(ctx, info, "NavState bad CRC", 0x110, bad, True)
    cansend(ctx, info, "NavState 48 bytes", 0x110, latest_nav(bus)[:48], True)
    cansend(ctx, info, "EStopArm 2 bytes", 0x010, op.frame(hilrun.CMD_ARM)[:2], False)
    cansend(ctx, info, "EStopArm EStop bad CRC", 0x010,
            op.frame(hilrun.CMD_ESTOP, crc=op.frame(hilrun.CMD_ESTOP)[0] ^ 0xA5), False)
    nav = latest_nav(bus)
    vals = {k: x for k, x in d["NavState"].decode(nav)["_raw"].items() if k not in ("Crc", "AliveCounter")}
    cansend(ctx, info, "NavState counter jump", 0x110, d["NavState"].encode(vals, (nav[1] + 8) & 0x0F, raw=True),
            True)
    esc = d["EscFeedback"].encode({}, 0)
    cansend(ctx, info, "EscFeedback bad CRC", 0x180, bytes([esc[0] ^ 0x33]) + esc[1:], True)
    info["cangen_rc"] = [procs.wait(g, 120) for g in gens]
    info["flood_end_t"] = time.time()
    time.sleep(0.5)
    t_chk = time.time()
    r = bus.wait_for(lambda f: f[1] == 0x300 and f[0] > t_chk, 20)
    info["state_after_flood"] = hilrun.status_state(d, r[0]) if r else None
    info["oor_t"] = time.time()
    info["oor1_counted"] = oor_counted(ctx, bus, "PosX", OOR_POSX_RAW, 1, info)
    time.sleep(0.2)
    info["oor2_counted"] = oor_counted(ctx, bus, "VelU", INT32_MIN, 2, info)
    info["oor_end_t"] = time.time()
    info["sim_rc"] = procs.wait(sim, 180)
    if info["sim_rc"] is None:
        procs.stop(sim, timeout=5)
    time.sleep(0.2)
    info["fw_rc"], _ = procs.stop(fw)
    time.sleep(0.2)
    procs.stop_logger(dump)
    bus.close()
    ctx.save_guest(info)


class RxEmulation:
    """The README's receive rules (config/can/README.md "Receive rules") applied to one channel."""

    def __init__(self, msg):
        self.msg = msg
        self.synced = False
        self.last = 0
        self.counts = dict(accepted=0, bad_length=0, bad_crc=0, counter_jump=0, out_of_range=0)

    def feed(self, data):
        m = self.msg
        if len(data) != m.length:
            self.counts["bad_length"] += 1
            return "bad_length"
        if data[0] != dbc.e2e_crc(m.id, data):
            self.counts["bad_crc"] += 1
            return "bad_crc"
        c = data[1] & 0x0F
        if self.synced and c != (self.last + 1) % 16:
            self.last = c
            self.counts["counter_jump"] += 1
            return "counter_jump"
        self.synced, self.last = True, c
        for n, s in m.signals.items():
            if n not in ("Crc", "AliveCounter") and not s.in_range(s.raw_from(data)):
                self.counts["out_of_range"] += 1
                return "out_of_range"
        self.counts["accepted"] += 1
        return "accepted"


def host(ctx):
    info = ctx.guest(timeout_s=300)
    t = ctx.check
    d = ctx.dbc
    for what, rc in info.get("injected", []):
        t.expect(rc == 0, f"cansend of '{what}' exits 0, got {rc}")
    t.expect(info.get("armed"), "auv_fw armed before the bad input")
    t.expect(info.get("cangen_rc") == [0, 0], f"both cangen floods ran to their count, exit {info.get('cangen_rc')}")
    frames = dbc.parse_candump(open(ctx.path("candump.out"), encoding="utf-8").read())
    drops = hilrun.candump_drops(ctx.path("candump.out"))
    t.expect(drops == 0, f"candump lost no frame (the log is the reference of the counts), it reports {drops}")
    first_fw = next((i for i, f in enumerate(frames) if f.can_id in (0x100, 0x300)), 0)
    chans = {0x110: RxEmulation(d["NavState"]), 0x010: RxEmulation(d["EStopArm"]),
             0x180: RxEmulation(d["EscFeedback"])}
    flood_ids = 0
    for f in frames[first_fw:]:
        if f.extended or f.rtr or f.error:
            continue
        if f.can_id in chans:
            chans[f.can_id].feed(f.data)
        elif f.can_id not in (0x100, 0x300):
            flood_ids += 1
    s = hilrun.read_kv(ctx.path("fw.summary")) if os.path.exists(ctx.path("fw.summary")) else {}
    nav, opc, esc = chans[0x110].counts, chans[0x010].counts, chans[0x180].counts
    t.note(f"candump: {len(frames)} frames, {flood_ids} with IDs nobody listens to; expected from the log: "
           f"nav {nav}, op {opc}, esc {esc}")
    t.note("auv_fw summary: " + " ".join(f"{k}={s.get(k)}" for k in (
        "nav_accepted", "nav_bad_length", "nav_bad_crc", "nav_counter_jump", "nav_out_of_range", "op_accepted",
        "op_rejected", "esc_accepted", "esc_rejected", "rx_unknown_id", "faults", "fault_reasons")))
    for key, want in (("nav_accepted", nav["accepted"]), ("nav_bad_length", nav["bad_length"]),
                      ("nav_bad_crc", nav["bad_crc"]), ("nav_counter_jump", nav["counter_jump"]),
                      ("nav_out_of_range", nav["out_of_range"]), ("op_accepted", opc["accepted"]),
                      ("op_rejected", sum(v for k, v in opc.items() if k != "accepted")),
                      ("esc_accepted", esc["accepted"]),
                      ("esc_rejected", sum(v for k, v in esc.items() if k != "accepted"))):
        t.expect(hilrun.kv_int(s, key) == want, f"summary {key} = {want} (README receive rules applied to the "
                                                f"candump log), got {s.get(key)}")
    t.expect(nav["bad_length"] >= 501 and nav["bad_crc"] >= 1 and nav["counter_jump"] >= 1 and
             nav["out_of_range"] >= 2 and opc["bad_length"] >= 1 and opc["bad_crc"] >= 1 and esc["bad_crc"] >= 1,
             f"each injected kind reached auv_fw's channels (NavState: ≥ 501 length, ≥ 1 CRC, ≥ 1 jump, ≥ 2 range; "
             f"EStopArm: ≥ 1 length, ≥ 1 CRC; EscFeedback ≥ 1 CRC): nav {nav} op {opc} esc {esc}")
    t.expect(hilrun.kv_int(s, "rx_unknown_id") == 0,
             f"rx_unknown_id = 0: auv_fw's kernel filter passes only its three IDs, got {s.get('rx_unknown_id')}")
    # Tracking through the flood.
    t.expect(info.get("state_after_flood") == hilrun.STATE_ARMED,
             f"ControllerStatus armed after the flood and the bad frames, got "
             f"{hilrun.STATE_NAMES.get(info.get('state_after_flood'))}")
    header, rows = hilrun.read_csv(ctx.path("fw.csv")) if os.path.exists(ctx.path("fw.csv")) else ([], [])
    col = {n: i for i, n in enumerate(header)}
    nav_ts = {}
    for f in frames:
        if f.can_id == 0x110 and not d["NavState"].check(f.data):
            nav_ts.setdefault(d["NavState"].decode(f.data)["_raw"]["Tick"], f.ts)
    flood_rows, probs = [], []
    for r in rows:
        k = int(r[col["tick"]])
        ts = nav_ts.get(k)
        if ts is None:
            probs.append(f"row tick {k}: no valid NavState with that Tick on the bus")
            continue
        if info.get("arm_t", 0) + 0.2 < ts < info.get("oor_t", 0):
            flood_rows.append(r)
        if abs(float(r[col["eta_m_x"]])) > 99999.0:
            probs.append(f"row tick {k}: eta_m_x {r[col['eta_m_x']]}, the out-of-range sample reached the law")
    t.expect(not probs, f"telemetry rows are valid replayed samples only; {probs[:3]}")
    flood_during = [r for r in flood_rows if float(nav_ts[int(r[col["tick"]])]) >= info.get("flood_t", 0)]
    t.expect(len(flood_during) >= 5, f"telemetry rows during the flood (≥ 5), got {len(flood_during)}")
    not_armed = [r[col["tick"]] for r in flood_rows if int(r[col["state"]]) != hilrun.STATE_ARMED]
    t.expect(not not_armed, f"armed in every row from the Arm to the out-of-range frames; not armed at ticks "
                            f"{not_armed[:5]}")
    err = max((max(abs(float(r[col[f"eta_m_{a}"]]) - float(r[col[f"eta_d_{a}"]])) for a in "xyz")
               for r in flood_rows), default=float("inf"))
    t.note(f"tracking: max position error {err:.2e} m over {len(flood_rows)} rows from the Arm to the "
           f"out-of-range frames ({len(flood_during)} during the flood)")
    t.expect(err < POS_ERR_MAX_M, f"tracking continues: position error < {POS_ERR_MAX_M} m, got {err:.3g} m")
    answered = {d["ThrusterCmd"].decode(f.data)["_raw"]["NavTick"] for f in frames
                if f.can_id == 0x100 and not d["ThrusterCmd"].check(f.data)}  # cangen may hit 0x100 too
    foreign = sorted(answered - set(nav_ts) - {0})
    t.expect(not foreign, f"no ThrusterCmd answers a NavTick the simulator did not send: {foreign[:5]}")
    # Out of range -> rejected and counted, no fault, tracking continues to the end.
    t.expect(info.get("oor1_counted") and info.get("oor2_counted"),
             f"ControllerStatus.RxOutOfRange counted the PosX and the VelU = INT32_MIN frames (pairs sent: "
             f"{info.get('oor_pairs')})")
    t.expect(hilrun.kv_int(s, "faults") == 0, f"summary faults = 0 (neither the out-of-range samples nor the "
                                              f"bad-CRC EStop stop the vehicle), got {s.get('faults')}")
    t.expect(hilrun.kv_int(s, "estops") == 0, f"summary estops = 0 (an EStop with a bad CRC is not an EStop), "
                                              f"got {s.get('estops')}")
    t.expect(info.get("sim_rc") == 0, f"auv_sim completes the run (exit 0), got {info.get('sim_rc')}")
    sim = hilrun.read_kv(ctx.path("sim.summary")) if os.path.exists(ctx.path("sim.summary")) else {}
    t.expect(hilrun.kv_int(sim, "ticks") == int(RUN_S * 1000), f"auv_sim ran {int(RUN_S * 1000)} ticks, got "
                                                               f"{sim.get('ticks')}")
    t.expect(s.get("state") == "armed" and hilrun.kv_int(s, "arms") == 1,
             f"auv_fw armed at the end without a re-arm (arms = 1), got {s.get('state')}, {s.get('arms')}")
    tail = [r for r in rows if nav_ts.get(int(r[col["tick"]]), 0) > info.get("oor_t", 1e18)]
    t.expect(tail and all(int(r[col["state"]]) == hilrun.STATE_ARMED for r in tail) and
             int(tail[-1][col["tick"]]) >= RUN_S * 1000 - 2 * 20,
             f"from the out-of-range frames on every row is armed up to the end (last tick ≥ "
             f"{RUN_S * 1000 - 40:.0f}); {len(tail)} rows, last tick {tail[-1][col['tick']] if tail else None}")
    err_tail = max((max(abs(float(r[col[f"eta_m_{a}"]]) - float(r[col[f"eta_d_{a}"]])) for a in "xyz")
                    for r in tail), default=float("inf"))
    t.expect(err_tail < POS_ERR_MAX_M, f"tracking continues after the out-of-range frames: position error < "
                                       f"{POS_ERR_MAX_M} m, got {err_tail:.3g} m")
    t.note(f"auv_sim: resends {sim.get('resends')}, cmd rejects len {sim.get('cmd_bad_length')} crc "
           f"{sim.get('cmd_bad_crc')}, rx_unknown_id {sim.get('rx_unknown_id')}")


if __name__ == "__main__":
    hilrun.main(host, guest)
