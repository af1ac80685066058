#!/usr/bin/python3
"""hil_soak.py — group soak: auv_fw and auv_sim in lock-step over vcan for a long run (10 simulated minutes,
600 000 round trips, by default), on the offline soak's scenario (config/scenarios/npsauv_vehicle_current_noise.toml
with its firmware config/firmware/npsauv_vehicle.toml; tests/soak/soak.cmake), and afterwards every count, row
and weight accounted for.

Host: auv_offline runs the same scenario for the same duration (nn, CSVs and --window-s). Bus (vcan-run, one
boot): the test's kernel-counting peer (below), candump -L (--peer candump, the default), auv_fw --timing
lock_step --telemetry, auv_sim --mode lockstep --plant-csv; auv_fw's resident memory sampled every few seconds.
Host checks:
  1. the run: auv_sim completed DURATION x 1000 ticks and exits 0, auv_fw exits 0 on SIGINT, armed at the end;
  2. counters: every sample answered exactly once (auv_fw answers = auv_sim ticks = auv_sim's applied +
     standby commands); per CAN ID, what one side sent = what the other accepted (+ rejected) = what the
     kernel delivered to the peer = what candump logged: NavState (auv_sim nav_sent = auv_fw nav_accepted),
     EStopArm (operator_frames = op_accepted), EscFeedback (esc_feedback_sent = esc_accepted); auv_fw's own
     frames, which it sends before and after auv_sim runs: ControllerStatus status_sent = on the bus, auv_sim's
     status_frames within what it could hear (listened()), ThrusterCmd on the bus (auv_fw's summary has no
     sent count for it) = auv_sim's cmd_accepted up to the answer to the last tick + auv_fw's Standby on exit;
     the interface's tx_packets = the sum over the five IDs (no other frame); every reject, drop, overflow,
     would-block, link, stale and fault counter 0;
  3. the bus (candump): every frame a DBC frame with its length, format, CRC and reserved bits (the DBC ranges
     on every frame of a telemetry tick and every low-rate frame), each sender's alive counters +1 mod 16
     without a gap, NavState ticks 0..N-1 each sent 1 + (its resends) times, exactly one Engaged ThrusterCmd
     per tick from the first Engaged one to the end, ControllerStatus boot -> disarmed -> armed with its Tick
     advancing by status_every; the telemetry and plant CSV rows agree with the frames of their ticks
     (hil_lockstep.py's checks on those ticks);
  4. the telemetry file: one complete row per TELEMETRY_EVERY answered samples, tick column 0, 20, 40, ...
     without a gap or a repeat up to the last tick, rows = the summary's telemetry_rows, telemetry_dropped = 0,
     every value finite; the plant CSV: one row per TELEMETRY_EVERY ticks, rows = plant_rows;
  5. the soak rules: the weights bounded (second half of the run against the first) and auv_fw's memory flat;
     with two windows after the transient, a per-window table of the HIL run (weights, tracking error against
     the navigation solution and against the true state, non-finite values, auv_fw's resident memory, rejects,
     fault rows) checked by tests/soak/check_soak.py, the offline soak's own checker (GROWTH_TOLERANCE);
  6. the offline identity: telemetry == <offline>/nn_fw.csv and plant CSV == <offline>/nn_plant.csv byte for byte.

The kernel-counting peer: one CAN_RAW socket per ID of the schedule, filter (ID, 0x800007FF) — a mask no
other program here uses, so its receivers are told apart in /proc/net/can/rcvlist_fil — that is never read
(minimum SO_RCVBUF). The kernel counts each delivery to it ("matches") before the full queue refuses the
frame, so it counts every frame on the bus per ID at almost no cost, independent of both programs and of
candump. --peer kernel runs it alone, without candump's 1.3 million logged frames (their cost was within the
noise of the machine's load here: tests/hil/README.md).

Options of this script (on top of hilrun.py's): --duration-s (default 600), --window-s (check_soak.py's
window, default 270 s, after the scenario's 60 s transient: two windows in 10 minutes; a run with fewer than
two is checked by the two-halves weight rule and the memory rule alone), --peer candump|kernel, --no-offline
(skip the identity, e.g. for a by-hand run).
"""
import argparse
import bisect
import json
import math
import os
import socket
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hil_lockstep  # noqa: E402
import hilrun  # noqa: E402

SCENARIO = "config/scenarios/npsauv_vehicle_current_noise.toml"  # what tests/soak/soak.cmake runs
FW_CONFIG = "config/firmware/npsauv_vehicle.toml"                # the scenario's firmware
TELEMETRY_EVERY = 20  # config/firmware/npsauv_paper.toml [telemetry] every (npsauv_vehicle.toml includes it)
STATUS_EVERY = 10     # ... status_every
CSV_PERIOD_TICKS = TELEMETRY_EVERY  # auv_sim writes a plant row every [telemetry] every ticks (sim_host/can/main/auv_sim.cpp)
TRANSIENT_S = 60.0      # the scenario's transient_s
RSS_PERIOD_S = 5.0      # [s] auv_fw's VmRSS sampled this often in the guest
WEIGHT_TOLERANCE = 1.01       # check_soak.py's --weight-tolerance default
MEMORY_TOLERANCE_KIB = 1024   # check_soak.py's --memory-tolerance-kib default
# check_soak.py's --growth-tolerance for this run's windows. Its default 1.25 is for hour windows (make soak).
# Over 270 s windows the error against the true state follows the navigation drift (Gauss-Markov, 60 s in
# position, 30 s in attitude; the scenario's [noise]): auv_offline's own 600 s run of this scenario has a
# last/first ratio of 1.35 in theta and 1.17 in y (0.93-0.99 against the navigation solution), a random
# process and not a growing error; 1.5 still fails an error that doubles.
GROWTH_TOLERANCE = 1.5
# Wall-time bound of the CAN part per simulated second: a round trip costs 0.2-10 ms in User-Mode Linux on this
# 2-core VM (tests/hil/README.md), 1000 per simulated second; 12 s per simulated second is above the worst seen.
BOUND_S_PER_SIM_S = 12.0
OURS = (0x010, 0x100, 0x110, 0x180, 0x300)
PEER_MASK = 0x800007FF  # CAN_EFF_FLAG | CAN_SFF_MASK: standard frames of one ID, RTR or not; the HAL always adds
#                         CAN_RTR_FLAG (hal/linux/SocketCanPort.cpp), candump sets no filter
DOF = ["x", "y", "z", "phi", "theta", "psi"]
WRAPPED = {"phi", "psi"}  # core::trackingError wraps roll and yaw (firmware/core/Kinematics.cpp)


