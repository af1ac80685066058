// FuzzFrames.cpp — fuzz target fuzz_frames (docs/fuzzing.md §2.1): every frame decoder of firmware/protocol
// (NavState, EStopArm, EscFeedback, ThrusterCmd, ControllerStatus, the DroneCAN esc.Status and RawCommand
// receivers) and the receive path (RxChannel per frame type behind one RxDispatcher) fed arbitrary frames:
// identifier, flags, length and payload from the input, sometimes sealed with a correct CRC and the next
// alive counter so the fuzzer gets past the E2E checks. Properties checked on every frame:
//   - decode: `out` is written only on kOk (CodecStatus.hpp, each codec header); a kOk decode yields finite
//     values inside the DBC ranges of config/can/auv.dbc and enums inside their VAL_ tables;
//   - round trip: a decoded message re-encodes (clamping and with NavState's out-of-range marker) to a frame
//     the decoder accepts with the same values ("the encoders never produce a frame their own decoder would
//     reject", CodecStatus.hpp), roll and yaw compared as angles (the encoder wraps them to (−π, π]);
//   - encode of arbitrary messages: kNonFinite leaves the frame untouched; otherwise the frame decodes to the
//     message within half an LSB (clamped to the range when saturated; kMark: rejected as out of range);
//   - receive path: each frame lands in exactly one counter of its channel; the verdict equals an
//     independent model of docs/protocol.md §5 (FuzzSupport.hpp ModelRx); latest() hands out exactly the
//     last accepted message, and only while its age ≤ the timeout; the dispatcher's total() is the sum;
//   - DroneCAN: a completed transfer has every field inside its DSDL range and a valid source node.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "FuzzSupport.hpp"
#include "protocol/ControllerStatusCodec.hpp"
#include "protocol/EStopArmCodec.hpp"
#include "protocol/EscFeedbackCodec.hpp"
#include "protocol/NavStateCodec.hpp"
#include "protocol/RxChannel.hpp"
#include "protocol/RxDispatcher.hpp"
#include "protocol/ThrusterCmdCodec.hpp"
#include "protocol/dronecan/CanId.hpp"
#include "protocol/dronecan/EscMessages.hpp"
#include "protocol/dronecan/Receivers.hpp"

