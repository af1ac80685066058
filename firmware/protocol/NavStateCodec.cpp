// NavStateCodec.cpp — NavState packing; the layout is documented in the header and in config/can/auv.dbc.
#include "protocol/NavStateCodec.hpp"

#include <cmath>

#include "protocol/ByteOrder.hpp"
#include "protocol/FrameEnvelope.hpp"

namespace auv::protocol {
namespace {

constexpr int kValues = 2 * kWireDof;

double valueAt(const NavStateMsg& m, int i) {
  return (i < kWireDof) ? m.eta(i) : m.nu(i - kWireDof);
}

std::size_t byteOf(int i) {
  return NavStateCodec::kFirstValueByte + 4U * static_cast<std::size_t>(i);
}

}  // namespace

const FixedPoint& NavStateCodec::format(int index) {
  switch (index) {
    case kWireX:
    case kWireY:
    case kWireZ:
      return kPosition;
    case kWireRoll:
    case kWireYaw:
      return kAngle;
    case kWirePitch:
      return kPitch;
    case kWireDof + 0:
    case kWireDof + 1:
    case kWireDof + 2:
      return kLinearVelocity;
    default:
      return kAngularRate;
  }
}

EncodeStatus NavStateCodec::encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out,
                                   Overflow overflow) {
  for (int i = 0; i < kValues; ++i) {
    if (!std::isfinite(valueAt(msg, i))) {
      return EncodeStatus::kNonFinite;
    }
  }
  startFrame(out, kId, kLength, kFd);
  putU32Le(out.data, kTickByte, msg.tick);
  bool saturated = false;
  for (int i = 0; i < kValues; ++i) {
    double v = valueAt(msg, i);
    if (i == kWireRoll || i == kWireYaw) {
      v = principalAngle(v);  // periodic: the wire carries the principal value
    }
    bool clamped = false;
    std::int64_t raw = quantize(v, format(i), clamped);
    if (clamped && overflow == Overflow::kMark) {
      raw = raw == format(i).raw_max ? format(i).raw_max + kMarkBeyond : format(i).raw_min - kMarkBeyond;
    }
    saturated = saturated || clamped;
    putI32Le(out.data, byteOf(i), static_cast<std::int32_t>(raw));
  }
  e2eProtect(out, counter);
  return saturated ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

DecodeStatus NavStateCodec::decode(const hal::CanFrame& frame, Message& out) {
  const DecodeStatus env = checkEnvelope(frame, kId, kLength);
  if (env != DecodeStatus::kOk) {
    return env;
  }
  Message m{};
  for (int i = 0; i < kValues; ++i) {
    const std::int64_t raw = getI32Le(frame.data, byteOf(i));
    if (!rawInRange(raw, format(i))) {
      return DecodeStatus::kOutOfRange;
    }
    const double v = dequantize(raw, format(i));
    if (i < kWireDof) {
      m.eta(i) = v;
    } else {
      m.nu(i - kWireDof) = v;
    }
  }
  m.tick = getU32Le(frame.data, kTickByte);
  out = m;
  return DecodeStatus::kOk;
}

}  // namespace auv::protocol
