#!/usr/bin/python3
"""dbc.py — an independent reading of config/can/auv.dbc for the HIL tests (requirement: a candump -L log
of a HIL run is decoded by a decoder written in the test from the DBC alone, not the production codec;
docs/protocol.md §7).

Written from the DBC text and config/can/README.md only; nothing here looks at firmware/protocol. It gives:
  * Dbc(path): messages (id, name, length, cycle time, FD/BRS) and signals (start bit, length, Intel order,
    signedness, factor, offset, [min|max], VAL_ tables), parsed from BO_/SG_/VAL_/BA_ lines;
  * Message.decode(data) / Message.encode(values, counter): raw <-> physical, little-endian, with the E2E
    header (byte 0 = CRC-8/SAE-J1850 over [ID & 0xFF, ID >> 8, bytes 1..len-1], byte 1 bits 0-3 = alive
    counter);
  * crc8_j1850(bytes) and e2e_crc(can_id, data);
  * parse_candump(text): `candump -L` log lines → Frame(ts, iface, can_id, fd, flags, data);
  * frame_bits(...): the worst-case bit count of a frame per README "Bus load" (ISO 11898-1), for the bus
    load check.
Run it as a program for its self-check (CRC check value, a round trip per message, DBC facts).
Python 3 standard library only.
"""

import math
import re
import sys

# ---------------------------------------------------------------------------------------------------------
# E2E: CRC-8/SAE-J1850 (README "End-to-end protection"): poly 0x1D, init 0xFF, no reflection, xor-out 0xFF.


def crc8_j1850(data, init=0xFF):
    crc = init
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def e2e_crc(can_id, data):
    """CRC of a frame: over [ID & 0xFF, ID >> 8, data[1:]] (the CAN ID is the E2E Data ID)."""
    return crc8_j1850(bytes([can_id & 0xFF, (can_id >> 8) & 0xFF]) + bytes(data[1:]))


def alive_counter(data):
    return data[1] & 0x0F if len(data) > 1 else None


# ---------------------------------------------------------------------------------------------------------
# DBC.

class Signal:
    def __init__(self, name, start, length, intel, signed, factor, offset, vmin, vmax, unit):
        self.name, self.start, self.length = name, start, length
        self.intel, self.signed = intel, signed
        self.factor, self.offset, self.vmin, self.vmax, self.unit = factor, offset, vmin, vmax, unit
        self.values = {}  # VAL_ table: raw -> label

    def raw_from(self, data):
        """Raw integer value of this signal in `data` (Intel byte order; bit i = bit i%8 of byte i//8)."""
        if not self.intel:
            raise ValueError(f"{self.name}: Motorola byte order not supported (the DBC has none)")
        word = int.from_bytes(bytes(data), "little")
        raw = (word >> self.start) & ((1 << self.length) - 1)
        if self.signed and raw & (1 << (self.length - 1)):
            raw -= 1 << self.length
        return raw

    def physical(self, raw):
        return raw * self.factor + self.offset

    def raw_of(self, value):
        """Physical → raw, rounded to nearest; not saturated (tests build out-of-range frames on purpose)."""
        return int(round((value - self.offset) / self.factor))

    def in_range(self, raw):
        """DBC [min|max] check on the physical value (+ half an LSB of slack for the decimal text), and the
        VAL_ table when there is one."""
        if self.values and raw not in self.values:
            return False
        v = self.physical(raw)
        slack = abs(self.factor) * 0.5
        return self.vmin - slack <= v <= self.vmax + slack

    def put(self, word, raw):
        lo = -(1 << (self.length - 1)) if self.signed else 0
        hi = (1 << (self.length - 1)) - 1 if self.signed else (1 << self.length) - 1
        if not lo <= raw <= hi:
            raise ValueError(f"{self.name}: raw {raw} does not fit {self.length} bits")
        mask = (1 << self.length) - 1
        return (word & ~(mask << self.start)) | ((raw & mask) << self.start)