def own_options():
    """This script's options, taken out of sys.argv before hilrun.main parses the common ones."""
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("--duration-s", type=float, default=600.0)
    ap.add_argument("--window-s", type=float, default=270.0)
    ap.add_argument("--peer", choices=["candump", "kernel"], default="candump")
    ap.add_argument("--no-offline", action="store_true")
    opts, rest = ap.parse_known_args(sys.argv[1:])
    sys.argv[1:] = rest
    return opts


def setup(ctx):
    ctx.scenario = os.path.join(ctx.source, SCENARIO)
    ctx.fw_config = os.path.join(ctx.source, FW_CONFIG)


# ---------------------------------------------------------------------------------------------------------
# The CAN part (inside vcan-run).

class KernelPeer:
    """One never-read CAN_RAW socket per ID; the kernel's per-receiver match counts are the frame counts."""

    def __init__(self, ifname):
        self.ifname = ifname
        self.socks = []
        for can_id in OURS:
            s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 0)  # the kernel's minimum
            s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER, struct.pack("=II", can_id, PEER_MASK))
            s.bind((ifname,))
            self.socks.append(s)

    def counts(self):
        """{ID: matches} of this peer's receivers, from /proc/net/can/rcvlist_fil."""
        out = {}
        with open("/proc/net/can/rcvlist_fil", encoding="utf-8") as f:
            for line in f:
                p = line.split()
                if len(p) >= 7 and p[0] == self.ifname and p[2].lower() == f"{PEER_MASK:08x}":
                    out[int(p[1], 16)] = out.get(int(p[1], 16), 0) + int(p[5])
        return out

    def close(self):
        for s in self.socks:
            s.close()


def if_stat(ifname, name):
    try:
        with open(f"/sys/class/net/{ifname}/statistics/{name}", encoding="utf-8") as f:
            return int(f.read())
    except (OSError, ValueError):
        return -1


def vm_rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status", encoding="utf-8") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return 0


def guest(ctx):
    setup(ctx)
    with open(ctx.path("plan.json"), encoding="utf-8") as f:
        plan = json.load(f)
    procs = hilrun.Procs(ctx.work)
    info = {"plan": plan, "tx_packets_start": if_stat(ctx.ifname, "tx_packets")}
    peer = KernelPeer(ctx.ifname)
    dump = None
    if plan["peer"] == "candump":
        dump, _ = ctx.start_candump(procs)
    bus = hilrun.Bus(ctx.ifname)  # only to see auv_fw come up; closed before the run
    time.sleep(0.3)
    fw = ctx.start_fw(procs)
    info["fw_ready"] = hilrun.wait_fw_ready(ctx, bus, fw, timeout=60.0)
    bus.close()
    bus.rx.close()
    bus.tx.close()
    info["peer_at_launch"] = {f"0x{k:03X}": v for k, v in sorted(peer.counts().items())}
    t0 = info["sim_launch_t"] = time.time()
    sim = ctx.start_sim(procs, plan["duration_s"], extra=["--peer-wait-s", "30"])
    rss = []  # (seconds since the start of auv_sim, auv_fw's VmRSS [KiB])
    deadline = t0 + plan["sim_bound_s"]
    while sim.poll() is None and time.time() < deadline:
        rss.append((time.time() - t0, vm_rss_kib(fw.pid)))
        procs.wait(sim, RSS_PERIOD_S)
    info["sim_rc"] = sim.poll()
    info["sim_exit_t"] = time.time()
    info["peer_at_exit"] = {f"0x{k:03X}": v for k, v in sorted(peer.counts().items())}
    info["sim_seconds"] = time.time() - t0
    if info["sim_rc"] is None:
        procs.stop(sim, timeout=5)
    rss.append((time.time() - t0, vm_rss_kib(fw.pid)))
    info["fw_rss_kib"] = rss
    time.sleep(0.2)
    info["fw_rc"], info["fw_stopped"] = procs.stop(fw, timeout=30.0)
    if dump is not None:
        t1 = time.time()
        procs.stop_logger(dump, timeout=600.0)  # candump may be far behind the bus in UML
        info["candump_drain_s"] = time.time() - t1
    info["peer_counts"] = {f"0x{k:03X}": v for k, v in sorted(peer.counts().items())}
    info["tx_packets_end"] = if_stat(ctx.ifname, "tx_packets")
    peer.close()
    ctx.save_guest(info)


# ---------------------------------------------------------------------------------------------------------
# The checks (host).

def crc_table():
    """CRC-8/SAE-J1850 as a byte table, built from and checked against dbc.crc8_j1850 (the DBC's CRC)."""
    table = []
    for i in range(256):
        crc = i
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
        table.append(crc)
    return table


def make_crc():
    table = crc_table()

    def e2e(can_id, data):
        crc = 0xFF
        for b in (can_id & 0xFF, (can_id >> 8) & 0xFF):
            crc = table[crc ^ b]
        for b in data[1:]:
            crc = table[crc ^ b]
        return crc ^ 0xFF
    return e2e


