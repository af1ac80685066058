#!/usr/bin/python3
"""hil_replay.py — group c: canplayer replays a recorded navigation log into auv_fw (requirement:
canplayer replays a log into the simulator or the firmware; docs/protocol.md §7).

One vcan-run boot, two phases:
  record  candump -L while auv_sim (lockstep, operator none; the test sends Disarm at tick 1 and Arm at tick
          ARM_AT_TICK) and auv_fw (lock-step) run RECORD_S; the
          NavState (0x110) and EStopArm (0x010) lines of that log become replay.log (the navigation source
          and the operator console of the run, with their own CRCs and alive counters);
  replay  auv_fw alone (no simulator) in lock-step, candump -L listening; `canplayer -I replay.log` sends
          the log with its recorded timing.
Checks: canplayer put every logged frame back on the bus; auv_fw accepted them (nav_accepted = replayed
NavState frames, no rejects), left boot and armed on the replayed Disarm/Arm, and answered the replayed
samples: ThrusterCmds carry only replayed NavTicks, each NavTick answered Engaged at most once, in
increasing order, the last replayed sample answered Engaged, and a share of the samples answered (see
ANSWERED_MIN: canplayer's bursts under UML); when the log has run out auv_fw faults for stale navigation
(nothing else); telemetry rows exist for replayed ticks only and their eta_m/nu_m equal the recorded run's rows
of the same ticks (the inputs came from the log); whether the commands are also identical to the recorded
run is reported (it is when the Arm lands on the same sample).
"""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hilrun  # noqa: E402

RECORD_S = 1.5
ARM_AT_TICK = 300  # the test is the operator of the recorded run: Disarm at tick 1, Arm at this tick
# canplayer wakes every 1 ms (its -g) and sends what is due; under User-Mode Linux its wake-ups are late by
# up to ~100 ms, so it sends in bursts (measured: a quarter to most of the frames < 0.5 ms apart, even when
# the log is re-timed to 4 ms per frame; `-t -g N` did not pace either). A lock-step firmware that finds
# several new samples in one iteration answers the newest only, and counts one fresh tick for the boot
# rule (10 fresh ticks) — hence the Arm at tick 300, not the auto operator's tick 50. The share of samples
# answered is therefore a property of canplayer's pacing: bounded below by 25 % under UML, 95 % on a host.
ANSWERED_MIN = {"host": 0.95, "uml": 0.25}


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    info = {}
    bus = hilrun.Bus(ctx.ifname)
    dump, dump_path = ctx.start_candump(procs, "rec")
    time.sleep(0.3)
    fw = ctx.start_fw(procs, "rec_fw")
    if hilrun.wait_fw_ready(ctx, bus, fw):
        sim = ctx.start_sim(procs, RECORD_S, "rec_sim", operator="none")
        op = hilrun.EStopArmSender(ctx, bus)
        bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(ctx.dbc, f) >= 1, 30)
        op.send(hilrun.CMD_DISARM, via="socket")
        bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(ctx.dbc, f) >= ARM_AT_TICK, 60)
        op.send(hilrun.CMD_ARM, via="socket")
        info["rec_sim_rc"] = procs.wait(sim, 120)
    time.sleep(0.2)
    info["rec_fw_rc"], _ = procs.stop(fw)
    time.sleep(0.2)
    procs.stop_logger(dump)
    bus.close()
    lines = [ln for ln in open(dump_path, encoding="utf-8") if " 110##" in ln or " 010#" in ln]
    with open(ctx.path("replay.log"), "w", encoding="utf-8") as f:
        f.writelines(lines)
    info["replay_lines"] = len(lines)

    bus = hilrun.Bus(ctx.ifname)
    dump, _ = ctx.start_candump(procs, "rep")
    time.sleep(0.3)
    fw = ctx.start_fw(procs, "rep_fw")
    if hilrun.wait_fw_ready(ctx, bus, fw):
        t0 = time.time()
        player = procs.start("canplayer", ["canplayer", "-I", ctx.path("replay.log")])
        info["canplayer_rc"] = procs.wait(player, 120)
        info["canplayer_s"] = time.time() - t0
        time.sleep(0.5)
    info["rep_fw_alive"] = fw.poll() is None
    info["rep_fw_rc"], _ = procs.stop(fw)
    time.sleep(0.2)
    procs.stop_logger(dump)
    bus.close()
    ctx.save_guest(info)