namespace auv::fuzz {
namespace {

using protocol::DecodeStatus;
using protocol::EncodeStatus;

constexpr std::uint64_t kTimeoutNs = 20'000'000U;  //!< every channel's stale timeout here [ns]
constexpr double kRelTol = 1e-12;                  //!< slack on a DBC bound written as a decimal

/// |v| inside a DBC bound written as a decimal (relative slack for the decimal's last bit).
bool within(double v, double bound) {
  return std::isfinite(v) && std::fabs(v) <= bound * (1.0 + kRelTol);
}

/// Bitwise equality of doubles (NaN sentinels compare equal to themselves).
bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Two angles the same up to a whole turn, within `tol` [rad].
bool sameAngle(double a, double b, double tol) {
  const double d = std::remainder(a - b, 2.0 * std::numbers::pi);
  return std::fabs(d) <= tol;
}

// ---- per-codec properties --------------------------------------------------------------------------------

/// The DBC bounds of NavState value i (0–5 η, 6–11 ν), as written in config/can/auv.dbc.
double navBound(int i) {
  constexpr std::array<double, 12> kBound{1e5,  1e5,  1e5,  3.1415927, 1.5707964, 3.1415927,
                                          50.0, 50.0, 50.0, 20.0,      20.0,      20.0};
  return kBound[static_cast<std::size_t>(i)];
}
double navValue(const protocol::NavStateMsg& m, int i) {
  return i < 6 ? m.eta(i) : m.nu(i - 6);
}
bool sameMsg(const protocol::NavStateMsg& a, const protocol::NavStateMsg& b) {
  for (int i = 0; i < 12; ++i) {
    if (!sameBits(navValue(a, i), navValue(b, i))) {
      return false;
    }
  }
  return a.tick == b.tick;
}
void checkDecoded(const protocol::NavStateMsg& m) {
  for (int i = 0; i < 12; ++i) {
    AUV_FUZZ_CHECK(within(navValue(m, i), navBound(i)), "NavState decode kOk: value finite and in DBC range");
  }
}
/// Equal after a round trip: exact but for roll and yaw, which may come back wrapped by one turn (1 LSB).
bool roundTripEqual(const protocol::NavStateMsg& a, const protocol::NavStateMsg& b) {
  for (int i = 0; i < 12; ++i) {
    const bool angle = i == protocol::kWireRoll || i == protocol::kWireYaw;
    const double x = navValue(a, i);
    const double y = navValue(b, i);
    if (angle ? !sameAngle(x, y, 1.5e-7) : !sameBits(x, y)) {
      return false;
    }
  }
  return a.tick == b.tick;
}

bool sameMsg(const protocol::EStopArmMsg& a, const protocol::EStopArmMsg& b) {
  return a.command == b.command;
}
void checkDecoded(const protocol::EStopArmMsg& m) {
  AUV_FUZZ_CHECK(static_cast<std::uint8_t>(m.command) <= protocol::kOperatorCommandMax,
                 "EStopArm decode kOk: command inside its VAL_ table");
}
bool roundTripEqual(const protocol::EStopArmMsg& a, const protocol::EStopArmMsg& b) {
  return sameMsg(a, b);
}

bool sameMsg(const protocol::EscFeedbackMsg& a, const protocol::EscFeedbackMsg& b) {
  for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
    if (!sameBits(a.thrust_N(i), b.thrust_N(i))) {
      return false;
    }
  }
  return a.fault_mask == b.fault_mask;
}
void checkDecoded(const protocol::EscFeedbackMsg& m) {
  for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
    AUV_FUZZ_CHECK(within(m.thrust_N(i), 3276.7), "EscFeedback decode kOk: thrust finite and in ±3276.7 N");
  }
}
bool roundTripEqual(const protocol::EscFeedbackMsg& a, const protocol::EscFeedbackMsg& b) {
  return sameMsg(a, b);
}

bool sameMsg(const protocol::ThrusterCmdMsg& a, const protocol::ThrusterCmdMsg& b) {
  for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
    if (!sameBits(a.command(i), b.command(i))) {
      return false;
    }
  }
  return a.nav_tick == b.nav_tick && a.readiness == b.readiness;
}
void checkDecoded(const protocol::ThrusterCmdMsg& m) {
  for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
    AUV_FUZZ_CHECK(std::isfinite(m.command(i)) && std::fabs(m.command(i)) <= 1.0,
                   "ThrusterCmd decode kOk: command finite and in [-1, 1]");
  }
  AUV_FUZZ_CHECK(static_cast<std::uint8_t>(m.readiness) <= protocol::kThrusterReadinessMax,
                 "ThrusterCmd decode kOk: readiness inside its VAL_ table");
}
bool roundTripEqual(const protocol::ThrusterCmdMsg& a, const protocol::ThrusterCmdMsg& b) {
  return sameMsg(a, b);
}

bool sameMsg(const protocol::ControllerStatusMsg& a, const protocol::ControllerStatusMsg& b) {
  return a.state == b.state && a.fault_flags == b.fault_flags && a.overrun_count == b.overrun_count &&
         a.worst_step_us == b.worst_step_us && a.tick == b.tick && a.rx.bad_length == b.rx.bad_length &&
         a.rx.bad_crc == b.rx.bad_crc && a.rx.counter_jump == b.rx.counter_jump && a.rx.stale == b.rx.stale &&
         a.rx.out_of_range == b.rx.out_of_range && a.rx.unknown_id == b.rx.unknown_id;
}
void checkDecoded(const protocol::ControllerStatusMsg& m) {
  AUV_FUZZ_CHECK(static_cast<std::uint8_t>(m.state) <= protocol::kControllerStateMax,
                 "ControllerStatus decode kOk: state inside its VAL_ table");
}
bool roundTripEqual(const protocol::ControllerStatusMsg& a, const protocol::ControllerStatusMsg& b) {
  return sameMsg(a, b);
}