class Message:
    def __init__(self, can_id, name, length, sender):
        self.id, self.name, self.length, self.sender = can_id, name, length, sender
        self.signals = {}
        self.cycle_ms = 0
        self.fd = False
        self.brs = False

    def decode(self, data):
        """Dict of physical values (VAL_ signals as raw ints) plus '_raw' (dict of raw ints)."""
        raws = {n: s.raw_from(data) for n, s in self.signals.items()}
        out = {n: (raws[n] if s.values else s.physical(raws[n])) for n, s in self.signals.items()}
        out["_raw"] = raws
        return out

    def check(self, data):
        """List of E2E / DBC problems of a received frame of this message (empty = good): length, CRC,
        reserved bits of byte 1, ranges."""
        problems = []
        if len(data) != self.length:
            return [f"{self.name}: length {len(data)}, DBC says {self.length}"]
        want = e2e_crc(self.id, data)
        if data[0] != want:
            problems.append(f"{self.name}: CRC byte 0x{data[0]:02X}, CRC-8/J1850 of the frame is 0x{want:02X}")
        if data[1] & 0xF0:
            problems.append(f"{self.name}: reserved bits 4-7 of byte 1 are 0x{data[1] >> 4:X}, not 0")
        for n, s in self.signals.items():
            if n in ("Crc", "AliveCounter"):
                continue
            raw = s.raw_from(data)
            if not s.in_range(raw):
                problems.append(f"{self.name}.{n}: raw {raw} ({s.physical(raw)} {s.unit}) outside "
                                f"[{s.vmin}|{s.vmax}]{' / VAL_ ' + str(sorted(s.values)) if s.values else ''}")
        return problems

    def encode(self, values, counter, raw=False, crc=None):
        """Frame bytes: signals from `values` (physical, or raw ints when raw=True; missing ones are 0),
        alive counter, then the CRC (computed unless `crc` is given, for bad-CRC frames)."""
        word = 0
        for n, v in values.items():
            s = self.signals[n]
            word = s.put(word, int(v) if raw or s.values else s.raw_of(v))
        word = self.signals["AliveCounter"].put(word, counter & 0x0F)
        data = bytearray(word.to_bytes(self.length, "little"))
        data[0] = e2e_crc(self.id, data) if crc is None else crc
        return bytes(data)


_BO = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)")
_SG = re.compile(r"^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*"
                 r"\[([^|]+)\|([^\]]+)\]\s*\"([^\"]*)\"")
_VAL = re.compile(r"^VAL_\s+(\d+)\s+(\w+)\s+(.*);")
_BA_MSG = re.compile(r"^BA_\s+\"(\w+)\"\s+BO_\s+(\d+)\s+(\S+)\s*;")
_BA_NET = re.compile(r"^BA_\s+\"(\w+)\"\s+(\S+)\s*;")


class Dbc:
    def __init__(self, path):
        self.path = path
        self.messages = {}  # id -> Message
        self.attrs = {}
        current = None
        with open(path, encoding="utf-8") as f:
            for line in f:
                m = _BO.match(line)
                if m:
                    current = Message(int(m.group(1)), m.group(2), int(m.group(3)), m.group(4))
                    self.messages[current.id] = current
                    continue
                m = _SG.match(line)
                if m and current is not None:
                    s = Signal(m.group(1), int(m.group(2)), int(m.group(3)), m.group(4) == "1",
                               m.group(5) == "-", float(m.group(6)), float(m.group(7)), float(m.group(8)),
                               float(m.group(9)), m.group(10))
                    current.signals[s.name] = s
                    continue
                if not line.strip():
                    current = None
                m = _VAL.match(line)
                if m:
                    table = dict((int(k), v) for k, v in re.findall(r"(-?\d+)\s+\"([^\"]*)\"", m.group(3)))
                    self.messages[int(m.group(1))].signals[m.group(2)].values = table
                    continue
                m = _BA_MSG.match(line)
                if m:
                    name, mid, val = m.group(1), int(m.group(2)), m.group(3).strip('"')
                    msg = self.messages[mid]
                    if name == "GenMsgCycleTime":
                        msg.cycle_ms = int(val)
                    elif name == "VFrameFormat":
                        msg.fd = int(val) in (14, 15)
                    elif name == "CANFD_BRS":
                        msg.brs = val == "1"
                    continue
                m = _BA_NET.match(line)
                if m:
                    self.attrs[m.group(1)] = m.group(2).strip('"')
        self.by_name = {m.name: m for m in self.messages.values()}

    def __getitem__(self, name):
        return self.by_name[name]

    @property
    def nominal_bps(self):
        return int(self.attrs.get("Baudrate", 1000000))

    @property
    def data_bps(self):
        return int(self.attrs.get("BaudrateCANFD", 5000000))

    def frame_time_us(self, msg):
        """Worst-case time on the bus of one frame of `msg` [µs] (README "Bus load")."""
        nominal, data = frame_bits(msg.length, msg.fd)
        return nominal * 1e6 / self.nominal_bps + data * 1e6 / (self.data_bps if msg.brs else self.nominal_bps)

    def documented_load(self):
        """{name: load fraction} at the DBC cycle times, and the total (README table)."""
        loads = {m.name: self.frame_time_us(m) / (m.cycle_ms * 1000.0)
                 for m in self.messages.values() if m.cycle_ms > 0}
        return loads, sum(loads.values())