class BusScan:
    """One pass over the candump log: per-ID counts, E2E and DBC checks, counter sequences, the NavState
    ticks and ThrusterCmd answers, ControllerStatus, and the frames of telemetry ticks kept for the row checks."""

    def __init__(self, ctx, ticks):
        self.d = ctx.dbc
        self.ticks = ticks
        self.counts = {}
        self.bad = []
        self.nbad = 0
        self.jumps = {}
        self.prev_counter = {}
        self.nav_sends = bytearray(ticks)      # NavState frames per tick (saturating at 255)
        self.nav_outside = []                  # Tick values outside 0..ticks-1
        self.engaged = bytearray(ticks)        # Engaged ThrusterCmds per NavTick
        self.answers_any = bytearray(ticks)    # ThrusterCmds of any readiness per NavTick
        self.kept = {0x110: [], 0x100: []}     # frames of ticks % TELEMETRY_EVERY == 0
        self.status_states = []
        self.status_ticks_bad = []
        self.status_fatal = []
        self.last_status_tick = None
        self.others = 0
        self.ts = {0x100: [], 0x300: []}  # kernel times (candump -L) of auv_fw's frames, for the brackets
        self.first_sim_ts = None          # auv_sim's first frame (EStopArm Disarm or NavState 0)
        self.last_answer_ts = None        # the ThrusterCmd answering the last tick
        self.after_last = []              # ThrusterCmds after that answer: auv_fw's Standby on SIGINT

    def problem(self, text):
        self.nbad += 1
        if len(self.bad) < 5:
            self.bad.append(text)

    def scan(self, path, e2e):
        nav, cmd, st = self.d["NavState"], self.d["ThrusterCmd"], self.d["ControllerStatus"]
        s_tick, s_navtick, s_ready = nav.signals["Tick"], cmd.signals["NavTick"], cmd.signals["Readiness"]
        s_state, s_stick, s_flags = st.signals["State"], st.signals["Tick"], st.signals["FaultFlags"]
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if not line.startswith("("):
                    continue
                fr = dbc.parse_candump_line(line)
                if fr is None:
                    self.problem(f"unparsable line {line[:80]!r}")
                    continue
                cid = fr.can_id
                if cid not in self.d.messages or fr.extended or fr.error or fr.rtr:
                    self.others += 1
                    self.problem(f"unexpected frame {fr.line()[:80]}")
                    continue
                self.counts[cid] = self.counts.get(cid, 0) + 1
                if cid in self.ts:
                    self.ts[cid].append(fr.ts)
                elif self.first_sim_ts is None and cid in (0x010, 0x110):
                    self.first_sim_ts = fr.ts
                m = self.d.messages[cid]
                data = fr.data
                if len(data) != m.length or fr.fd != m.fd or (fr.fd and bool(fr.flags & 1) != m.brs):
                    self.problem(f"{m.name}: length {len(data)} FD={fr.fd} flags={fr.flags:X}, the DBC says "
                                 f"{m.length} FD={m.fd} BRS={m.brs}")
                    continue
                if data[0] != e2e(cid, data) or data[1] & 0xF0:
                    self.problem(f"{m.name}: CRC/reserved bits wrong in {fr.line()[:80]}")
                c = data[1] & 0x0F
                p = self.prev_counter.get(cid)
                if p is not None and c != (p + 1) % 16:
                    j = self.jumps.setdefault(cid, [])
                    if len(j) < 100:
                        j.append((self.counts[cid] - 1, p, c))
                self.prev_counter[cid] = c
                if cid == 0x110:
                    k = s_tick.raw_from(data)
                    if 0 <= k < self.ticks:
                        self.nav_sends[k] = min(255, self.nav_sends[k] + 1)
                    else:
                        self.nav_outside.append(k)
                    if k % TELEMETRY_EVERY == 0:
                        self.kept[0x110].append(fr)
                        self.full_check(m, fr)
                elif cid == 0x100:
                    k = s_navtick.raw_from(data)
                    if self.last_answer_ts is not None:
                        self.after_last.append(fr)
                    elif k == self.ticks - 1:
                        self.last_answer_ts = fr.ts
                    if 0 <= k < self.ticks:
                        self.answers_any[k] = min(255, self.answers_any[k] + 1)
                        if s_ready.raw_from(data) == 1:
                            self.engaged[k] = min(255, self.engaged[k] + 1)
                    if k % TELEMETRY_EVERY == 0:
                        self.kept[0x100].append(fr)
                        self.full_check(m, fr)
                else:
                    self.full_check(m, fr)
                    if cid == 0x300:
                        state = s_state.raw_from(data)
                        if not self.status_states or self.status_states[-1] != state:
                            self.status_states.append(state)
                        tk = s_stick.raw_from(data)
                        if self.last_status_tick is not None and tk - self.last_status_tick != STATUS_EVERY \
                                and len(self.status_ticks_bad) < 5:
                            self.status_ticks_bad.append((self.last_status_tick, tk))
                        self.last_status_tick = tk
                        if s_flags.raw_from(data) & hil_lockstep.FATAL_CORE and len(self.status_fatal) < 5:
                            self.status_fatal.append(fr.line()[:80])

    def full_check(self, m, fr):
        for p in m.check(fr.data):
            self.problem(f"{p} in {fr.line()[:80]}")


def s_raw(ctx, frame, signal):
    return ctx.dbc.messages[frame.can_id].signals[signal].raw_from(frame.data)