/// A message whose every field differs from anything a decoder writes (to see whether it wrote).
template <class Msg>
Msg sentinel() {
  Msg m{};
  if constexpr (requires { m.eta; }) {
    m.eta.setConstant(std::nan("1"));
    m.nu.setConstant(std::nan("1"));
    m.tick = 0xDEADBEEFU;
  } else if constexpr (requires { m.thrust_N; }) {
    m.thrust_N.setConstant(std::nan("1"));
    m.fault_mask = 0xA5U;
  } else if constexpr (requires { m.readiness; }) {
    m.command.setConstant(std::nan("1"));
    m.nav_tick = 0xDEADBEEFU;
    m.readiness = static_cast<protocol::ThrusterReadiness>(0xEEU);
  } else if constexpr (requires { m.command; }) {
    m.command = static_cast<protocol::OperatorCommand>(0xEEU);
  } else {
    m.state = static_cast<protocol::ControllerState>(0xEEU);
    m.tick = 0xDEADBEEFU;
  }
  return m;
}

template <class Codec>
EncodeStatus encodeAny(const typename Codec::Message& m, std::uint8_t counter, hal::CanFrame& f, bool mark) {
  if constexpr (std::is_same_v<Codec, protocol::NavStateCodec>) {
    return Codec::encode(m, counter, f, mark ? Codec::Overflow::kMark : Codec::Overflow::kClamp);
  } else {
    static_cast<void>(mark);
    return Codec::encode(m, counter, f);
  }
}

/// Decode one frame with Codec and check the decode and round-trip properties. Returns the status.
template <class Codec>
DecodeStatus decodeAndCheck(const hal::CanFrame& f) {
  using Msg = typename Codec::Message;
  const Msg guard = sentinel<Msg>();
  Msg out = guard;
  const DecodeStatus st = Codec::decode(f, out);
  if (st != DecodeStatus::kOk) {
    AUV_FUZZ_CHECK(sameMsg(out, guard), "decode: out written only on kOk");
    return st;
  }
  checkDecoded(out);
  for (const bool mark : {false, true}) {
    hal::CanFrame again{};
    const EncodeStatus es = encodeAny<Codec>(out, protocol::e2eCounter(f), again, mark);
    AUV_FUZZ_CHECK(es != EncodeStatus::kNonFinite, "round trip: a decoded message is encodable");
    AUV_FUZZ_CHECK(es == EncodeStatus::kOk,
                   "round trip: a decoded (in-range) message encodes without saturation");
    Msg back = guard;
    AUV_FUZZ_CHECK(Codec::decode(again, back) == DecodeStatus::kOk,
                   "round trip: re-encoded frame decodes kOk");
    AUV_FUZZ_CHECK(roundTripEqual(out, back), "round trip: re-encoded frame decodes to the same message");
    AUV_FUZZ_CHECK(again.id == Codec::kId && again.len == Codec::kLength && again.fd == Codec::kFd &&
                       !again.extended && protocol::e2eCounter(again) == protocol::e2eCounter(f),
                   "round trip: identity, length, format and counter as the DBC says");
  }
  return st;
}

// ---- the receive path ------------------------------------------------------------------------------------

std::uint64_t counterSum(const protocol::RxCounters& c) {
  return std::uint64_t{c.accepted} + c.bad_length + c.bad_crc + c.counter_jump + c.out_of_range +
         c.unknown_id;
}

/// One channel, its model and what the model says the channel must hold.
template <class Codec>
struct Lane {
  protocol::RxChannel<Codec> channel{kTimeoutNs};
  ModelRx model{Codec::kId, Codec::kLength};
  bool have = false;  //!< the model saw an accepted frame
  typename Codec::Message last{};
  std::uint64_t last_ns = 0U;
  std::uint64_t offered = 0U;

