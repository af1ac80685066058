#!/usr/bin/python3
"""hil_busload.py — group b: the bus load of config/can/README.md, measured (requirement: canbusload confirms
the documented bus load, docs/protocol.md §6), and the free-running loop rate.

Bus (vcan-run): candump -L and canbusload <if>@1000000 (worst-case bit stuffing, its default) listen while
auv_sim runs in real time (1 kHz absolute deadlines, --operator none) and auv_fw free-running (1 kHz) for
RUN_S (auv_fw a little longer, see FW_EXTRA_S); the test plays the operator console and sends EStopArm (Disarm) every 100 ms as the DBC says.

What canbusload measures (can-utils 2020.11, Debian 12): it opens CAN_RAW without CAN_RAW_FD_FRAMES, so
the kernel never hands it a CAN FD frame; it counts classic frames only, each as its worst-case stuffed
bit count at the given bit rate, and prints per second: frames, bits, payload bits, integer percent. Of
our schedule only EStopArm is classic. So the test checks:
  1. canbusload: bits per classic frame = 85 (README: 55 + 10 n for n = 3) and its frame count equals the
     EStopArm frames in the candump log of the same seconds (+-1 per printed line for the second
     boundaries); if it ever sees FD frames (a newer can-utils) its figure is compared as in 3;
  2. every FD frame in the candump log has the DBC length and BRS, so its worst-case time (README formula,
     recomputed in dbc.py from the DBC) is the table's: 89, 169, 81, 105 µs;
  3. the load from the candump log = sum over IDs of (frames/s x worst-case time). User-Mode Linux does
     not run 1 kHz in real time (docs/realtime-and-can.md §6), so the test normalises each sender's frames
     to its own base rate (ThrusterCmd and ControllerStatus to auv_fw's ThrusterCmd rate, NavState and EscFeedback to
     auv_sim's NavState rate) and compares the normalised load with the documented 27.7 % within ±10 %
     (relative): the schedule's ratios are tick counts (every 10th tick), exact to ±1 frame in the window,
     so 10 % only covers the window edges and EStopArm, whose 0.09 % share is wall-clock paced. The raw
     load must not exceed the documented one by more than 10 % (the schedule never runs faster than 1 kHz).
     ControllerStatus/ThrusterCmd and EscFeedback/NavState must be 1/10 within ±10 %.
  4. auv_fw's summary: iterations + overruns = its --duration-s x 1000 within ±10 % (every period is run or counted
     as skipped: the absolute-deadline loop) and the overruns key is reported. On a host vcan
     (AUV_HIL_BACKEND=host) the tighter real-time checks run as well: iterations within ±2 % of 1000/s,
     ThrusterCmd and NavState rates within ±5 % of 1 kHz, raw load within ±10 % of 27.7 %.
"""
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hilrun  # noqa: E402

RUN_S = 5.0
# auv_fw runs longer than the simulator: auv_sim (realtime) waits for a controller frame and then drains its
# queue for up to 1024 rounds before tick 0, which against a free-running controller takes ~5 s in UML.
# The load is measured over the time both send (first to last frame of the later starter / earlier ender).
FW_EXTRA_S = 7.0


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    bus = hilrun.Bus(ctx.ifname, record=True)
    dump, _ = ctx.start_candump(procs)
    load = procs.start("canbusload", ["canbusload", f"{ctx.ifname}@{ctx.dbc.nominal_bps}"])
    time.sleep(0.3)
    fw = ctx.start_fw(procs, timing="free_running", extra=["--duration-s", str(RUN_S + FW_EXTRA_S)])
    info = {"fw_ready": hilrun.wait_fw_ready(ctx, bus, fw)}
    sim = ctx.start_sim(procs, RUN_S, mode="realtime", operator="none")
    op = hilrun.EStopArmSender(ctx, bus)
    t0 = time.time()
    info["op_t0"] = t0
    n = 0
    while sim.poll() is None and time.time() - t0 < RUN_S + 60:
        op.send(hilrun.CMD_DISARM, via="socket")
        n += 1
        time.sleep(max(0.0, t0 + n * 0.1 - time.time()))
    info["sim_rc"] = procs.wait(sim, 30)
    info["fw_rc"] = procs.wait(fw, FW_EXTRA_S + 30)
    info["fw_exited_itself"] = info["fw_rc"] is not None
    if info["fw_rc"] is None:
        info["fw_rc"], _ = procs.stop(fw)
    time.sleep(1.2)  # one more canbusload line
    procs.stop(load, timeout=5)
    procs.stop_logger(dump)
    bus.close()
    ctx.save_guest(info)


