// EscFeedbackCodec.cpp — EscFeedback packing; the layout is documented in the header and the DBC.
#include "protocol/EscFeedbackCodec.hpp"

#include <cmath>

#include "protocol/ByteOrder.hpp"
#include "protocol/FrameEnvelope.hpp"

namespace auv::protocol {
namespace {

std::size_t byteOf(int i) {
  return EscFeedbackCodec::kFirstThrustByte + 2U * static_cast<std::size_t>(i);
}

}  // namespace

EncodeStatus EscFeedbackCodec::encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out) {
  for (int i = 0; i < kWireThrusterSlots; ++i) {
    if (!std::isfinite(msg.thrust_N(i))) {
      return EncodeStatus::kNonFinite;
    }
  }
  startFrame(out, kId, kLength, kFd);
  out.data[kFaultMaskByte] = msg.fault_mask;
  bool saturated = false;
  for (int i = 0; i < kWireThrusterSlots; ++i) {
    const std::int64_t raw = quantize(msg.thrust_N(i), kThrust, saturated);
    putI16Le(out.data, byteOf(i), static_cast<std::int16_t>(raw));
  }
  e2eProtect(out, counter);
  return saturated ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

DecodeStatus EscFeedbackCodec::decode(const hal::CanFrame& frame, Message& out) {
  const DecodeStatus env = checkEnvelope(frame, kId, kLength);
  if (env != DecodeStatus::kOk) {
    return env;
  }
  Message m{};
  for (int i = 0; i < kWireThrusterSlots; ++i) {
    const std::int64_t raw = getI16Le(frame.data, byteOf(i));
    if (!rawInRange(raw, kThrust)) {
      return DecodeStatus::kOutOfRange;
    }
    m.thrust_N(i) = dequantize(raw, kThrust);
  }
  m.fault_mask = frame.data[kFaultMaskByte];
  out = m;
  return DecodeStatus::kOk;
}

}  // namespace auv::protocol
