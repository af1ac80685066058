#!/usr/bin/python3
"""hilrun.py — what every HIL test script (tests/hil/hil_*.py) shares: the two-phase run (host part, then the
CAN part inside tests/hil/vcan-run, then the checks on the host), process start/stop with bounded time, a
Python SocketCAN monitor/sender (independent of the production HAL), key=value summaries, telemetry CSV
reading and a check list whose every failure says what was expected and what was seen.

A test script calls hilrun.main(host_fn, guest_fn). CTest runs it on the host with
  --fw auv_fw --sim auv_sim [--offline auv_offline] --source <repo> --work <dir> [--vcan-run-args ...]
host_fn(ctx) may run things on the host first and must call ctx.guest([...extra vcan-run options]) to run
guest_fn(ctx) inside vcan-run (on the host's vcan or in User-Mode Linux); guest_fn writes its files into
ctx.work (the host's file system is the guest's: hostfs). host_fn then checks them. Exit status 0 = pass.
Python 3 standard library only.
"""

import argparse
import atexit
import json
import os
import shlex
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# The guest part runs under Debian's interpreter (a pyenv shim would cost extra processes inside UML).
PYTHON = "/usr/bin/python3" if os.access("/usr/bin/python3", os.X_OK) else sys.executable
sys.path.insert(0, HERE)
import dbc  # noqa: E402

# SupervisorReason bits (contracts: fault_reasons = SupervisorReason | core faults; SupervisorState.hpp).
REASON_NAV_STALE = 1 << 8
REASON_NAV_INVALID = 1 << 9
REASON_ESTOP = 1 << 10
STATE_BOOT, STATE_DISARMED, STATE_ARMED, STATE_FAULT = 0, 1, 2, 3
STATE_NAMES = {0: "boot", 1: "disarmed", 2: "armed", 3: "fault"}
CMD_DISARM, CMD_ARM, CMD_ESTOP = 0, 1, 2


# ---------------------------------------------------------------------------------------------------------
class Check:
    """Collects failures; finish() prints them and returns the exit status."""

    def __init__(self, name):
        self.name = name
        self.failures = []
        self.notes = []

    def expect(self, cond, message):
        if not cond:
            self.failures.append(message)
            print(f"FAIL: {message}", flush=True)
        return bool(cond)

    def note(self, message):
        self.notes.append(message)
        print(f"  {message}", flush=True)

    def finish(self):
        print(f"{self.name}: {'PASS' if not self.failures else f'FAIL ({len(self.failures)})'}", flush=True)
        for f in self.failures:
            print(f"  - {f}")
        return 0 if not self.failures else 1


def parse_kv(text):
    out = {}
    for line in text.splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


def read_kv(path):
    with open(path, encoding="utf-8") as f:
        return parse_kv(f.read())


def kv_int(d, key, default=-1):
    try:
        return int(d[key])
    except (KeyError, ValueError):
        return default


def read_csv(path):
    """(header list, rows as lists of strings)."""
    with open(path, encoding="utf-8") as f:
        lines = [ln.rstrip("\n") for ln in f if ln.strip()]
    if not lines:
        return [], []
    return lines[0].split(","), [ln.split(",") for ln in lines[1:]]


def first_difference(path_a, path_b):
    """None when the files are byte-identical, else a description of the first differing line."""
    with open(path_a, "rb") as f:
        a = f.read()
    with open(path_b, "rb") as f:
        b = f.read()
    if a == b:
        return None
    la, lb = a.split(b"\n"), b.split(b"\n")
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            return (f"line {i + 1} differs:\n      {path_a}: {x[:300].decode(errors='replace')}\n"
                    f"      {path_b}: {y[:300].decode(errors='replace')}")
    return f"{path_a} has {len(la)} lines, {path_b} has {len(lb)} lines (one is a prefix of the other)"