def check_bus(ctx, t, ticks, fw_sum, sim_sum, rows, header):
    path = ctx.path("candump.out")
    if not t.expect(os.path.exists(path), f"{path} exists (--peer candump)"):
        return None
    e2e = make_crc()
    probe = bytes(range(64))
    t.expect(all(e2e(i, probe[:n]) == dbc.e2e_crc(i, probe[:n]) for i in OURS for n in (3, 16, 64)),
             "the table CRC equals tests/hil/dbc.py's bitwise CRC-8/SAE-J1850")
    t0 = time.time()
    drops = hilrun.candump_drops(path)
    s = BusScan(ctx, ticks)
    s.scan(path, e2e)
    total = sum(s.counts.values())
    t.note(f"candump: {total} frames ({os.path.getsize(path) / 1e6:.0f} MB), {drops} dropped, per ID "
           + ", ".join(f"0x{k:03X} {v}" for k, v in sorted(s.counts.items())) + f"; scanned in {time.time() - t0:.0f} s")
    t.expect(drops == 0, f"candump lost no frame, it reports {drops}")
    t.expect(s.nbad == 0, f"every frame on the bus is a DBC frame with right length, format, CRC, reserved bits "
                          f"(and ranges on the checked ones); {s.nbad} are not, first: {s.bad}")
    for cid, j in sorted(s.jumps.items()):
        t.expect(False, f"0x{cid:03X}: alive counter +1 mod 16 per frame; jumps (index, previous, counter), first: "
                        f"{j[:3]}")
    resends = hilrun.kv_int(sim_sum, "resends")
    missing = [k for k in range(ticks) if s.nav_sends[k] == 0]
    t.expect(not missing and not s.nav_outside,
             f"NavState ticks 0..{ticks - 1} all on the bus and none else; missing {len(missing)} (first "
             f"{missing[:3]}), outside {s.nav_outside[:3]}")
    t.expect(sum(s.nav_sends) == ticks + resends,
             f"NavState frames = ticks + resends = {ticks} + {resends}, the log has {sum(s.nav_sends)}")
    first_engaged = next((k for k in range(ticks) if s.engaged[k]), None)
    if t.expect(first_engaged is not None, "Engaged ThrusterCmds on the bus"):
        not_once = [k for k in range(first_engaged, ticks) if s.engaged[k] != 1]
        t.expect(not not_once, f"exactly one Engaged ThrusterCmd per tick from tick {first_engaged} (armed) to "
                               f"{ticks - 1}; {len(not_once)} ticks differ, first "
                               f"{[(k, s.engaged[k]) for k in not_once[:3]]}")
        t.note(f"first Engaged answer: tick {first_engaged}")
    unanswered = [k for k in range(ticks) if s.answers_any[k] == 0]
    t.expect(not unanswered, f"a ThrusterCmd for every NavState tick; {len(unanswered)} ticks without one, first "
                             f"{unanswered[:3]}")
    t.expect(s.status_states in ([0, 1, 2], [1, 2]), f"ControllerStatus.State goes boot -> disarmed -> armed, seen "
             f"{[hilrun.STATE_NAMES.get(x, x) for x in s.status_states]}")
    t.expect(not s.status_ticks_bad, f"ControllerStatus.Tick advances by {STATUS_EVERY}, first steps otherwise "
                                     f"(previous, tick): {s.status_ticks_bad}")
    t.expect(not s.status_fatal, f"no ControllerStatus with a fatal core fault bit, seen {s.status_fatal}")
    standby = [f for f in s.after_last if s_raw(ctx, f, "Readiness") == 0
               and all(s_raw(ctx, f, f"Cmd{i}") == 0 for i in range(8))]
    t.expect(len(s.after_last) == 1 and len(standby) == 1,
             f"after the answer to the last tick, auv_fw sends one ThrusterCmd, Standby zeros, on SIGINT "
             f"(firmware/runtime/FirmwareLoop.cpp); seen {len(s.after_last)}, of them Standby zeros {len(standby)}")
    # The telemetry and plant rows against the frames of their ticks (hil_lockstep.py's checks).
    by = {0x110: s.kept[0x110], 0x100: s.kept[0x100]}
    _, answers = hil_lockstep.check_telemetry_vs_bus(ctx, rows, header, by, t)
    hil_lockstep.check_plant_vs_bus(ctx, answers, t)
    return s


def listened(scan, info, cid):
    """(least, most) frames of auv_fw's ID cid that auv_sim, which listens only while it runs, can have
    received, from the candump log: least = those after auv_sim's first frame up to the answer to the last
    tick (its receive drains everything queued before that answer), plus for ControllerStatus the one that
    woke it before tick 0 (SimLoop.hpp: it waits for a controller frame, then starts); most = those between the
    launch of auv_sim and its exit (the guest's clock, the clock of candump -L)."""
    ts = scan.ts[cid]
    if scan.last_answer_ts is None or scan.first_sim_ts is None:
        return None
    upto = bisect.bisect_right(ts, scan.last_answer_ts)
    if cid == 0x300:
        least = upto - bisect.bisect_right(ts, scan.first_sim_ts) + 1
    else:
        least = upto  # auv_fw sends no ThrusterCmd before its first answer (firmware/app/ControllerNode.cpp)
    most = bisect.bisect_right(ts, info.get("sim_exit_t", 0)) - bisect.bisect_left(ts, info.get("sim_launch_t", 0))
    return least, most