  /// After the dispatcher routed `f` to this channel with verdict `got`.
  void routed(const hal::CanFrame& f, protocol::RxResult got, DecodeStatus st, std::uint64_t now_ns) {
    ++offered;
    const ModelRx::Verdict want = model.offer(f, st);
    AUV_FUZZ_CHECK(got == want, "RxChannel verdict equals the §5 model");
    if (want == ModelRx::Verdict::kAccepted) {
      AUV_FUZZ_CHECK(Codec::decode(f, last) == DecodeStatus::kOk, "accepted frame decodes");
      have = true;
      last_ns = now_ns;
    }
    AUV_FUZZ_CHECK(counterSum(channel.counters()) == offered,
                   "RxChannel: every frame in exactly one counter");
  }

  /// latest() at now_ns against the model.
  void read(std::uint64_t now_ns) {
    typename Codec::Message got = sentinel<typename Codec::Message>();
    const protocol::Freshness fr = channel.latest(now_ns, got);
    if (!have) {
      AUV_FUZZ_CHECK(fr == protocol::Freshness::kNoData, "latest: no data before the first accepted frame");
      return;
    }
    const std::uint64_t age = now_ns > last_ns ? now_ns - last_ns : 0U;
    if (age > kTimeoutNs) {
      AUV_FUZZ_CHECK(fr == protocol::Freshness::kStale, "latest: data older than the timeout is refused");
      AUV_FUZZ_CHECK(sameMsg(got, sentinel<typename Codec::Message>()), "latest: nothing copied when stale");
    } else {
      AUV_FUZZ_CHECK(fr == protocol::Freshness::kFresh, "latest: fresh data is handed out");
      AUV_FUZZ_CHECK(sameMsg(got, last), "latest: exactly the last accepted message");
    }
  }
};

/// The DroneCAN receivers behind one frame route (every extended frame), with their range checks.
struct DroneCanSide {
  protocol::dronecan::EscStatusReceiver status{protocol::dronecan::kTransferTimeoutNs};
  protocol::dronecan::RawCommandReceiver raw{protocol::dronecan::kTransferTimeoutNs};
  std::uint64_t frames = 0U;

  void onFrame(const hal::CanFrame& f, std::uint64_t now_ns) {
    ++frames;
    namespace dc = protocol::dronecan;
    dc::EscStatusMsg s{};
    std::uint8_t node = 0U;
    if (status.offer(f, now_ns, s, node)) {
      AUV_FUZZ_CHECK(node >= dc::kMinNodeId && node <= dc::kMaxNodeId, "esc.Status: source node in [1, 127]");
      AUV_FUZZ_CHECK(s.rpm >= dc::kEscRpmMin && s.rpm <= dc::kEscRpmMax, "esc.Status: rpm is an int18");
      AUV_FUZZ_CHECK(s.power_rating_pct <= dc::kEscPowerRatingMax, "esc.Status: power rating is a uint7");
      AUV_FUZZ_CHECK(s.esc_index <= dc::kEscIndexMax, "esc.Status: ESC index is a uint5");
    }
    dc::RawCommandMsg c{};
    if (raw.offer(f, now_ns, c, node)) {
      AUV_FUZZ_CHECK(node >= dc::kMinNodeId && node <= dc::kMaxNodeId, "RawCommand: source node in [1, 127]");
      AUV_FUZZ_CHECK(c.count <= dc::kMaxRawCommands, "RawCommand: at most 20 elements");
      for (std::size_t i = 0; i < c.count; ++i) {
        AUV_FUZZ_CHECK(c.cmd[i] >= dc::kRawCommandMin && c.cmd[i] <= dc::kRawCommandMax,
                       "RawCommand: element is an int14");
      }
    }
  }
};

