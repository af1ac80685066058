#!/usr/bin/python3
"""hil_aarch64.py — group h: the binary users install, in the loop. The aarch64 auv_fw (the cross build of
the `aarch64` preset, the executable the arm64 package ships) runs under qemu-aarch64 inside the CAN part
(qemu-user forwards its system calls to the guest kernel, so it opens a real CAN_RAW socket on vcan0), in
lock-step against the host-built auv_sim, for DURATION_S of the paper scenario.

Checks (the comparison docs/vehicle-computer.md justifies: cross-built results equal the host's bit for bit):
  0. --fw is an ELF for AArch64 (e_machine 183), so this is not the host binary by mistake;
  1. its telemetry == auv_offline's (host, x86-64) nn_fw.csv and auv_sim's plant CSV == nn_plant.csv, byte
     for byte: the same commands on the same samples, on another instruction set;
  2. the bus log and the telemetry pass the lock-step group's frame, counter, telemetry-vs-bus,
     plant-vs-bus and ControllerStatus checks (hil_lockstep.py's functions, reused);
  3. the summaries: every sample answered, armed at the end, no reject anywhere.
DURATION_S = 3 s: 3000 lock-step round trips with an emulated controller, about 30-60 s of bus time in
User-Mode Linux on this VM.
"""
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hil_lockstep  # noqa: E402
import hilrun  # noqa: E402

DURATION_S = 3.0
EM_AARCH64 = 183  # ELF e_machine of AArch64 (the System V ABI's machine table)


def guest(ctx):
    # The emulated controller starts and stops more slowly: longer bounds than group a's.
    hil_lockstep.run_guest(ctx, DURATION_S, ready_timeout_s=90.0, sim_timeout_s=300, fw_stop_timeout_s=30.0)


def elf_machine(path):
    with open(path, "rb") as f:
        head = f.read(20)
    if len(head) < 20 or head[:4] != b"\x7fELF":
        return None
    little = head[5] == 1
    return struct.unpack("<H" if little else ">H", head[18:20])[0]


def host(ctx):
    t = ctx.check
    if not os.path.exists(ctx.fw):
        t.expect(False, f"the aarch64 auv_fw exists at {ctx.fw}: build it first with "
                        f"`cmake --preset aarch64 && cmake --build --preset aarch64` (make test does)")
        return
    machine = elf_machine(ctx.fw)
    t.expect(machine == EM_AARCH64, f"{ctx.fw} is an AArch64 ELF (e_machine {EM_AARCH64}), got {machine}")
    t.expect(bool(ctx.fw_prefix), f"the aarch64 auv_fw runs under an emulator (--fw-emulator), got "
                                  f"{ctx.fw_prefix}")
    off = ctx.path("offline")
    if not ctx.reuse:
        r = hilrun.subprocess.run([ctx.offline, "-s", ctx.scenario, "-o", off, "-c", "nn",
                                   "--duration-s", str(DURATION_S)], capture_output=True, text=True, timeout=300)
        t.expect(r.returncode == 0, f"auv_offline (host) exits 0, got {r.returncode}: {r.stderr[-500:]}")
    info = ctx.guest(timeout_s=360)
    t.note(f"lock-step run with the emulated aarch64 auv_fw: {info.get('sim_seconds', 0):.1f} s on the bus "
           f"for {DURATION_S} s simulated")
    fw_out = open(ctx.path("fw.out"), encoding="utf-8", errors="replace").read() \
        if os.path.exists(ctx.path("fw.out")) else ""
    t.expect("setsockopt failed" not in fw_out,
             "the emulated auv_fw configured its CAN_RAW socket; it reports 'setsockopt failed': this qemu-user "
             "does not translate SOL_CAN_RAW options (Debian 12's 7.2 answers ENOPROTOOPT; "
             "docs/vehicle-computer.md)")
    t.expect(info.get("fw_ready"), "the aarch64 auv_fw came up on the bus")
    t.expect(info.get("sim_rc") == 0, f"auv_sim exits 0 at the end of the duration, got {info.get('sim_rc')}")
    t.expect(info.get("fw_rc") == 0 and info.get("fw_stopped"),
             f"the aarch64 auv_fw exits 0 on SIGINT, got {info.get('fw_rc')} (stopped: {info.get('fw_stopped')})")
    for mine, theirs in (("fw.csv", "nn_fw.csv"), ("sim_plant.csv", "nn_plant.csv")):
        a, b = ctx.path(mine), os.path.join(off, theirs)
        if t.expect(os.path.exists(a) and os.path.exists(b), f"{a} and {b} exist"):
            diff = hilrun.first_difference(a, b)
            t.expect(diff is None, f"{mine} (aarch64 auv_fw over vcan) == {theirs} (x86-64 auv_offline) byte "
                                   f"for byte: {diff}")
    if not os.path.exists(ctx.path("candump.out")):
        t.expect(False, "candump.out was written")
        return
    frames = dbc.parse_candump(open(ctx.path("candump.out"), encoding="utf-8").read())
    drops = hilrun.candump_drops(ctx.path("candump.out"))
    t.note(f"candump: {len(frames)} frames, {drops} dropped")
    t.expect(drops == 0, f"candump lost no frame, it reports {drops}")
    by = hil_lockstep.check_log(ctx, frames, t)
    header, rows = hilrun.read_csv(ctx.path("fw.csv")) if os.path.exists(ctx.path("fw.csv")) else ([], [])
    _, answers = hil_lockstep.check_telemetry_vs_bus(ctx, rows, header, by, t)
    hil_lockstep.check_plant_vs_bus(ctx, answers, t)
    fw_sum = hilrun.read_kv(ctx.path("fw.summary")) if os.path.exists(ctx.path("fw.summary")) else {}
    sim_sum = hilrun.read_kv(ctx.path("sim.summary")) if os.path.exists(ctx.path("sim.summary")) else {}
    hil_lockstep.check_status(ctx, frames, fw_sum, t)
    hil_lockstep.check_clean_run(ctx, by, fw_sum, sim_sum, int(round(DURATION_S * 1000)), t)
    t.note(f"summary: answers={fw_sum.get('answers')} resends={sim_sum.get('resends')} "
           f"worst_step_us={fw_sum.get('worst_step_us')} (emulated)")


if __name__ == "__main__":
    hilrun.main(host, guest, needs=("sim", "offline"))  # --fw: checked in host()