def check_counters(ctx, t, ticks, fw_sum, sim_sum, info, scan):
    fw = lambda k: hilrun.kv_int(fw_sum, k)  # noqa: E731
    sim = lambda k: hilrun.kv_int(sim_sum, k)  # noqa: E731
    t.expect(sim_sum.get("end") == "completed" and sim("ticks") == ticks,
             f"auv_sim completed {ticks} ticks, summary end={sim_sum.get('end')} ticks={sim_sum.get('ticks')}")
    t.expect(fw("answers") == ticks, f"every NavState sample answered exactly once: auv_fw answers = {ticks} "
                                     f"ticks, got {fw_sum.get('answers')}")
    applied = sim("commands_applied") + sim("standby_commands")
    t.expect(applied == ticks, f"auv_sim applied one answer per tick: commands_applied + standby_commands = "
                               f"{ticks}, got {sim_sum.get('commands_applied')} + {sim_sum.get('standby_commands')}")
    t.expect(fw("steps") <= fw("answers"), f"the law stepped at most once per sample: steps {fw_sum.get('steps')} "
                                           f"<= answers {fw_sum.get('answers')}")
    t.expect(fw_sum.get("state") == "armed" and fw("arms") == 1,
             f"auv_fw armed once and armed at the end, summary state={fw_sum.get('state')} arms={fw_sum.get('arms')}")
    fw_rej = {"nav": sum(fw(k) for k in ("nav_bad_length", "nav_bad_crc", "nav_counter_jump", "nav_out_of_range")),
              "op": fw("op_rejected"), "esc": fw("esc_rejected")}
    sim_rej = sum(sim(k) for k in ("cmd_bad_length", "cmd_bad_crc", "cmd_counter_jump", "cmd_out_of_range"))
    peer = {int(k, 16): v for k, v in info.get("peer_counts", {}).items()}
    # (ID, name, sent by, received by): sender's count, receiver's accepted + rejected.
    pairs = [
        (0x110, "NavState", "auv_sim nav_sent", sim("nav_sent"), "auv_fw nav_accepted + rejects",
         fw("nav_accepted") + fw_rej["nav"]),
        (0x010, "EStopArm", "auv_sim operator_frames", sim("operator_frames"), "auv_fw op_accepted + op_rejected",
         fw("op_accepted") + fw_rej["op"]),
        (0x180, "EscFeedback", "auv_sim esc_feedback_sent", sim("esc_feedback_sent"),
         "auv_fw esc_accepted + esc_rejected", fw("esc_accepted") + fw_rej["esc"]),
        (0x300, "ControllerStatus", "auv_fw status_sent", fw("status_sent"), "auv_sim status_frames",
         sim("status_frames")),
        (0x100, "ThrusterCmd", "on the bus (auv_fw counts no sends)", None, "auv_sim cmd_accepted + rejects",
         sim("cmd_accepted") + sim_rej),
    ]
    at_launch = {int(k, 16): v for k, v in info.get("peer_at_launch", {}).items()}
    at_exit = {int(k, 16): v for k, v in info.get("peer_at_exit", {}).items()}
    for cid, name, s_name, sent, r_name, received in pairs:
        witnesses = {"kernel peer": peer.get(cid)}
        if scan is not None:
            witnesses["candump"] = scan.counts.get(cid, 0)
        if sent is None:
            sent = witnesses["kernel peer"]
        if cid in (0x100, 0x300):
            # auv_fw runs before and after auv_sim: auv_sim receives what was sent while it ran.
            figures = {s_name: sent, **witnesses}
            t.expect(len(set(figures.values())) == 1 and sent is not None and sent > 0,
                     f"{name} (0x{cid:03X}): sent = on the bus, got {figures}")
            during = at_exit.get(cid, -1) - at_launch.get(cid, 0)
            t.expect(0 < received <= during, f"{name}: {r_name} ({received}) <= frames counted by the kernel peer "
                                             f"between auv_sim's launch and exit ({during})")
            if cid == 0x100:
                t.expect(received == during, f"ThrusterCmd: {r_name} ({received}) = all sent between auv_sim's "
                                             f"launch and exit ({during}, kernel peer)")
            if scan is not None:
                b = listened(scan, info, cid)
                t.expect(b is not None and b[0] <= received <= b[1],
                         f"{name}: {r_name} ({received}) within the frames auv_sim listened to according to the "
                         f"candump log (at least, at most) {b}")
            t.note(f"{name}: {figures}, {r_name} {received}; kernel peer while auv_sim ran {during}"
                   + (f", candump bracket {listened(scan, info, cid)}" if scan is not None else ""))
            continue
        figures = {s_name: sent, r_name: received, **witnesses}
        t.expect(len(set(figures.values())) == 1 and sent is not None and sent > 0,
                 f"{name} (0x{cid:03X}): sent = received = on the bus, got {figures}")
        t.note(f"{name}: {figures}")
    t.expect(sim("nav_sent") == ticks + sim("resends"), f"auv_sim nav_sent = ticks + resends = {ticks} + "
                                                        f"{sim_sum.get('resends')}, got {sim_sum.get('nav_sent')}")
    t.expect(sim("cmd_accepted") == applied + sim("ignored_commands"),
             f"auv_sim cmd_accepted = applied + standby + ignored, got {sim_sum.get('cmd_accepted')} vs {applied} + "
             f"{sim_sum.get('ignored_commands')}")
    on_bus = sum(peer.get(c, 0) for c in OURS)
    tx = info.get("tx_packets_end", -1) - info.get("tx_packets_start", 0)
    t.expect(tx == on_bus, f"the interface sent exactly the five IDs' frames (tx_packets {tx} = {on_bus} counted "
                           f"by the kernel peer): no other frame on the bus")
    zero_fw = ["nav_bad_length", "nav_bad_crc", "nav_counter_jump", "nav_out_of_range", "nav_implausible", "nav_stale",
               "rx_unknown_id", "rx_drain_limit", "op_rejected", "esc_rejected", "esc_fault_changes", "esc_faulted_mask",
               "tx_would_block", "tx_errors", "link_down_events", "reconnects", "rx_overflows", "tx_dropped",
               "bus_off", "error_frames", "faults", "estops", "arm_refusals", "stalls", "envelope_ticks",
               "fault_reasons", "telemetry_dropped", "overruns"]
    bad = {k: fw_sum.get(k) for k in zero_fw if fw(k) != 0}
    t.expect(not bad, f"auv_fw: every reject, drop, overflow, link, fault and stale counter 0 in a clean soak; "
                      f"non-zero: {bad}")
    zero_sim = ["cmd_bad_length", "cmd_bad_crc", "cmd_counter_jump", "cmd_out_of_range", "cmd_stale", "rx_unknown_id",
                "tx_would_block", "tx_errors", "nav_out_of_range"]
    bad = {k: sim_sum.get(k) for k in zero_sim if sim(k) != 0}
    t.expect(not bad, f"auv_sim: every reject and send error 0; non-zero: {bad}")
    t.expect(fw("link_up") == 1, f"auv_fw's link up at the end, link_up={fw_sum.get('link_up')}")
    t.note(f"summary: answers={fw_sum.get('answers')} steps={fw_sum.get('steps')} iterations="
           f"{fw_sum.get('iterations')} resends={sim_sum.get('resends')} ignored_commands="
           f"{sim_sum.get('ignored_commands')} worst_step_us={fw_sum.get('worst_step_us')} "
           f"telemetry_rows={fw_sum.get('telemetry_rows')} telemetry_dropped={fw_sum.get('telemetry_dropped')}")