def frame_bits(n, fd):
    """(nominal-phase bits, data-phase bits) of an n-byte frame, worst case (README "Bus load", ISO 11898-1).
    Classic: 55 + 10 n bits, all nominal (Davis et al. 2007 worst-case stuffing). FD: 33 nominal bits
    (SOF..BRS, 4 stuff bits, ACK, EOF, intermission); data phase ESI + DLC + 8n + ceil((5+8n)/4) dynamic
    stuff bits + 4-bit stuff count + CRC-17 (n <= 16) or CRC-21 with 6 or 7 fixed stuff bits + delimiter."""
    if not fd:
        return 55 + 10 * n, 0
    crc, fixed = (17, 6) if n <= 16 else (21, 7)
    return 33, 1 + 4 + 8 * n + math.ceil((5 + 8 * n) / 4) + 4 + crc + fixed + 1


# ---------------------------------------------------------------------------------------------------------
# candump -L logs: "(1700000000.123456) vcan0 123#DEADBEEF", FD "123##<flags><data>", RTR "123#R",
# error frames with CAN_ERR_FLAG in an 8-digit id.

class Frame:
    __slots__ = ("ts", "iface", "can_id", "extended", "fd", "flags", "rtr", "error", "data")

    def __init__(self, ts, iface, can_id, extended, fd, flags, rtr, error, data):
        self.ts, self.iface, self.can_id, self.extended = ts, iface, can_id, extended
        self.fd, self.flags, self.rtr, self.error, self.data = fd, flags, rtr, error, data

    def line(self):
        """Back to a candump -L line (what canplayer reads)."""
        ident = f"{self.can_id:08X}" if self.extended else f"{self.can_id:03X}"
        body = f"#{self.flags:X}{self.data.hex().upper()}" if self.fd else self.data.hex().upper()
        return f"({self.ts:.6f}) {self.iface} {ident}#{body}"

    def __repr__(self):
        return self.line()


_LOG = re.compile(r"^\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#(#?)(.*)$")


def parse_candump_line(line):
    m = _LOG.match(line.strip())
    if not m:
        return None
    ts, iface, ident, fd, rest = float(m.group(1)), m.group(2), m.group(3), m.group(4) == "#", m.group(5)
    value = int(ident, 16)
    extended = len(ident) == 8
    error = extended and bool(value & 0x20000000)
    can_id = value & (0x1FFFFFFF if extended else 0x7FF)
    flags, rtr = 0, False
    if fd:
        flags, rest = int(rest[0], 16), rest[1:]
    elif rest.startswith(("R", "r")):
        rtr, rest = True, ""
    rest = rest.replace(".", "")
    if len(rest) % 2:
        return None
    return Frame(ts, iface, can_id, extended, fd, flags, rtr, error, bytes.fromhex(rest))


def parse_candump(text):
    """All frames of a candump -L log (lines that are not frames are skipped)."""
    out = []
    for line in text.splitlines():
        f = parse_candump_line(line)
        if f is not None:
            out.append(f)
    return out


def counter_problems(frames, name):
    """Alive-counter sequence check of one sender's frames: each next counter must be +1 mod 16.
    Returns a list of (index, previous counter, counter) for every jump."""
    bad = []
    prev = None
    for i, f in enumerate(frames):
        c = alive_counter(f.data)
        if prev is not None and c != (prev + 1) % 16:
            bad.append((i, prev, c))
        prev = c
    return bad


# ---------------------------------------------------------------------------------------------------------

