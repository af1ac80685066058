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
  4. the socket options: qemu-user (Debian 12's 7.2, and 10.0) does not translate setsockopt at level
     SOL_CAN_RAW, nor SO_TIMESTAMPNS and SO_RXQ_OVFL, so --fw-preload (tests/hil/qemu/SockoptShim.cpp, built by the aarch64 preset) hands those
     calls, with the socket, to SockoptHelper below, which makes them in the guest kernel. The check: the
     helper saw CAN_RAW_FILTER, CAN_RAW_ERR_FILTER, CAN_RAW_FD_FRAMES, SO_TIMESTAMPNS and SO_RXQ_OVFL,
     nothing else, and the kernel took each. Every frame the firmware reads and writes is still its own aarch64 code on a real CAN_RAW socket.
DURATION_S = 3 s: 3000 lock-step round trips with an emulated controller, about 30-60 s of bus time in
User-Mode Linux on this VM.
"""
import json
import os
import socket
import struct
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hil_lockstep  # noqa: E402
import hilrun  # noqa: E402

DURATION_S = 3.0
EM_AARCH64 = 183  # ELF e_machine of AArch64 (the System V ABI's machine table)


SOL_CAN_RAW = 101  # linux/can/raw.h: SOL_CAN_BASE (100) + CAN_RAW (1)
CAN_RAW_OPTIONS = {1: "CAN_RAW_FILTER", 2: "CAN_RAW_ERR_FILTER", 3: "CAN_RAW_LOOPBACK",
                   4: "CAN_RAW_RECV_OWN_MSGS", 5: "CAN_RAW_FD_FRAMES", 6: "CAN_RAW_JOIN_FILTERS"}
SOL_SOCKET_OPTIONS = {35: "SO_TIMESTAMPNS", 40: "SO_RXQ_OVFL"}  # asm-generic/socket.h (aarch64 and x86-64 alike)
# What hal/linux/SocketCanPort.cpp sets and qemu-user 7.2 does not translate.
EXPECTED_OPTIONS = {"CAN_RAW_FILTER", "CAN_RAW_ERR_FILTER", "CAN_RAW_FD_FRAMES", "SO_TIMESTAMPNS", "SO_RXQ_OVFL"}


class SockoptHelper:
    """The native side of tests/hil/qemu/SockoptShim.cpp: on an abstract Unix seqpacket socket, each request is
    one setsockopt (level, name, length, bytes) with the socket itself passed by SCM_RIGHTS; the helper makes
    the call in the kernel and answers (result, errno). Only SOL_CAN_RAW and the two SOL_SOCKET options of
    SOL_SOCKET_OPTIONS are accepted."""

    def __init__(self, name):
        self.name = name  # '@' + abstract name, as the shim reads AUV_SOCKOPT_HELPER
        self.calls = []
        self.stop = threading.Event()
        self.srv = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        self.srv.bind(b"\0" + name[1:].encode() + b"\0")  # the shim's exact address: NUL, name, NUL
        self.srv.listen(16)
        self.srv.settimeout(0.2)
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    def serve(self):
        while not self.stop.is_set():
            try:
                conn, _ = self.srv.accept()
            except socket.timeout:
                continue
            with conn:
                conn.settimeout(5.0)
                try:
                    self.answer(conn)
                except OSError as e:
                    self.calls.append({"error": f"helper: {e}"})

    def answer(self, conn):
        msg, anc, _, _ = conn.recvmsg(4096, socket.CMSG_SPACE(struct.calcsize("i")))
        fds = [struct.unpack("i", data[:4])[0] for level, kind, data in anc
               if level == socket.SOL_SOCKET and kind == socket.SCM_RIGHTS]
        level, name, length = struct.unpack_from("<iiI", msg)
        value = msg[12:12 + length]
        table = CAN_RAW_OPTIONS if level == SOL_CAN_RAW else SOL_SOCKET_OPTIONS if level == socket.SOL_SOCKET else {}
        call = {"level": level, "name": table.get(name, f"{level}/{name}"), "length": length}
        result, err = -1, 22  # EINVAL: not one socket, a short request, or an option not in the tables
        if len(fds) == 1 and len(value) == length and name in table:
            s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW, fileno=fds[0])
            try:
                s.setsockopt(level, name, value)
                result, err = 0, 0
            except OSError as e:
                result, err = -1, e.errno
            finally:
                s.detach()
        for fd in fds:
            os.close(fd)
        call["result"], call["errno"] = result, err
        self.calls.append(call)
        conn.send(struct.pack("<ii", result, err))

    def close(self):
        self.stop.set()
        self.thread.join(timeout=5)
        self.srv.close()


def guest(ctx):
    helper = SockoptHelper(f"@auv-sockopt-{os.getpid()}")
    env = {"AUV_SOCKOPT_HELPER": helper.name}
    if ctx.fw_preload and ctx.fw_prefix:
        # qemu-user's -E sets a variable for the emulated program only (the host loader of qemu never sees it).
        ctx.fw_prefix = [ctx.fw_prefix[0], "-E", f"LD_PRELOAD={ctx.fw_preload}", *ctx.fw_prefix[1:]]
    try:
        # The emulated controller starts and stops more slowly: longer bounds than group a's.
        hil_lockstep.run_guest(ctx, DURATION_S, ready_timeout_s=90.0, sim_timeout_s=300, fw_stop_timeout_s=30.0,
                               fw_env=env)
    finally:
        helper.close()
        with open(ctx.path("sockopt.json"), "w", encoding="utf-8") as f:
            json.dump(helper.calls, f, indent=1)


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
    if not ctx.fw_preload or not os.path.exists(ctx.fw_preload):
        t.expect(False, f"the socket-option shim exists at {ctx.fw_preload or '(no --fw-preload)'}: the aarch64 "
                        f"preset builds it (tests/hil/qemu/SockoptShim.cpp)")
        return
    info = ctx.guest(timeout_s=360)
    t.note(f"lock-step run with the emulated aarch64 auv_fw: {info.get('sim_seconds', 0):.1f} s on the bus "
           f"for {DURATION_S} s simulated")
    fw_out = open(ctx.path("fw.out"), encoding="utf-8", errors="replace").read() \
        if os.path.exists(ctx.path("fw.out")) else ""
    t.expect("setsockopt failed" not in fw_out,
             "the emulated auv_fw configured its CAN_RAW socket; it reports 'setsockopt failed': this qemu-user "
             "does not translate SOL_CAN_RAW options (Debian 12's 7.2 answers ENOPROTOOPT; "
             "docs/vehicle-computer.md)")
    calls = json.load(open(ctx.path("sockopt.json"), encoding="utf-8")) \
        if os.path.exists(ctx.path("sockopt.json")) else []
    names = {c.get("name") for c in calls}
    t.note(f"socket options made for the emulated auv_fw by the helper: "
           f"{[(c.get('name'), c.get('length'), c.get('result')) for c in calls]}")
    t.expect(names == EXPECTED_OPTIONS,
             f"the helper made exactly the options hal/linux/SocketCanPort.cpp sets that qemu-user does not "
             f"translate "
             f"{sorted(EXPECTED_OPTIONS)}, got {sorted(str(n) for n in names)}")
    t.expect(calls and all(c.get("result") == 0 for c in calls),
             f"the kernel accepted every forwarded option: {[c for c in calls if c.get('result') != 0][:3]}")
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