# ---------------------------------------------------------------------------------------------------------
class Procs:
    """Processes started by a test; everything still running is stopped (SIGINT, then SIGKILL) at exit."""

    def __init__(self, work):
        self.work = work
        self.procs = []
        atexit.register(self.stop_all)

    def start(self, name, argv, env=None):
        out = open(os.path.join(self.work, name + ".out"), "w", encoding="utf-8")
        full_env = dict(os.environ, **(env or {}))
        p = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=full_env)
        p.hil_name = name
        p.hil_out = out
        p.hil_t0 = time.time()
        self.procs.append(p)
        print(f"[{time.strftime('%H:%M:%S')}] start {name}: {' '.join(argv)}", flush=True)
        return p

    @staticmethod
    def wait(p, timeout):
        """Exit status, or None if it did not exit within timeout [s]."""
        try:
            return p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, p, sig=signal.SIGINT, timeout=15.0):
        """Send sig, wait up to timeout; SIGKILL after that. Returns (exit status, exited_by_itself)."""
        if p.poll() is None:
            p.send_signal(sig)
            rc = self.wait(p, timeout)
            if rc is None:
                p.kill()
                p.wait()
                p.hil_out.close()
                return p.returncode, False
        p.hil_out.close()
        return p.returncode, True

    def stop_logger(self, p, timeout=15.0):
        """Stop a logging process (candump) once its output has stopped growing: it has read everything
        the kernel queued for it."""
        path = os.path.join(self.work, p.hil_name + ".out")
        deadline = time.time() + timeout
        last = -1
        while time.time() < deadline and p.poll() is None:
            p.hil_out.flush()
            size = os.path.getsize(path) if os.path.exists(path) else 0
            if size == last:
                break
            last = size
            time.sleep(0.3)
        return self.stop(p, timeout=5)

    def stop_all(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait()

    def output(self, name):
        path = os.path.join(self.work, name + ".out")
        return open(path, encoding="utf-8", errors="replace").read() if os.path.exists(path) else ""


# ---------------------------------------------------------------------------------------------------------
SO_TIMESTAMP = getattr(socket, "SO_TIMESTAMP", 29)  # Linux asm-generic/socket.h (not exported by Python)
_CANFD = struct.Struct("=IBBBB64s")
_CAN = struct.Struct("=IB3x8s")
CANFD_BRS = 0x01


class Bus:
    """A raw CAN socket of the test itself (Python's AF_CAN): a monitor thread that records every frame
    others send (kernel loopback) with its kernel receive time (SO_TIMESTAMP, the clock of candump -L and
    time.time()), and send() for frames the test makes. Survives the link going down. The thread may lag
    behind the bus: compare frame times, not the order of arrival in this list, with the test's actions."""

    def __init__(self, ifname, record=True):
        self.ifname = ifname
        self.frames = []  # (host time, can_id, data bytes, fd)
        self.lock = threading.Lock()
        self.cond = threading.Condition(self.lock)
        self.tx = self._open()
        self.running = True
        self.thread = None
        if record:
            self.rx = self._open()
            self.rx.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMP, 1)
            self.rx.settimeout(0.05)
            self.thread = threading.Thread(target=self._loop, daemon=True)
            self.thread.start()

    def _open(self):
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FD_FRAMES, 1)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        s.bind((self.ifname,))
        return s

    def _loop(self):
        while self.running:
            try:
                raw, anc, _, _ = self.rx.recvmsg(72, 64)
            except socket.timeout:
                continue
            except OSError:
                time.sleep(0.01)  # ENETDOWN while the link is down: keep listening
                continue
            t = time.time()
            for level, kind, value in anc:  # the kernel's receive time (as candump's), not this thread's
                if level == socket.SOL_SOCKET and kind == SO_TIMESTAMP and len(value) >= 16:
                    sec, usec = struct.unpack("=qq", value[:16])
                    t = sec + usec * 1e-6
            if len(raw) == 72:
                can_id, length, flags, _, _, data = _CANFD.unpack(raw)
                fd = True
            else:
                can_id, length, data = _CAN.unpack(raw)
                fd = False
            with self.cond:
                self.frames.append((t, can_id & 0x1FFFFFFF, bytes(data[:length]), fd))
                self.cond.notify_all()

    def close(self):
        self.running = False
        if self.thread:
            self.thread.join(1.0)

    def send(self, can_id, data, fd=None):
        if fd is None:
            fd = len(data) > 8
        if fd:
            raw = _CANFD.pack(can_id, len(data), CANFD_BRS, 0, 0, bytes(data).ljust(64, b"\0"))
        else:
            raw = _CAN.pack(can_id, len(data), bytes(data).ljust(8, b"\0"))
        for attempt in range(3):
            try:
                self.tx.send(raw)
                return
            except OSError:  # a link down/up leaves ENETDOWN pending on the socket: reported once, then fine
                if attempt == 2:
                    raise
                time.sleep(0.01)

    def dump(self, path):
        """The recording as a candump -L style log (host receive times, not kernel timestamps)."""
        with self.lock:
            frames = list(self.frames)
        with open(path, "w", encoding="utf-8") as f:
            for ts, can_id, data, fd in frames:
                body = f"#{5 if fd else 0:X}{data.hex().upper()}" if fd else data.hex().upper()
                # 8 hex digits for a 29-bit ID, as candump -L writes it (the recording keeps no IDE flag: an
                # ID above 0x7FF is extended; the DroneCAN frames of the tests are all above it).
                ident = f"{can_id:08X}" if can_id > 0x7FF else f"{can_id:03X}"
                f.write(f"({ts:.6f}) {self.ifname} {ident}#{body}\n")

    def count(self):
        with self.lock:
            return len(self.frames)

    def since(self, index, can_id=None):
        with self.lock:
            return [f for f in self.frames[index:] if can_id is None or f[1] == can_id]

    def wait_for(self, pred, timeout, start=0):
        """Wait until a frame from index `start` on satisfies pred(frame); returns (frame, index) or None."""
        deadline = time.time() + timeout
        i = start
        with self.cond:
            while True:
                while i < len(self.frames):
                    if pred(self.frames[i]):
                        return self.frames[i], i
                    i += 1
                left = deadline - time.time()
                if left <= 0:
                    return None
                self.cond.wait(min(left, 0.1))

    def last(self, can_id):
        with self.lock:
            for f in reversed(self.frames):
                if f[1] == can_id:
                    return f
        return None


