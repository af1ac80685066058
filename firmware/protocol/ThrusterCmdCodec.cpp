// ThrusterCmdCodec.cpp — ThrusterCmd packing; the layout is documented in the header and the DBC.
#include "protocol/ThrusterCmdCodec.hpp"

#include <cmath>

#include "protocol/ByteOrder.hpp"
#include "protocol/FrameEnvelope.hpp"

namespace auv::protocol {
namespace {

std::size_t byteOf(int i) {
  return ThrusterCmdCodec::kFirstCommandByte + 2U * static_cast<std::size_t>(i);
}

}  // namespace

EncodeStatus ThrusterCmdCodec::encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out) {
  const auto ready = static_cast<std::uint8_t>(msg.readiness);
  if (ready > kThrusterReadinessMax) {
    return EncodeStatus::kNonFinite;
  }
  for (int i = 0; i < kWireThrusterSlots; ++i) {
    if (!std::isfinite(msg.command(i))) {
      return EncodeStatus::kNonFinite;
    }
  }
  startFrame(out, kId, kLength, kFd);
  out.data[kReadinessByte] = ready;
  putU32Le(out.data, kNavTickByte, msg.nav_tick);
  bool saturated = false;
  for (int i = 0; i < kWireThrusterSlots; ++i) {
    const std::int64_t raw = quantize(msg.command(i), kCommand, saturated);
    putI16Le(out.data, byteOf(i), static_cast<std::int16_t>(raw));
  }
  e2eProtect(out, counter);
  return saturated ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

DecodeStatus ThrusterCmdCodec::decode(const hal::CanFrame& frame, Message& out) {
  const DecodeStatus env = checkEnvelope(frame, kId, kLength);
  if (env != DecodeStatus::kOk) {
    return env;
  }
  const std::uint8_t ready = frame.data[kReadinessByte];
  if (ready > kThrusterReadinessMax) {
    return DecodeStatus::kOutOfRange;
  }
  Message m{};
  for (int i = 0; i < kWireThrusterSlots; ++i) {
    const std::int64_t raw = getI16Le(frame.data, byteOf(i));
    if (!rawInRange(raw, kCommand)) {
      return DecodeStatus::kOutOfRange;
    }
    m.command(i) = dequantize(raw, kCommand);
  }
  m.readiness = static_cast<ThrusterReadiness>(ready);
  m.nav_tick = getU32Le(frame.data, kNavTickByte);
  out = m;
  return DecodeStatus::kOk;
}

}  // namespace auv::protocol