def _selfcheck(path):
    fails = []

    def expect(cond, what):
        if not cond:
            fails.append(what)

    expect(crc8_j1850(b"123456789") == 0x4B,
           f"CRC-8/J1850 check value: expected 0x4B, got 0x{crc8_j1850(b'123456789'):02X}")
    # Zero-length and known single byte: CRC of b'\x00' with this parametrisation (init FF, xorout FF).
    expect(crc8_j1850(b"") == 0x00, "CRC of nothing is init ^ xorout = 0x00")
    d = Dbc(path)
    expect(sorted(d.messages) == [0x010, 0x100, 0x110, 0x180, 0x300],
           f"messages: expected 0x010 0x100 0x110 0x180 0x300, got {[hex(i) for i in sorted(d.messages)]}")
    nav = d["NavState"]
    expect(nav.length == 64 and nav.fd and nav.brs and nav.cycle_ms == 1, "NavState: 64 B, FD+BRS, 1 ms")
    expect(not d["EStopArm"].fd and d["EStopArm"].length == 3, "EStopArm: classic, 3 B")
    expect(nav.signals["Roll"].factor == 1e-7 and nav.signals["PosX"].signed, "Roll 1e-7, PosX signed")
    expect(d["ThrusterCmd"].signals["Readiness"].values == {0: "Standby", 1: "Engaged"}, "Readiness VAL_")
    # Round trip per message with values at the extremes and an odd counter.
    vals = {"Tick": 4294967295, "PosX": -12.3456, "PosY": 99999.9999, "PosZ": 0.0001, "Roll": -3.1415927,
            "Pitch": 1.5707963, "Yaw": 0.5, "VelU": -49.999999, "VelV": 1e-6, "VelW": 0, "RateP": 19.999999,
            "RateQ": -20, "RateR": 0.25}
    frame = nav.encode(vals, 13)
    dec = nav.decode(frame)
    for k, v in vals.items():
        lsb = nav.signals[k].factor
        expect(abs(dec[k] - v) <= lsb * 0.5 + 1e-12, f"NavState.{k}: encoded {v}, decoded {dec[k]}")
    expect(alive_counter(frame) == 13 and not nav.check(frame), f"NavState frame problems: {nav.check(frame)}")
    expect(frame[2:4] == b"\0\0" and frame[56:] == bytes(8), "NavState reserved bytes 2-3, 56-63 are zero")
    # Byte positions: Tick at bytes 4..7 little-endian.
    expect(frame[4:8] == b"\xff\xff\xff\xff", "Tick at bytes 4-7")
    t = nav.encode({"Tick": 0x01020304}, 0)
    expect(t[4:8] == b"\x04\x03\x02\x01", f"Tick little-endian: got {t[4:8].hex()}")
    cmd = d["ThrusterCmd"]
    c = cmd.encode({"Readiness": 1, "NavTick": 7, "Cmd0": 1.0, "Cmd1": -1.0, "Cmd7": 0.5}, 15)
    dc = cmd.decode(c)
    expect(dc["_raw"]["Cmd0"] == 32767 and dc["_raw"]["Cmd1"] == -32767, f"Cmd raw ±32767: {dc['_raw']}")
    expect(c[8:10] == (32767).to_bytes(2, "little") and c[10:12] == (-32767).to_bytes(2, "little", signed=True),
           "Cmd0 at bytes 8-9, Cmd1 at 10-11")
    expect(not cmd.check(c), f"ThrusterCmd problems: {cmd.check(c)}")
    bad = bytearray(c)
    bad[3] ^= 1
    expect(any("CRC" in p for p in cmd.check(bad)), "a flipped reserved bit fails the CRC")
    raw_min = bytearray(cmd.encode({"Cmd2": -32768}, 0, raw=True))
    expect(any("Cmd2" in p for p in cmd.check(raw_min)), "raw -32768 is out of range")
    # A frame under the wrong ID fails its CRC (the ID is in the CRC).
    expect(e2e_crc(0x100, c) != e2e_crc(0x110, c), "the ID enters the CRC")
    e = d["EStopArm"].encode({"Command": 2}, 1)
    expect(len(e) == 3 and e[2] == 2 and e[1] == 1, f"EStopArm EStop counter 1: {e.hex()}")
    # candump -L parsing, both formats.
    fr = parse_candump("(1700000000.000001) vcan0 110##5" + frame.hex() + "\n"
                       "(1700000000.000002) vcan0 010#" + e.hex().upper() + "\njunk\n")
    expect(len(fr) == 2 and fr[0].fd and fr[0].flags == 5 and fr[0].data == frame and fr[1].can_id == 0x10
           and not fr[1].fd and fr[1].data == e, "candump -L parse")
    expect(parse_candump_line(fr[0].line()).data == frame, "Frame.line round trip")
    # Bus load table of the README: per-frame worst-case times and the 27.7 % total.
    want_us = {"EStopArm": 85, "ThrusterCmd": 89, "NavState": 169, "EscFeedback": 81, "ControllerStatus": 105}
    for n, us in want_us.items():
        got = d.frame_time_us(d[n])
        expect(abs(got - us) < 1e-6, f"{n}: README worst-case time {us} µs, computed {got} µs")
    _, total = d.documented_load()
    expect(abs(total * 100 - 27.75) < 0.01, f"total bus load: README 27.7 %, computed {total * 100:.3f} %")
    return fails


if __name__ == "__main__":
    dbc_path = sys.argv[1] if len(sys.argv) > 1 else "config/can/auv.dbc"
    problems = _selfcheck(dbc_path)
    for p in problems:
        print("FAIL:", p)
    print("dbc.py self-check:", "ok" if not problems else f"{len(problems)} failure(s)")
    sys.exit(1 if problems else 0)