def candump_drops(path):
    """Frames candump reported as dropped (its -d DROPCOUNT lines: the socket buffer overflowed)."""
    total = 0
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("DROPCOUNT"):
                m = line.split("total drops")
                try:
                    total = max(total, int(m[1].strip(" )\n")))
                except (IndexError, ValueError):
                    total += 1
    return total


def nav_tick(d, frame):
    return d["NavState"].decode(frame[2])["_raw"]["Tick"]


def status_state(d, frame):
    return d["ControllerStatus"].decode(frame[2])["_raw"]["State"]


# ---------------------------------------------------------------------------------------------------------
class Ctx:
    def __init__(self, args, phase):
        self.args = args
        self.phase = phase
        self.source = os.path.abspath(args.source)
        self.work = os.path.abspath(args.work)
        self.fw = args.fw
        # A cross-built auv_fw runs under qemu-user: e.g. --fw-emulator "qemu-aarch64 -L /usr/aarch64-linux-gnu".
        self.fw_prefix = shlex.split(args.fw_emulator)
        self.fw_preload = os.path.abspath(args.fw_preload) if args.fw_preload else ""
        self.sim = args.sim
        self.offline = args.offline
        self.shim = args.shim
        self.dbc = dbc.Dbc(os.path.join(self.source, "config/can/auv.dbc"))
        self.fw_config = os.path.join(self.source, "config/firmware/npsauv_paper.toml")
        self.scenario = os.path.join(self.source, "config/scenarios/npsauv_paper.toml")
        self.ifname = os.environ.get("AUV_CAN_IF", "vcan0")
        self.backend = os.environ.get("AUV_HIL_BACKEND", "")
        self.check = Check(os.path.basename(sys.argv[0]))
        self.guest_status = None
        self.guest_seconds = 0.0
        self.reuse = args.reuse

    def path(self, name):
        return os.path.join(self.work, name)

    def guest(self, vcan_args=(), timeout_s=240):
        """Run this script's guest part inside vcan-run; returns its exit status (0 = it ran to the end)."""
        argv = [os.path.join(HERE, "vcan-run"), "--timeout", str(timeout_s), *vcan_args, "--",
                PYTHON, os.path.abspath(sys.argv[0]), "--phase", "guest", *self.args.passthrough]
        t0 = time.time()
        if self.reuse:  # checks only, on the files of the previous run
            r = subprocess.CompletedProcess(argv, 0)
        else:
            print(f"[{time.strftime('%H:%M:%S')}] vcan-run {' '.join(vcan_args)}", flush=True)
            r = subprocess.run(argv, cwd=self.work)
        self.guest_seconds = time.time() - t0
        self.guest_status = r.returncode
        print(f"[{time.strftime('%H:%M:%S')}] guest part: exit {r.returncode} after {self.guest_seconds:.1f} s",
              flush=True)
        info = {}
        if os.path.exists(self.path("guest.json")):
            with open(self.path("guest.json"), encoding="utf-8") as f:
                info = json.load(f)
        self.check.expect(r.returncode == 0, f"the CAN part inside vcan-run runs to the end (exit 0), it exited "
                                             f"{r.returncode} (124 = timeout, 125 = vcan-run set-up)")
        return info

    def save_guest(self, info):
        info["backend"] = self.backend
        with open(self.path("guest.json"), "w", encoding="utf-8") as f:
            json.dump(info, f, indent=1)

    # Common process starts -------------------------------------------------------------------------------
    def start_fw(self, procs, name="fw", timing="lock_step", extra=(), env=None):
        argv = [*self.fw_prefix, self.fw, "-c", self.fw_config, "-i", self.ifname, "--timing", timing, "--no-rt",
                "--telemetry", self.path(name + ".csv"), "--summary", self.path(name + ".summary"), *extra]
        return procs.start(name, argv, env=env)

    def start_sim(self, procs, duration_s, name="sim", mode="lockstep", operator="auto", extra=()):
        argv = [self.sim, "-s", self.scenario, "-i", self.ifname, "--mode", mode, "--duration-s", str(duration_s),
                "--operator", operator, "--plant-csv", self.path(name + "_plant.csv"),
                "--summary", self.path(name + ".summary"), *extra]
        return procs.start(name, argv)

    def start_candump(self, procs, name="can"):
        """candump -L with an 8 MiB socket buffer (-r; UML reads slowly) and drop reporting (-d: lines
        "DROPCOUNT: ..." in the log, which parse_candump skips and candump_drops counts)."""
        argv = ["candump", "-L", "-d", "-r", str(8 << 20), self.ifname]
        return procs.start(name + "dump", argv), self.path(name + "dump.out")