def host(ctx):
    info = ctx.guest(timeout_s=240)
    t = ctx.check
    d = ctx.dbc
    t.expect(info.get("rec_sim_rc") == 0, f"record: auv_sim exits 0, got {info.get('rec_sim_rc')}")
    t.expect(info.get("canplayer_rc") == 0, f"canplayer exits 0, got {info.get('canplayer_rc')}")
    t.expect(info.get("rep_fw_alive") and info.get("rep_fw_rc") == 0,
             f"replay: auv_fw running to the end and exits 0 on SIGINT, got {info.get('rep_fw_rc')}")
    replay = dbc.parse_candump(open(ctx.path("replay.log"), encoding="utf-8").read())
    nav_in = [f for f in replay if f.can_id == 0x110]
    op_in = [f for f in replay if f.can_id == 0x010]
    t.note(f"replay.log: {len(nav_in)} NavState, {len(op_in)} EStopArm frames; canplayer took "
           f"{info.get('canplayer_s', 0):.1f} s")
    t.expect(len(nav_in) >= RECORD_S * 1000 and [d["EStopArm"].decode(f.data)["Command"] for f in op_in] == [0, 1],
             f"the recorded log holds ≥ {RECORD_S * 1000:.0f} NavState frames and the operator's Disarm, Arm; "
             f"got {len(nav_in)} and {[d['EStopArm'].decode(f.data)['Command'] for f in op_in]}")
    rep = dbc.parse_candump(open(ctx.path("repdump.out"), encoding="utf-8").read())
    nav_out = [f for f in rep if f.can_id == 0x110]
    t.expect([f.data for f in nav_out] == [f.data for f in nav_in],
             f"canplayer put every logged NavState frame on the bus, in order ({len(nav_in)} logged, "
             f"{len(nav_out)} seen)")
    ticks_in = [d["NavState"].decode(f.data)["_raw"]["Tick"] for f in nav_in]
    answers = {}
    for f in rep:
        if f.can_id == 0x100:
            c = d["ThrusterCmd"].decode(f.data)
            answers.setdefault(c["_raw"]["NavTick"], []).append(c)
    answered = [k for k in set(ticks_in) if k in answers]
    frac = len(answered) / max(1, len(set(ticks_in)))
    t.note(f"replay: {len(answered)} of {len(set(ticks_in))} replayed samples answered ({frac * 100:.1f} %)")
    least = ANSWERED_MIN.get(info.get("backend"), ANSWERED_MIN["uml"])
    t.expect(frac >= least, f"auv_fw answers the replayed samples (ThrusterCmd with their NavTick) ≥ "
                            f"{least * 100:.0f} % ({info.get('backend')}), got {frac * 100:.1f} %")
    foreign = sorted(set(answers) - set(ticks_in))
    t.expect(not foreign, f"replay: ThrusterCmds carry replayed NavTicks only, others: {foreign[:5]}")
    engaged = [k for f in rep if f.can_id == 0x100 for c in [d["ThrusterCmd"].decode(f.data)]
               if c["Readiness"] == 1 for k in [c["_raw"]["NavTick"]]]
    t.expect(all(a < b for a, b in zip(engaged, engaged[1:])),
             "replay: Engaged answers in increasing NavTick order, each sample at most once")
    bursts = [f for f in nav_out]
    quick = sum(1 for a, b in zip(bursts, bursts[1:]) if b.ts - a.ts < 0.0005)
    t.note(f"replay: canplayer sent {quick} of {len(nav_out)} NavState frames < 0.5 ms after the previous one")
    bad = [f for f in rep if f.can_id in d.messages and d.messages[f.can_id].check(f.data)]
    t.expect(not bad, f"every frame of the replay run passes the DBC/E2E checks; {len(bad)} do not")
    s = hilrun.read_kv(ctx.path("rep_fw.summary")) if os.path.exists(ctx.path("rep_fw.summary")) else {}
    t.expect(hilrun.kv_int(s, "nav_accepted") == len(nav_in),
             f"replay: auv_fw accepted every replayed NavState ({len(nav_in)}), summary nav_accepted="
             f"{s.get('nav_accepted')}")
    for k in ("nav_bad_length", "nav_bad_crc", "nav_counter_jump", "nav_out_of_range", "op_rejected"):
        t.expect(hilrun.kv_int(s, k) == 0, f"replay: summary {k}=0, got {s.get(k)}")
    t.expect(hilrun.kv_int(s, "arms") == 1, f"replay: the replayed Disarm/Arm armed auv_fw (arms=1), got "
                                            f"{s.get('arms')}")
    states = [(f.ts, d["ControllerStatus"].decode(f.data)["State"]) for f in rep if f.can_id == 0x300]
    t_end = nav_out[-1].ts if nav_out else 0
    during = [st for ts, st in states if nav_out and nav_out[0].ts < ts <= t_end]
    seq = [x for i, x in enumerate(during) if i == 0 or x != during[i - 1]]
    t.expect(seq and seq[-1] == hilrun.STATE_ARMED and hilrun.STATE_FAULT not in seq,
             f"replay: armed, never fault, while the log plays; states seen {seq}")
    t.expect(s.get("state") in ("armed", "fault") and
             (s.get("state") == "armed" or hilrun.kv_int(s, "fault_reasons", 0) == hilrun.REASON_NAV_STALE),
             f"replay: after the log ran out auv_fw is armed or faulted for stale navigation only, got state "
             f"{s.get('state')} fault_reasons {s.get('fault_reasons')}")
    last_k = ticks_in[-1] if ticks_in else -1
    t.expect(any(c["Readiness"] == 1 for c in answers.get(last_k, [])),
             f"replay: the last replayed sample (tick {last_k}) got an Engaged answer")
    rh, rec_rows = hilrun.read_csv(ctx.path("rec_fw.csv"))
    ph, rep_rows = hilrun.read_csv(ctx.path("rep_fw.csv"))
    t.expect(rep_rows, "replay: auv_fw wrote telemetry rows")
    if rep_rows and rh == ph:
        ci = rh.index("tick")
        rec_by = {r[ci]: r for r in rec_rows}
        meas = [i for i, h in enumerate(rh) if h.startswith(("eta_m_", "nu_m_"))]
        not_replayed = [r[ci] for r in rep_rows if int(r[ci]) not in set(ticks_in)]
        t.expect(not not_replayed, f"replay: telemetry rows only for replayed ticks, others: {not_replayed[:5]}")
        diff = [r[ci] for r in rep_rows if r[ci] in rec_by and [r[i] for i in meas] != [rec_by[r[ci]][i] for i in meas]]
        t.expect(not diff, f"replay: eta_m/nu_m of each row equal the recorded run's row of that tick; "
                           f"{len(diff)} differ, first ticks {diff[:5]}")
        same = sum(1 for r in rep_rows if r[ci] in rec_by and r == rec_by[r[ci]])
        t.note(f"replay: {same} of {len(rep_rows)} telemetry rows identical to the recorded run in every column")


if __name__ == "__main__":
    hilrun.main(host, guest)
