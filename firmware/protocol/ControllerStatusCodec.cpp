// ControllerStatusCodec.cpp — ControllerStatus packing; the layout is documented in the header and the DBC.
#include "protocol/ControllerStatusCodec.hpp"

#include "protocol/ByteOrder.hpp"
#include "protocol/FrameEnvelope.hpp"

namespace auv::protocol {

EncodeStatus ControllerStatusCodec::encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out) {
  const auto state = static_cast<std::uint8_t>(msg.state);
  if (state > kControllerStateMax) {
    return EncodeStatus::kNonFinite;
  }
  startFrame(out, kId, kLength, kFd);
  out.data[kStateByte] = state;
  putU32Le(out.data, kFaultFlagsByte, msg.fault_flags);
  putU32Le(out.data, kOverrunByte, msg.overrun_count);
  putU32Le(out.data, kWorstStepByte, msg.worst_step_us);
  putU32Le(out.data, kTickByte, msg.tick);
  putU16Le(out.data, kRxSummaryByte + 0U, msg.rx.bad_length);
  putU16Le(out.data, kRxSummaryByte + 2U, msg.rx.bad_crc);
  putU16Le(out.data, kRxSummaryByte + 4U, msg.rx.counter_jump);
  putU16Le(out.data, kRxSummaryByte + 6U, msg.rx.stale);
  putU16Le(out.data, kRxSummaryByte + 8U, msg.rx.out_of_range);
  putU16Le(out.data, kRxSummaryByte + 10U, msg.rx.unknown_id);
  e2eProtect(out, counter);
  return EncodeStatus::kOk;
}

DecodeStatus ControllerStatusCodec::decode(const hal::CanFrame& frame, Message& out) {
  const DecodeStatus env = checkEnvelope(frame, kId, kLength);
  if (env != DecodeStatus::kOk) {
    return env;
  }
  const std::uint8_t state = frame.data[kStateByte];
  if (state > kControllerStateMax) {
    return DecodeStatus::kOutOfRange;
  }
  Message m{};
  m.state = static_cast<ControllerState>(state);
  m.fault_flags = getU32Le(frame.data, kFaultFlagsByte);
  m.overrun_count = getU32Le(frame.data, kOverrunByte);
  m.worst_step_us = getU32Le(frame.data, kWorstStepByte);
  m.tick = getU32Le(frame.data, kTickByte);
  m.rx.bad_length = getU16Le(frame.data, kRxSummaryByte + 0U);
  m.rx.bad_crc = getU16Le(frame.data, kRxSummaryByte + 2U);
  m.rx.counter_jump = getU16Le(frame.data, kRxSummaryByte + 4U);
  m.rx.stale = getU16Le(frame.data, kRxSummaryByte + 6U);
  m.rx.out_of_range = getU16Le(frame.data, kRxSummaryByte + 8U);
  m.rx.unknown_id = getU16Le(frame.data, kRxSummaryByte + 10U);
  out = m;
  return DecodeStatus::kOk;
}

}  // namespace auv::protocol