def wait_fw_ready(ctx, bus, fw, timeout=60.0):
    """auv_fw is up when its first frame (ThrusterCmd or ControllerStatus) is on the bus."""
    r = bus.wait_for(lambda f: f[1] in (0x100, 0x300), timeout)
    ok = ctx.check.expect(r is not None and fw.poll() is None,
                          f"auv_fw puts a ThrusterCmd or ControllerStatus frame on the bus within {timeout} s of "
                          f"starting (ready), seen: {'a frame' if r else 'none'}, auv_fw "
                          f"{'running' if fw.poll() is None else 'exited ' + str(fw.poll())}")
    return ok


class EStopArmSender:
    """The operator console of the test: EStopArm frames with the right CRC and alive counter, sent with
    cansend (can-utils as the independent peer) or through the test's own socket."""

    def __init__(self, ctx, bus=None, counter=0):
        self.ctx = ctx
        self.bus = bus
        self.counter = counter
        self.sent = []  # (host time, command, counter)

    def frame(self, command, counter=None, crc=None):
        c = self.counter if counter is None else counter
        return self.ctx.dbc["EStopArm"].encode({"Command": command}, c, crc=crc)

    def send(self, command, via="cansend"):
        data = self.frame(command)
        t = time.time()
        if via == "cansend":
            subprocess.run(["cansend", self.ctx.ifname, f"010#{data.hex().upper()}"], check=False, timeout=20)
        else:
            self.bus.send(0x010, data, fd=False)
        self.sent.append((t, command, self.counter))
        self.counter = (self.counter + 1) & 0x0F
        return t


# ---------------------------------------------------------------------------------------------------------
def main(host_fn, guest_fn, needs=("fw", "sim")):
    ap = argparse.ArgumentParser()
    ap.add_argument("--phase", default="host", choices=["host", "guest"])
    ap.add_argument("--fw", default="")
    ap.add_argument("--fw-emulator", default="", help="command line that runs --fw (qemu-user for a cross build)")
    ap.add_argument("--fw-preload", default="", help="a library the test preloads into the emulated --fw "
                                                    "(hil_aarch64.py: tests/hil/qemu/SockoptShim.cpp)")
    ap.add_argument("--sim", default="")
    ap.add_argument("--offline", default="")
    ap.add_argument("--shim", default="")
    ap.add_argument("--ctl", default="", help="auv_ctl, the operator console (hil_ctl.py drives auv_fw with it)")
    ap.add_argument("--source", default=os.path.dirname(os.path.dirname(HERE)))
    ap.add_argument("--work", required=True)
    ap.add_argument("--reuse", action="store_true", help="run no process: re-check the previous run's files")
    args = ap.parse_args()
    # Everything but --phase is passed on to the guest part (guest() adds --phase guest).
    pt = []
    it = iter(sys.argv[1:])
    for a in it:
        if a == "--phase":
            next(it, None)
            continue
        pt.append(a)
    args.passthrough = pt
    ctx = Ctx(args, args.phase)
    if args.phase == "guest":
        os.chdir(ctx.work)
        guest_fn(ctx)
        sys.exit(0)
    os.makedirs(ctx.work, exist_ok=True)
    for f in [] if args.reuse else os.listdir(ctx.work):
        p = os.path.join(ctx.work, f)
        if os.path.isfile(p):
            os.remove(p)
    for n in needs:
        exe = getattr(args, n)
        if not exe or not os.access(exe, os.X_OK):
            print(f"{os.path.basename(sys.argv[0])}: needs --{n} (an executable), got '{exe}'")
            sys.exit(1)
    t0 = time.time()
    host_fn(ctx)
    ctx.check.note(f"total {time.time() - t0:.1f} s (CAN part {ctx.guest_seconds:.1f} s)")
    sys.exit(ctx.check.finish())