struct Rig {
  Lane<protocol::NavStateCodec> nav;
  Lane<protocol::EStopArmCodec> op;
  Lane<protocol::EscFeedbackCodec> esc;
  Lane<protocol::ThrusterCmdCodec> cmd;
  Lane<protocol::ControllerStatusCodec> status;
  DroneCanSide dronecan;
  protocol::RxDispatcher<6> rx;
  std::uint64_t now_ns = 0U;
  std::uint64_t unknown = 0U;

  Rig() {
    AUV_FUZZ_CHECK(rx.attach(nav.channel) && rx.attach(op.channel) && rx.attach(esc.channel) &&
                       rx.attach(cmd.channel) && rx.attach(status.channel),
                   "dispatcher takes five channels");
    // Every extended frame (bit 28 clear or set: two routes would be needed; bit 7 = message frames only).
    AUV_FUZZ_CHECK(
        (rx.attachFrames<&DroneCanSide::onFrame>(hal::CanIdFilter{0U, 0x80U, true}, dronecan, nullptr)),
        "dispatcher takes the DroneCAN route");
  }

  void offer(const hal::CanFrame& f) {
    // Every decoder sees every frame (most reject it by identifier).
    const DecodeStatus sn = decodeAndCheck<protocol::NavStateCodec>(f);
    const DecodeStatus so = decodeAndCheck<protocol::EStopArmCodec>(f);
    const DecodeStatus se = decodeAndCheck<protocol::EscFeedbackCodec>(f);
    const DecodeStatus sc = decodeAndCheck<protocol::ThrusterCmdCodec>(f);
    const DecodeStatus ss = decodeAndCheck<protocol::ControllerStatusCodec>(f);
    const std::uint64_t dronecan_before = dronecan.frames;
    const protocol::RxResult got = rx.dispatch(f, now_ns);
    if (!f.extended && f.id == protocol::NavStateCodec::kId) {
      nav.routed(f, got, sn, now_ns);
    } else if (!f.extended && f.id == protocol::EStopArmCodec::kId) {
      op.routed(f, got, so, now_ns);
    } else if (!f.extended && f.id == protocol::EscFeedbackCodec::kId) {
      esc.routed(f, got, se, now_ns);
    } else if (!f.extended && f.id == protocol::ThrusterCmdCodec::kId) {
      cmd.routed(f, got, sc, now_ns);
    } else if (!f.extended && f.id == protocol::ControllerStatusCodec::kId) {
      status.routed(f, got, ss, now_ns);
    } else if (f.extended && (f.id & 0x80U) == 0U) {
      AUV_FUZZ_CHECK(dronecan.frames == dronecan_before + 1U, "dispatcher: frame route gets its frame once");
    } else {
      ++unknown;
      AUV_FUZZ_CHECK(got == protocol::RxResult::kUnknownId, "dispatcher: unrouted frame is kUnknownId");
    }
    AUV_FUZZ_CHECK(rx.unknownIds() == unknown, "dispatcher: unknown identifiers counted once each");
    const protocol::RxCounters total = rx.total();
    AUV_FUZZ_CHECK(
        counterSum(total) == nav.offered + op.offered + esc.offered + cmd.offered + status.offered + unknown,
        "dispatcher: total() is the sum of the channels and its own count");
  }

  void read() {
    nav.read(now_ns);
    op.read(now_ns);
    esc.read(now_ns);
    cmd.read(now_ns);
    status.read(now_ns);
  }
};

constexpr std::array<std::uint32_t, 5> kIds{protocol::NavStateCodec::kId, protocol::EStopArmCodec::kId,
                                            protocol::EscFeedbackCodec::kId, protocol::ThrusterCmdCodec::kId,
                                            protocol::ControllerStatusCodec::kId};
constexpr std::array<std::uint8_t, 5> kLengths{
    protocol::NavStateCodec::kLength, protocol::EStopArmCodec::kLength, protocol::EscFeedbackCodec::kLength,
    protocol::ThrusterCmdCodec::kLength, protocol::ControllerStatusCodec::kLength};

