#!/usr/bin/python3
"""hil_restart.py — group restart: a restarted auv_fw comes up disarmed (what makes Restart=on-failure of
auv-nn-firmware.service safe; docs/packaging.md), and auv_fw speaks the systemd notification protocol.

One vcan-run boot, auv_fw in lock-step with auv_sim --operator none; the test is the operator console: it
sends the current command (EStopArm through its own socket, CRC and alive counter from dbc.py) on change and
every 100 ms, as config/can/README.md schedules it.
  1. Disarm, then Arm: the first auv_fw arms (ControllerStatus armed, Engaged ThrusterCmd).
  2. The first auv_fw is SIGKILLed while armed (what systemd restarts after: no Standby zeros, no summary).
  3. A second auv_fw starts while the console keeps sending Arm (no new Disarm -> Arm edge), with
     NOTIFY_SOCKET (an abstract socket the test listens on) and WATCHDOG_USEC set as systemd sets them.
     Expected, decoded from the bus: every ControllerStatus of the new process says boot or disarmed, never
     armed; every ThrusterCmd is Standby zeros; the Arm frames reach it (summary op_accepted, arm_refusals);
     on the notification socket READY=1 first, then WATCHDOG=1 pings at about WATCHDOG_USEC / 2.
  4. Disarm, then Arm (an edge): the new process arms and sends Engaged commands; on SIGINT it sends
     STOPPING=1 and exits 0 with summary arms=1.
If auv_sim gives up on the silent bus during the restart (lock-step: 5 s without an answer) a new one is
started; the firmware's behaviour is what is checked.
"""
import os
import signal
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402
import hilrun  # noqa: E402

WATCHDOG_USEC = 400_000      # [µs] the new auv_fw pings every 200 ms while its loop iterates
CONSOLE_PERIOD_S = 0.1       # [s] EStopArm period (config/can/README.md)
HOLD_MIN_S = 2.0             # [s] Arm stream into the disarmed new process, at least this long
HOLD_MIN_ANSWERS = 200       # ThrusterCmd answers of the new process during the hold, at least


class Console(threading.Thread):
    """The operator console: sends the current command on change and every CONSOLE_PERIOD_S."""

    def __init__(self, ctx, bus):
        super().__init__(daemon=True)
        self.sender = hilrun.EStopArmSender(ctx, bus)
        self.command = hilrun.CMD_DISARM
        self.lock = threading.Lock()
        self.wake = threading.Event()
        self.running = True

    def set(self, command):
        with self.lock:
            self.command = command
        self.wake.set()

    def run(self):
        while self.running:
            with self.lock:
                self.sender.send(self.command, via="socket")
            self.wake.wait(CONSOLE_PERIOD_S)
            self.wake.clear()

    def stop(self):
        self.running = False
        self.wake.set()
        self.join(2.0)


class NotifyListener(threading.Thread):
    """systemd's side of sd_notify: an abstract AF_UNIX datagram socket; records (time, message)."""

    def __init__(self, name):
        super().__init__(daemon=True)
        self.name = name
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind("\0" + name[1:])
        self.sock.settimeout(0.2)
        self.messages = []
        self.running = True

    def run(self):
        while self.running:
            try:
                data = self.sock.recv(4096)
            except socket.timeout:
                continue
            except OSError:
                break
            self.messages.append((time.time(), data.decode("utf-8", "replace")))

    def stop(self):
        self.running = False
        self.join(2.0)
        self.sock.close()


def wait_state(ctx, bus, state, timeout, after_t):
    return bus.wait_for(lambda f: f[1] == 0x300 and f[0] > after_t and hilrun.status_state(ctx.dbc, f) == state,
                        timeout)


def answers_since(bus, t0):
    return sum(1 for f in bus.since(0, 0x100) if f[0] > t0)