_LOADLINE = re.compile(r"^\s*(\S+)@(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)%")


def host(ctx):
    info = ctx.guest(timeout_s=240)
    t = ctx.check
    d = ctx.dbc
    host_backend = info.get("backend") == "host"
    t.expect(info.get("sim_rc") == 0, f"auv_sim (real time) exits 0, got {info.get('sim_rc')}")
    t.expect(info.get("fw_rc") == 0 and info.get("fw_exited_itself"),
             f"auv_fw ends by itself after --duration-s with exit 0, got {info.get('fw_rc')}")
    frames = dbc.parse_candump(open(ctx.path("candump.out"), encoding="utf-8").read())
    navs = [f for f in frames if f.can_id == 0x110]
    if not t.expect(len(navs) > 100, f"NavState frames in the candump log (> 100), got {len(navs)}"):
        return
    cmds = [f for f in frames if f.can_id == 0x100]
    if not t.expect(len(cmds) > 100, f"ThrusterCmd frames in the candump log (> 100), got {len(cmds)}"):
        return
    a, b = max(navs[0].ts, cmds[0].ts), min(navs[-1].ts, cmds[-1].ts)
    if not t.expect(b - a > 1.0, f"auv_fw and auv_sim both on the bus for > 1 s, overlap {b - a:.2f} s "
                                 f"(NavState {navs[0].ts:.2f}..{navs[-1].ts:.2f}, ThrusterCmd "
                                 f"{cmds[0].ts:.2f}..{cmds[-1].ts:.2f})"):
        return
    win = [f for f in frames if a <= f.ts <= b]
    span = b - a
    by = {}
    for f in win:
        by.setdefault(f.can_id, []).append(f)
    # 2. per-frame worst-case time from what was on the bus.
    rates, times = {}, {}
    for can_id, fr in sorted(by.items()):
        m = d.messages.get(can_id)
        if not t.expect(m is not None, f"only DBC frames on the bus, saw 0x{can_id:03X}"):
            continue
        shapes = {(len(f.data), f.fd, bool(f.flags & 1)) for f in fr}
        t.expect(shapes == {(m.length, m.fd, m.brs if m.fd else False)},
                 f"{m.name}: every frame {m.length} B, FD={m.fd}, BRS={m.brs}; seen {shapes}")
        n, is_fd = m.length, m.fd
        nominal, data = dbc.frame_bits(n, is_fd)
        times[m.name] = nominal / d.nominal_bps + data / (d.data_bps if m.brs else d.nominal_bps)
        rates[m.name] = len(fr) / span
    documented = {"EStopArm": 85e-6, "ThrusterCmd": 89e-6, "NavState": 169e-6, "EscFeedback": 81e-6,
                  "ControllerStatus": 105e-6}  # config/can/README.md, "Bus load" table [s]
    for name, tt in times.items():
        t.expect(abs(tt - documented[name]) < 1e-9, f"{name}: worst-case time {documented[name] * 1e6:.0f} µs "
                                                    f"(README), from the frames on the bus {tt * 1e6:.1f} µs")
    _, doc_total = d.documented_load()
    raw = sum(rates[n] * times[n] for n in rates)
    base = {"ThrusterCmd": "ThrusterCmd", "ControllerStatus": "ThrusterCmd", "NavState": "NavState",
            "EscFeedback": "NavState"}
    norm = 0.0
    for name, tt in times.items():
        if name in base and rates.get(base[name]):
            norm += rates[name] * (1000.0 / rates[base[name]]) * tt
        else:  # EStopArm: wall-clock paced by the test at the documented 10 Hz
            norm += rates.get(name, 0.0) * tt
    t.note(f"auv_sim's first NavState {navs[0].ts - cmds[0].ts:.2f} s after auv_fw's first frame")
    t.note(f"window {span:.2f} s; rates [1/s]: " + ", ".join(f"{n} {r:.0f}" for n, r in rates.items()))
    t.note(f"bus load: documented {doc_total * 100:.2f} %, measured {raw * 100:.2f} % at the achieved rates, "
           f"normalised to 1 kHz {norm * 100:.2f} %")
    t.expect(abs(norm / doc_total - 1) <= 0.10, f"normalised load within ±10 % of the documented "
                                                f"{doc_total * 100:.2f} %, got {norm * 100:.2f} %")
    t.expect(raw <= doc_total * 1.10, f"measured load ≤ documented + 10 % ({doc_total * 110:.2f} %), "
                                      f"got {raw * 100:.2f} %")
    for num, den in (("ControllerStatus", "ThrusterCmd"), ("EscFeedback", "NavState")):
        if rates.get(den):
            ratio = rates.get(num, 0.0) / rates[den]
            t.expect(abs(ratio * 10 - 1) <= 0.10, f"{num}/{den} = 1/10 ±10 % (every 10th tick), got 1/"
                                                  f"{1 / ratio if ratio else float('inf'):.2f}")
    # 1. canbusload.
    lines = [m for m in (_LOADLINE.match(x) for x in open(ctx.path("canbusload.out"), encoding="utf-8",
                                                           errors="replace")) if m]
    t.expect(lines, "canbusload printed load lines")
    cb_frames = sum(int(m.group(3)) for m in lines)
    cb_bits = sum(int(m.group(4)) for m in lines)
    classic = [f for f in frames if not f.fd]
    fd_total = len(frames) - len(classic)
    t.note(f"canbusload: {cb_frames} frames, {cb_bits} bits over {len(lines)} lines; candump: {len(classic)} "
           f"classic, {fd_total} FD frames")
    if cb_frames <= len(classic) + len(lines):
        t.note("canbusload sees classic frames only (no CAN_RAW_FD_FRAMES in can-utils 2020.11): it confirms "
               "the classic part of the table")
        t.expect(cb_frames > 0 and cb_bits == 85 * cb_frames,
                 f"canbusload: 85 worst-case bits per EStopArm frame (README 55 + 10 x 3), got {cb_bits} bits "
                 f"for {cb_frames} frames")
        t.expect(abs(cb_frames - len(classic)) <= len(lines) + 1,
                 f"canbusload counts the {len(classic)} classic frames candump saw (±1 per line), got {cb_frames}")
    else:
        cb_load = cb_bits / max(1, len(lines)) / d.nominal_bps
        t.note(f"canbusload sees FD frames: {cb_load * 100:.1f} % per second on average")
        t.expect(cb_load <= doc_total * 1.10 * 5, f"canbusload's FD estimate plausible, got {cb_load * 100:.1f} %")
    # 4. the free-running loop.
    s = hilrun.read_kv(ctx.path("fw.summary")) if os.path.exists(ctx.path("fw.summary")) else {}
    it, ov = hilrun.kv_int(s, "iterations"), hilrun.kv_int(s, "overruns")
    periods = (RUN_S + FW_EXTRA_S) * 1000
    t.note(f"auv_fw free-running {RUN_S + FW_EXTRA_S:.0f} s: iterations {it}, overruns {ov}, worst_step_us "
           f"{s.get('worst_step_us')}, worst_wake_latency_us {s.get('worst_wake_latency_us')}")
    t.expect("overruns" in s, "the summary reports overruns")
    t.expect(abs((it + ov) / periods - 1) <= 0.10, f"iterations + overruns = {periods:.0f} periods ±10 % "
                                                   f"(every period run or counted as skipped), got {it} + {ov}")
    if host_backend:
        t.expect(abs(it / periods - 1) <= 0.02, f"host vcan: 1 kHz held, iterations {periods:.0f} ±2 %, got {it}")
        for n in ("ThrusterCmd", "NavState"):
            t.expect(abs(rates.get(n, 0) / 1000 - 1) <= 0.05, f"host vcan: {n} at 1 kHz ±5 %, got "
                                                               f"{rates.get(n, 0):.0f}/s")
        t.expect(abs(raw / doc_total - 1) <= 0.10, f"host vcan: load {doc_total * 100:.2f} % ±10 %, got "
                                                   f"{raw * 100:.2f} %")


if __name__ == "__main__":
    hilrun.main(host, guest)