/// A frame from the input. Flags: bit 0 extended, bit 1 FD, bit 2 a known identifier, bit 3 its DBC length,
/// bit 4 seal the CRC, bit 5 the channel's next alive counter (bit 6 a DroneCAN message ID).
hal::CanFrame rawFrame(ByteReader& in, Rig& rig) {
  const std::uint8_t flags = in.u8();
  const std::uint32_t id_bits = in.u32();
  hal::CanFrame f{};
  f.extended = (flags & 0x01U) != 0U;
  f.fd = (flags & 0x02U) != 0U;
  const std::size_t which = id_bits % kIds.size();
  if ((flags & 0x04U) != 0U) {
    f.id = kIds[which];
    f.extended = false;
  } else {
    f.id = f.extended ? (id_bits & hal::kExtendedIdMask) : (id_bits & hal::kStandardIdMask);
  }
  if ((flags & 0x40U) != 0U) {  // a DroneCAN message frame (esc.Status or RawCommand)
    f.extended = true;
    const std::uint16_t type =
        (id_bits & 1U) != 0U ? protocol::dronecan::kEscStatusTypeId : protocol::dronecan::kRawCommandTypeId;
    f.id = (((id_bits >> 1U) & 0x1FU) << protocol::dronecan::kPriorityShift) |
           (static_cast<std::uint32_t>(type) << protocol::dronecan::kTypeIdShift) |
           (((id_bits >> 8U) % 127U) + 1U);
  }
  const std::uint8_t len_byte = in.u8();
  f.len = (flags & 0x08U) != 0U && (flags & 0x04U) != 0U ? kLengths[which] : len_byte;
  const std::size_t n = f.len < hal::kCanFdMaxData ? f.len : hal::kCanFdMaxData;
  in.bytes(f.data.data(), n);
  if ((flags & 0x20U) != 0U && !f.extended) {
    const ModelRx* m = f.id == kIds[0]   ? &rig.nav.model
                       : f.id == kIds[1] ? &rig.op.model
                       : f.id == kIds[2] ? &rig.esc.model
                       : f.id == kIds[3] ? &rig.cmd.model
                                         : &rig.status.model;
    f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | ((m->last_counter + 1U) & 0x0FU));
  }
  if ((flags & 0x10U) != 0U && f.len >= 1U && f.len <= hal::kCanFdMaxData) {
    seal(f);
  }
  return f;
}