def guest(ctx):
    procs = hilrun.Procs(ctx.work)
    info = {}
    bus = hilrun.Bus(ctx.ifname)
    console = Console(ctx, bus)
    notify = NotifyListener(f"@auv_hil_restart_{os.getpid()}")
    notify.start()
    try:
        fw1 = ctx.start_fw(procs, "fw1")
        if not hilrun.wait_fw_ready(ctx, bus, fw1):
            return
        sim = ctx.start_sim(procs, 120, "sim", operator="none")
        console.start()
        bus.wait_for(lambda f: f[1] == 0x110 and hilrun.nav_tick(ctx.dbc, f) >= 40, 60)
        t = time.time()
        console.set(hilrun.CMD_ARM)
        info["t_arm1"] = t
        info["fw1_armed"] = wait_state(ctx, bus, hilrun.STATE_ARMED, 30, t) is not None
        r = bus.wait_for(lambda f: f[1] == 0x100 and f[0] > t and ctx.dbc["ThrusterCmd"].decode(f[2])["Readiness"] == 1,
                         30)
        info["fw1_engaged"] = r is not None
        time.sleep(0.5)

        # 2. SIGKILL while armed; the console keeps sending Arm.
        info["t_kill"] = time.time()
        fw1.send_signal(signal.SIGKILL)
        info["fw1_rc"] = fw1.wait()
        info["t_killed"] = time.time()
        time.sleep(0.3)

        # 3. The restart, as systemd would start it (notification socket and watchdog period in the environment).
        info["t_fw2_start"] = time.time()
        fw2 = ctx.start_fw(procs, "fw2", env={"NOTIFY_SOCKET": notify.name, "WATCHDOG_USEC": str(WATCHDOG_USEC)})
        if not hilrun.wait_fw_ready(ctx, bus, fw2):
            return
        if sim.poll() is not None:  # lock-step simulator gave up while nobody answered
            info["sim1_rc"] = sim.returncode
            sim = ctx.start_sim(procs, 120, "sim2", operator="none")
        t_dis = wait_state(ctx, bus, hilrun.STATE_DISARMED, 60, info["t_killed"])
        info["fw2_disarmed_t"] = t_dis[0][0] if t_dis else None
        t_hold = info["fw2_disarmed_t"] or time.time()
        deadline = time.time() + 60
        while time.time() < deadline and (time.time() - t_hold < HOLD_MIN_S or
                                          answers_since(bus, t_hold) < HOLD_MIN_ANSWERS):
            time.sleep(0.1)
        info["t_hold_end"] = time.time()
        info["arms_sent_in_hold"] = sum(1 for ts, c, _ in console.sender.sent
                                        if c == hilrun.CMD_ARM and t_hold < ts < info["t_hold_end"])

        # 4. Disarm -> Arm edge: the new process arms.
        console.set(hilrun.CMD_DISARM)
        info["t_disarm2"] = time.time()
        wait_state(ctx, bus, hilrun.STATE_DISARMED, 20, info["t_disarm2"] + 0.05)
        time.sleep(0.3)
        info["t_arm2"] = time.time()
        console.set(hilrun.CMD_ARM)
        info["fw2_armed"] = wait_state(ctx, bus, hilrun.STATE_ARMED, 30, info["t_arm2"]) is not None
        r = bus.wait_for(lambda f: f[1] == 0x100 and f[0] > info["t_arm2"] and
                         ctx.dbc["ThrusterCmd"].decode(f[2])["Readiness"] == 1, 30)
        info["fw2_engaged"] = r is not None
        time.sleep(0.5)
        info["t_stop"] = time.time()
        info["fw2_rc"], info["fw2_stopped"] = procs.stop(fw2)
        time.sleep(0.3)
        procs.stop(sim, timeout=5)
    finally:
        console.stop()
        time.sleep(0.3)
        notify.stop()
        info["notify"] = notify.messages
        info["console_sent"] = console.sender.sent
        procs.stop_all()
        bus.dump(ctx.path("bus.log"))
        bus.close()
        ctx.save_guest(info)


def standby_zeros(dec):
    return dec["Readiness"] == 0 and all(dec["_raw"][f"Cmd{i}"] == 0 for i in range(8))