def check_files(ctx, t, ticks, fw_sum, sim_sum):
    """The telemetry and plant CSVs are complete: every row whole, the tick grid without a gap, all finite."""
    header, rows = hilrun.read_csv(ctx.path("fw.csv")) if os.path.exists(ctx.path("fw.csv")) else ([], [])
    with open(ctx.path("fw.csv"), "rb") as f:
        raw = f.read()
    t.expect(raw.endswith(b"\n"), "the telemetry file ends with a whole line")
    expect_ticks = list(range(0, ticks, TELEMETRY_EVERY))
    got = []
    short = []
    nonfinite = []
    for i, r in enumerate(rows):
        if len(r) != len(header):
            short.append(i + 2)
            continue
        got.append(int(r[0]))
        if len(nonfinite) < 5 and not all(math.isfinite(float(v)) for v in r):
            nonfinite.append(r[0])
    t.expect(not short, f"every telemetry row has the header's {len(header)} columns; rows (file lines) that do "
                        f"not: {short[:5]}")
    gaps = [(a, b) for a, b in zip(got, got[1:]) if b - a != TELEMETRY_EVERY]
    t.expect(got == expect_ticks, f"telemetry tick column 0, {TELEMETRY_EVERY}, ..., {expect_ticks[-1]}: "
                                  f"{len(expect_ticks)} rows without a gap or repeat; got {len(got)} rows, first "
                                  f"{got[:2]}, last {got[-2:]}, steps other than {TELEMETRY_EVERY} (previous, next): "
                                  f"{gaps[:5]}")
    t.expect(len(rows) == hilrun.kv_int(fw_sum, "telemetry_rows"),
             f"telemetry rows in the file = the summary's telemetry_rows: {len(rows)} vs "
             f"{fw_sum.get('telemetry_rows')}")
    t.expect(hilrun.kv_int(fw_sum, "telemetry_dropped") == 0,
             f"the telemetry ring dropped nothing, telemetry_dropped={fw_sum.get('telemetry_dropped')}")
    t.expect(not nonfinite, f"every telemetry value finite; ticks with a non-finite one: {nonfinite}")
    p_header, p_rows = hilrun.read_csv(ctx.path("sim_plant.csv")) if os.path.exists(ctx.path("sim_plant.csv")) \
        else ([], [])
    p_ticks = [int(r[0]) for r in p_rows if len(r) == len(p_header)]
    want = list(range(0, ticks, CSV_PERIOD_TICKS))
    t.expect(p_ticks == want and len(p_rows) == hilrun.kv_int(sim_sum, "plant_rows"),
             f"plant CSV: one whole row per {CSV_PERIOD_TICKS} ticks ({len(want)}) = plant_rows "
             f"({sim_sum.get('plant_rows')}); got {len(p_ticks)} whole of {len(p_rows)}, first {p_ticks[:2]}, "
             f"last {p_ticks[-2:]}")
    t.note(f"telemetry: {len(rows)} rows ({len(raw) / 1e6:.1f} MB), plant CSV: {len(p_rows)} rows")
    # The checks after this one see whole rows only (a cut one is a failure above).
    return (header, [r for r in rows if len(r) == len(header)], p_header,
            [r for r in p_rows if len(r) == len(p_header)])


def soak_windows(plan):
    """Windows of check_soak.py's table: whole windows of window_s after the scenario's transient."""
    return int(math.floor((plan["duration_s"] - TRANSIENT_S) / plan["window_s"] + 1e-9))