/// Encode an arbitrary message of one codec and check the encoder's promises; returns the frame (or the
/// untouched frame on kNonFinite).
template <class Codec>
hal::CanFrame encodeFrom(ByteReader& in, typename Codec::Message m, bool mark) {
  hal::CanFrame f{};
  f.id = 0x7FFU;  // a frame the encoder must leave alone on kNonFinite
  f.len = 5U;
  const hal::CanFrame before = f;
  const auto counter = static_cast<std::uint8_t>(in.u8());
  const EncodeStatus es = encodeAny<Codec>(m, counter, f, mark);
  if (es == EncodeStatus::kNonFinite) {
    AUV_FUZZ_CHECK(f.id == before.id && f.len == before.len && f.data == before.data,
                   "encode kNonFinite: frame untouched");
    return f;
  }
  typename Codec::Message back{};
  const DecodeStatus ds = Codec::decode(f, back);
  if constexpr (std::is_same_v<Codec, protocol::NavStateCodec>) {
    if (mark && es == EncodeStatus::kSaturated) {
      AUV_FUZZ_CHECK(ds == DecodeStatus::kOutOfRange,
                     "NavState kMark: a saturated value is rejected as out of range");
      return f;
    }
  }
  AUV_FUZZ_CHECK(ds == DecodeStatus::kOk, "encode: the decoder accepts what the encoder wrote");
  AUV_FUZZ_CHECK(protocol::e2eCounter(f) == (counter & 0x0FU), "encode: alive counter written");
  if constexpr (std::is_same_v<Codec, protocol::NavStateCodec>) {
    AUV_FUZZ_CHECK(back.tick == m.tick, "NavState: tick exact");
    for (int i = 0; i < 12; ++i) {
      const protocol::FixedPoint& fp = Codec::format(i);
      const double lo = static_cast<double>(fp.raw_min) * fp.factor;
      const double hi = static_cast<double>(fp.raw_max) * fp.factor;
      const double sent = navValue(m, i);
      const double got = navValue(back, i);
      if (i == protocol::kWireRoll || i == protocol::kWireYaw) {
        AUV_FUZZ_CHECK(sameAngle(protocol::principalAngle(sent), got, 0.5 * fp.factor * (1.0 + 1e-6)),
                       "NavState: roll/yaw within half an LSB as angles");
      } else {
        const double want = sent > hi ? hi : (sent < lo ? lo : sent);
        AUV_FUZZ_CHECK(std::fabs(got - want) <= 0.5 * fp.factor * (1.0 + 1e-6),
                       "NavState: value within half an LSB (clamped when saturated)");
      }
    }
  } else if constexpr (std::is_same_v<Codec, protocol::ThrusterCmdCodec> ||
                       std::is_same_v<Codec, protocol::EscFeedbackCodec>) {
    const protocol::FixedPoint& fp = [] {
      if constexpr (std::is_same_v<Codec, protocol::ThrusterCmdCodec>) {
        return Codec::kCommand;
      } else {
        return Codec::kThrust;
      }
    }();
    const double lo = static_cast<double>(fp.raw_min) * fp.factor;
    const double hi = static_cast<double>(fp.raw_max) * fp.factor;
    for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
      double sent = 0.0;
      double got = 0.0;
      if constexpr (std::is_same_v<Codec, protocol::ThrusterCmdCodec>) {
        sent = m.command(i);
        got = back.command(i);
      } else {
        sent = m.thrust_N(i);
        got = back.thrust_N(i);
      }
      const double want = sent > hi ? hi : (sent < lo ? lo : sent);
      AUV_FUZZ_CHECK(std::fabs(got - want) <= 0.5 * fp.factor * (1.0 + 1e-6),
                     "ThrusterCmd/EscFeedback: value within half an LSB (clamped when saturated)");
    }
  } else {
    AUV_FUZZ_CHECK(sameMsg(back, m), "EStopArm/ControllerStatus: exact round trip");
  }
  return f;
}

/// A double from the input: raw bit pattern (NaN, ∞, huge) or a value scaled into ±2·bound.
double value(ByteReader& in, double bound) {
  const std::uint8_t how = in.u8();
  if ((how & 0x80U) != 0U) {
    return in.f64();
  }
  return (static_cast<double>(in.i32()) / 2147483647.0) * 2.0 * bound;
}

hal::CanFrame encodedFrame(ByteReader& in, std::uint8_t sel) {
  const bool mark = (sel & 0x80U) != 0U;
  switch ((sel >> 2U) % 5U) {
    case 0U: {
      protocol::NavStateMsg m{};
      for (int i = 0; i < 12; ++i) {
        const double v = value(in, navBound(i));
        if (i < 6) {
          m.eta(i) = v;
        } else {
          m.nu(i - 6) = v;
        }
      }
      m.tick = in.u32();
      return encodeFrom<protocol::NavStateCodec>(in, m, mark);
    }
    case 1U: {
      protocol::EStopArmMsg m{};
      m.command = static_cast<protocol::OperatorCommand>(in.u8() % 4U);  // 3: outside the enum
      return encodeFrom<protocol::EStopArmCodec>(in, m, mark);
    }
    case 2U: {
      protocol::EscFeedbackMsg m{};
      for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
        m.thrust_N(i) = value(in, 3276.7);
      }
      m.fault_mask = in.u8();
      return encodeFrom<protocol::EscFeedbackCodec>(in, m, mark);
    }
    case 3U: {
      protocol::ThrusterCmdMsg m{};
      for (int i = 0; i < protocol::kWireThrusterSlots; ++i) {
        m.command(i) = value(in, 1.0);
      }
      m.nav_tick = in.u32();
      m.readiness = static_cast<protocol::ThrusterReadiness>(in.u8() % 3U);  // 2: outside the enum
      return encodeFrom<protocol::ThrusterCmdCodec>(in, m, mark);
    }
    default: {
      protocol::ControllerStatusMsg m{};
      m.state = static_cast<protocol::ControllerState>(in.u8() % 5U);  // 4: outside the enum
      m.fault_flags = in.u32();
      m.overrun_count = in.u32();
      m.worst_step_us = in.u32();
      m.tick = in.u32();
      m.rx.bad_length = in.u16();
      m.rx.bad_crc = in.u16();
      m.rx.counter_jump = in.u16();
      m.rx.stale = in.u16();
      m.rx.out_of_range = in.u16();
      m.rx.unknown_id = in.u16();
      return encodeFrom<protocol::ControllerStatusCodec>(in, m, mark);
    }
  }
}