def host(ctx):
    info = ctx.guest(timeout_s=300)
    t = ctx.check
    d = ctx.dbc
    t.expect(info.get("fw1_armed") and info.get("fw1_engaged"),
             f"first auv_fw armed and Engaged before the kill, armed={info.get('fw1_armed')} "
             f"engaged={info.get('fw1_engaged')}")
    t.expect(info.get("fw1_rc") == -signal.SIGKILL, f"first auv_fw killed by SIGKILL, exit {info.get('fw1_rc')}")
    if "sim1_rc" in info:
        t.note(f"auv_sim gave up during the restart (exit {info['sim1_rc']}); a second one was started")
    path = ctx.path("bus.log")
    if not t.expect(os.path.exists(path) and "t_hold_end" in info, "the bus recording and the hold phase exist"):
        return
    frames = dbc.parse_candump(open(path, encoding="utf-8").read())
    killed, hold_end, arm2 = info["t_killed"], info["t_hold_end"], info["t_arm2"]
    # The hold: from the kill to the Disarm, only the new process is on the bus.
    status = [(f.ts, d["ControllerStatus"].decode(f.data)["_raw"]["State"]) for f in frames
              if f.can_id == 0x300 and killed < f.ts < hold_end]
    cmds = [(f.ts, d["ThrusterCmd"].decode(f.data)) for f in frames if f.can_id == 0x100 and killed < f.ts < hold_end]
    states = sorted({s for _, s in status})
    t.note(f"restart: {len(status)} ControllerStatus and {len(cmds)} ThrusterCmd from the new auv_fw while the "
           f"console sent Arm ({info.get('arms_sent_in_hold')} Arm frames after it reached disarmed), states "
           f"{[hilrun.STATE_NAMES.get(s, s) for s in states]}")
    t.expect(info.get("fw2_disarmed_t") is not None, "restart: the new auv_fw reaches disarmed")
    t.expect(status and all(s in (hilrun.STATE_BOOT, hilrun.STATE_DISARMED) for s in status_states(status)),
             f"restart: the new auv_fw stays boot/disarmed under a standing Arm, ControllerStatus states seen "
             f"{[hilrun.STATE_NAMES.get(s, s) for s in states]}")
    not_standby = [c for _, c in cmds if not standby_zeros(c)]
    t.expect(len(cmds) >= HOLD_MIN_ANSWERS and not not_standby,
             f"restart: every ThrusterCmd of the new auv_fw under a standing Arm is Standby zeros: {len(cmds)} "
             f"frames (>= {HOLD_MIN_ANSWERS} expected), {len(not_standby)} are not")
    t.expect((info.get("arms_sent_in_hold") or 0) >= HOLD_MIN_S / CONSOLE_PERIOD_S * 0.5,
             f"restart: the console sent Arm frames to the disarmed new process, {info.get('arms_sent_in_hold')}")
    s = hilrun.read_kv(ctx.path("fw2.summary")) if os.path.exists(ctx.path("fw2.summary")) else {}
    t.expect(hilrun.kv_int(s, "arm_refusals") >= 1 and hilrun.kv_int(s, "op_accepted") >= 10,
             f"restart: the Arm frames reached the new auv_fw and were refused (summary op_accepted "
             f"{s.get('op_accepted')}, arm_refusals {s.get('arm_refusals')})")
    # The edge arms it.
    engaged = [f for f in frames if f.can_id == 0x100 and f.ts > arm2 and
               d["ThrusterCmd"].decode(f.data)["Readiness"] == 1]
    t.expect(info.get("fw2_armed") and len(engaged) > 10,
             f"restart: Disarm then Arm arms the new auv_fw (armed={info.get('fw2_armed')}, {len(engaged)} Engaged "
             f"ThrusterCmd after the Arm)")
    t.expect(hilrun.kv_int(s, "arms") == 1, f"restart: summary arms=1 (the edge only), got {s.get('arms')}")
    t.expect(info.get("fw2_rc") == 0 and info.get("fw2_stopped"), f"restart: new auv_fw exits 0 on SIGINT, got "
                                                                  f"{info.get('fw2_rc')}")
    check_notify(t, info)


def status_states(status):
    return [s for _, s in status]


def check_notify(t, info):
    msgs = info.get("notify", [])
    kinds = [m for _, m in msgs]
    t.note(f"sd_notify: {len(msgs)} messages: {sorted(set(kinds))}")
    if not t.expect(kinds and kinds[0] == "READY=1", f"sd_notify: READY=1 first, got {kinds[:3]}"):
        return
    ready_t = msgs[0][0]
    t.expect(ready_t > info["t_fw2_start"], "sd_notify: READY=1 after the start")
    pings = [ts for ts, m in msgs if m == "WATCHDOG=1" and ts < info["t_stop"]]
    span = info["t_stop"] - ready_t
    expected = span / (WATCHDOG_USEC / 2e6)
    t.note(f"sd_notify: {len(pings)} WATCHDOG=1 in {span:.1f} s (every {WATCHDOG_USEC / 2000:.0f} ms: "
           f"{expected:.0f} expected)")
    t.expect(len(pings) >= 0.5 * expected and len(pings) <= expected + 2,
             f"sd_notify: WATCHDOG=1 about every WATCHDOG_USEC/2 while the loop runs: {len(pings)} in {span:.1f} s, "
             f"expected {expected:.0f} (0.5x..+2)")
    # Receive times carry the listener thread's scheduling noise (UML), so the median gap is judged.
    gaps = sorted(b - a for a, b in zip(pings, pings[1:]))
    median = gaps[len(gaps) // 2] if gaps else 0.0
    t.expect(0.9 * WATCHDOG_USEC / 2e6 <= median <= 1.5 * WATCHDOG_USEC / 2e6,
             f"sd_notify: median gap between pings {median:.3f} s, expected WATCHDOG_USEC/2 = "
             f"{WATCHDOG_USEC / 2e6:.3f} s (0.9x..1.5x)")
    stopping = [ts for ts, m in msgs if m == "STOPPING=1"]
    t.expect(len(stopping) == 1 and stopping[0] >= info["t_stop"],
             f"sd_notify: one STOPPING=1 after SIGINT, got {len(stopping)}")
    t.expect(any(m == "STATUS=armed" for m in kinds) and any(m == "STATUS=disarmed" for m in kinds),
             f"sd_notify: STATUS= follows the state (disarmed, armed), got {[m for m in kinds if m.startswith('STATUS')]}")


if __name__ == "__main__":
    hilrun.main(host, guest)