def check_weights(t, header, rows, rss):
    """For any length: the weights stay bounded — max ‖Ẑ‖_F = hypot(w_norm, v_norm) over the second half of the
    armed rows ≤ WEIGHT_TOLERANCE × that over the first half (check_soak.py's rule on two halves) — and
    auv_fw's resident memory after the first tenth of the run grows by at most MEMORY_TOLERANCE_KIB."""
    col = {n: i for i, n in enumerate(header)}
    z = [math.hypot(float(r[col["w_norm"]]), float(r[col["v_norm"]])) for r in rows
         if len(r) == len(header) and int(r[col["state"]]) == hilrun.STATE_ARMED]
    if not t.expect(len(z) >= 2, f"armed telemetry rows to check the weights on, got {len(z)}"):
        return
    first, second = max(z[:len(z) // 2]), max(z[len(z) // 2:])
    t.note(f"weights: max ‖Ẑ‖_F first half {first:.4f}, second half {second:.4f} (ratio {second / first:.4f}), "
           f"overall max {max(z):.4f}, last {z[-1]:.4f}")
    t.expect(all(math.isfinite(v) for v in z) and second <= WEIGHT_TOLERANCE * first,
             f"weights bounded: second half's max ‖Ẑ‖_F {second:.4f} <= {WEIGHT_TOLERANCE} x the first half's "
             f"{first:.4f}")
    if t.expect(rss and rss[0][1] > 0, f"auv_fw's VmRSS sampled in the guest, got {rss[:2]}"):
        end = rss[-1][0]
        base = [kib for (sec, kib) in rss if sec >= 0.1 * end] or [rss[-1][1]]
        grow = max(kib for _, kib in rss) - base[0]
        t.expect(grow <= MEMORY_TOLERANCE_KIB, f"auv_fw's resident memory flat: max - after the first tenth of the "
                                               f"run = {grow} KiB <= {MEMORY_TOLERANCE_KIB} KiB")


def windows_table(ctx, t, plan, header, rows, p_header, p_rows, fw_sum, sim_sum, rss, sim_seconds):
    """The HIL run as check_soak.py's per-window table (<work>/hil_windows.csv): max ‖Ẑ‖_F = hypot(w_norm,
    v_norm) over the telemetry rows (every TELEMETRY_EVERY-th sample), RMS of core::trackingError against the
    navigation solution (telemetry eta_d - eta_m) and against the true state (plant CSV eta at the common ticks,
    every CSV_PERIOD_TICKS-th), rows with a non-finite value, auv_fw's VmRSS (the guest's samples, mapped to
    windows by the share of the run's wall time: lock-step runs at a steady rate), and the run's rejects and
    fault rows (cumulative, in every row)."""
    col = {n: i for i, n in enumerate(header)}
    pcol = {n: i for i, n in enumerate(p_header)}
    dur, w = plan["duration_s"], plan["window_s"]
    start = TRANSIENT_S
    n_win = soak_windows(plan)
    eta_d_at = {}
    win = [{"z": 0.0, "sq": [0.0] * 6, "n": 0, "sq_t": [0.0] * 6, "n_t": 0, "nonfinite": 0} for _ in range(n_win)]

    def err(d, m, dof):
        e = d - m
        return math.remainder(e, 2 * math.pi) if dof in WRAPPED else e

    fault_rows = 0
    for r in rows:
        if len(r) != len(header):
            continue
        k = int(r[col["tick"]])
        tt = k * 1e-3
        fault_rows += int(r[col["state"]]) == hilrun.STATE_FAULT
        i = int((tt - start) // w)
        if tt < start or i >= n_win:
            continue
        if int(r[col["state"]]) != hilrun.STATE_ARMED:
            continue  # the law ran on armed rows only (eta_d is 0 otherwise)
        vals = [float(v) for v in r]
        x = win[i]
        if not all(math.isfinite(v) for v in vals):
            x["nonfinite"] += 1
            continue
        x["z"] = max(x["z"], math.hypot(vals[col["w_norm"]], vals[col["v_norm"]]))
        for j, dof in enumerate(DOF):
            x["sq"][j] += err(vals[col[f"eta_d_{dof}"]], vals[col[f"eta_m_{dof}"]], dof) ** 2
        x["n"] += 1
        if k % CSV_PERIOD_TICKS == 0:
            eta_d_at[k] = [vals[col[f"eta_d_{dof}"]] for dof in DOF]
    for r in p_rows:
        if len(r) != len(p_header):
            continue
        k = int(r[pcol["tick"]])
        if k not in eta_d_at:
            continue
        i = int((k * 1e-3 - start) // w)
        x = win[i]
        for j, dof in enumerate(DOF):
            x["sq_t"][j] += err(eta_d_at[k][j], float(r[pcol[f"eta_{dof}"]]), dof) ** 2
        x["n_t"] += 1
    nav_rejects = sum(hilrun.kv_int(fw_sum, k) for k in ("nav_bad_length", "nav_bad_crc", "nav_counter_jump",
                                                         "nav_out_of_range"))
    cmd_rejects = sum(hilrun.kv_int(sim_sum, k) for k in ("cmd_bad_length", "cmd_bad_crc", "cmd_counter_jump",
                                                          "cmd_out_of_range"))
    path = ctx.path("hil_windows.csv")
    with open(path, "w", encoding="utf-8") as f:
        f.write("window,t_start_s,t_end_s,samples,z_norm_max," + ",".join(f"rms_{d}" for d in DOF) + ","
                + ",".join(f"rms_nav_{d}" for d in DOF) + ",nonfinite,rss_kib,nav_rejects,cmd_rejects,fault_ticks\n")
        for i, x in enumerate(win):
            t_end = start + (i + 1) * w
            share = (t_end - 0.0) / dur
            wall = share * sim_seconds
            before = [kib for (s, kib) in rss if s <= wall]
            kib = before[-1] if before else (rss[0][1] if rss else 0)
            rms_t = [math.sqrt(v / max(x["n_t"], 1)) for v in x["sq_t"]]
            rms_n = [math.sqrt(v / max(x["n"], 1)) for v in x["sq"]]
            f.write(f"{i},{start + i * w:g},{t_end:g},{x['n']},{x['z']!r}," + ",".join(repr(v) for v in rms_t) + ","
                    + ",".join(repr(v) for v in rms_n) + f",{x['nonfinite']},{kib},{nav_rejects},{cmd_rejects},"
                    f"{fault_rows}\n")
    t.expect(n_win >= 2 and all(x["n"] > 0 and x["n_t"] > 0 for x in win),
             f"at least 2 windows of {w} s, each with armed telemetry rows and plant rows; got {n_win}: "
             f"{[(x['n'], x['n_t']) for x in win]}")
    return path


def host(ctx):
    setup(ctx)
    t = ctx.check
    opts = ctx.soak_opts
    plan_path = ctx.path("plan.json")
    if ctx.reuse and os.path.exists(plan_path):
        with open(plan_path, encoding="utf-8") as f:
            plan = json.load(f)
    else:
        plan = {"duration_s": opts.duration_s, "window_s": opts.window_s, "peer": opts.peer,
                "offline": not opts.no_offline, "sim_bound_s": max(300.0, opts.duration_s * BOUND_S_PER_SIM_S)}
        with open(plan_path, "w", encoding="utf-8") as f:
            json.dump(plan, f, indent=1)
    ticks = int(round(plan["duration_s"] * 1000))
    t.note(f"soak: {plan['duration_s']:g} s simulated ({ticks} lock-step round trips), {SCENARIO}, peer "
           f"{plan['peer']}, offline identity {'on' if plan['offline'] else 'off'}")
    off = ctx.path("offline")
    if plan["offline"] and not ctx.reuse:
        t0 = time.time()
        r = subprocess.run([ctx.offline, "-s", ctx.scenario, "-o", off, "-c", "nn", "--duration-s",
                            str(plan["duration_s"]), "--window-s", str(plan["window_s"])],
                           capture_output=True, text=True, timeout=max(600, 2 * plan["duration_s"]))
        t.note(f"auv_offline {plan['duration_s']:g} s: exit {r.returncode} in {time.time() - t0:.1f} s")
        t.expect(r.returncode == 0, f"auv_offline exits 0, got {r.returncode}: {r.stderr[-500:]}")
    # vcan-run's command bound: the run's bound plus candump's drain and the processes' start and stop.
    info = ctx.guest(timeout_s=int(plan["sim_bound_s"] + 900))
    sim_s = info.get("sim_seconds", 0.0)
    t.note(f"lock-step run: {sim_s:.1f} s on the bus for {plan['duration_s']:g} s simulated "
           f"({sim_s / max(ticks, 1) * 1e6:.0f} µs per round trip), candump drained in "
           f"{info.get('candump_drain_s', 0):.1f} s, CAN part {ctx.guest_seconds:.1f} s")
    t.expect(info.get("fw_ready"), "auv_fw came up (its first frame on the bus)")
    t.expect(info.get("sim_rc") == 0, f"auv_sim exits 0 at the end of the duration within "
                                      f"{plan['sim_bound_s']:.0f} s, got {info.get('sim_rc')}")
    t.expect(info.get("fw_rc") == 0 and info.get("fw_stopped"),
             f"auv_fw exits 0 on SIGINT, got {info.get('fw_rc')} (stopped by itself: {info.get('fw_stopped')})")
    fw_sum = hilrun.read_kv(ctx.path("fw.summary")) if os.path.exists(ctx.path("fw.summary")) else {}
    sim_sum = hilrun.read_kv(ctx.path("sim.summary")) if os.path.exists(ctx.path("sim.summary")) else {}
    if not t.expect(fw_sum and sim_sum and os.path.exists(ctx.path("fw.csv")),
                    "both summaries and the telemetry file exist"):
        return
    header, rows, p_header, p_rows = check_files(ctx, t, ticks, fw_sum, sim_sum)
    scan = check_bus(ctx, t, ticks, fw_sum, sim_sum, rows, header) if plan["peer"] == "candump" else None
    check_counters(ctx, t, ticks, fw_sum, sim_sum, info, scan)
    rss = info.get("fw_rss_kib", [])
    if rss:
        t.note(f"auv_fw VmRSS: {rss[0][1]} KiB at the start, {rss[-1][1]} KiB at the end, max "
               f"{max(k for _, k in rss)} KiB ({len(rss)} samples)")
    check_weights(t, header, rows, rss)
    if soak_windows(plan) >= 2:
        win_path = windows_table(ctx, t, plan, header, rows, p_header, p_rows, fw_sum, sim_sum, rss, sim_s)
        r = subprocess.run([hilrun.PYTHON, os.path.join(ctx.source, "tests/soak/check_soak.py"), win_path,
                            "--growth-tolerance", str(GROWTH_TOLERANCE)], capture_output=True, text=True, timeout=120)
        print(r.stdout, end="", flush=True)
        t.expect(r.returncode == 0, f"tests/soak/check_soak.py passes on the HIL run's windows ({win_path}), exit "
                                    f"{r.returncode}: {[ln for ln in r.stdout.splitlines() if ln.startswith('FAIL')]}"
                                    f"{r.stderr[-300:]}")
    else:
        t.note(f"check_soak.py not run: {plan['duration_s']:g} s gives fewer than 2 windows of {plan['window_s']:g} s "
               f"after the {TRANSIENT_S:g} s transient")
    if plan["offline"]:
        for mine, theirs in (("fw.csv", "nn_fw.csv"), ("sim_plant.csv", "nn_plant.csv")):
            a, b = ctx.path(mine), os.path.join(off, theirs)
            if t.expect(os.path.exists(a) and os.path.exists(b), f"{a} and {b} exist"):
                diff = hilrun.first_difference(a, b)
                t.expect(diff is None, f"{mine} (HIL) == {theirs} (auv_offline) byte for byte: {diff}")
                if diff is None:
                    t.note(f"{mine} == offline {theirs} byte for byte ({os.path.getsize(a)} bytes)")


if __name__ == "__main__":
    _opts = own_options()
    _host = host

    def _host_with_opts(ctx):
        ctx.soak_opts = _opts
        _host(ctx)
    hilrun.main(_host_with_opts, guest, needs=("fw", "sim", "offline"))