/// A DroneCAN transfer encoded from input values (esc.Status or RawCommand, classic or FD), offered frame by
/// frame; the receivers must complete it with the same content.
void dronecanTransfer(ByteReader& in, Rig& rig) {
  namespace dc = protocol::dronecan;
  const std::uint8_t sel = in.u8();
  const dc::Transport t = (sel & 1U) != 0U ? dc::Transport::kFd : dc::Transport::kClassic;
  const auto priority = static_cast<std::uint8_t>(in.u8() % 32U);
  const auto node = static_cast<std::uint8_t>(in.u8() % 127U + 1U);
  const std::uint8_t tid = in.u8();
  dc::TxFrames frames{};
  if ((sel & 2U) != 0U) {
    dc::EscStatusMsg m{};
    m.error_count = in.u32();
    m.voltage_V = static_cast<float>(in.u16());
    m.current_A = static_cast<float>(in.i32() % 4096);
    m.temperature_K = static_cast<float>(in.u16() % 1000U);
    m.rpm = in.i32() % 131072;
    m.power_rating_pct = static_cast<std::uint8_t>(in.u8() % 128U);
    m.esc_index = static_cast<std::uint8_t>(in.u8() % 32U);
    AUV_FUZZ_CHECK(dc::encodeEscStatus(m, priority, node, tid, t, frames), "esc.Status in range encodes");
  } else {
    dc::RawCommandMsg m{};
    m.count = static_cast<std::uint8_t>(in.u8() % dc::kMaxRawCommands + 1U);
    for (std::size_t i = 0; i < m.count; ++i) {
      m.cmd[i] = static_cast<std::int16_t>(static_cast<int>(in.u16() % 16384U) - 8192);
    }
    AUV_FUZZ_CHECK(dc::encodeRawCommand(m, priority, node, tid, t, frames), "RawCommand in range encodes");
  }
  for (std::size_t i = 0; i < frames.count; ++i) {
    rig.offer(frames.frame[i]);
  }
}

}  // namespace
}  // namespace auv::fuzz

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auv::fuzz;
  ByteReader in(data, size);
  Rig rig;
  // Bounded work per input: at most 256 actions (a long input is a long sequence, never a hang).
  for (int action = 0; action < 256 && !in.empty(); ++action) {
    const std::uint8_t sel = in.u8();
    switch (sel & 3U) {
      case 0U:
        rig.offer(rawFrame(in, rig));
        break;
      case 1U:
        rig.offer(encodedFrame(in, sel));
        break;
      case 2U:
        // Time passes: up to 65 ms in µs steps, so reads straddle the 20 ms stale timeout.
        rig.now_ns += std::uint64_t{in.u16()} * 1000U;
        rig.read();
        break;
      default:
        dronecanTransfer(in, rig);
        break;
    }
  }
  rig.read();
  return 0;
}
