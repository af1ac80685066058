// EStopArmCodec.cpp — EStopArm layout: byte 0 CRC, byte 1 counter, byte 2 command (0 disarm, 1 arm, 2
// e-stop).
#include "protocol/EStopArmCodec.hpp"

#include "protocol/FrameEnvelope.hpp"

namespace auv::protocol {

EncodeStatus EStopArmCodec::encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out) {
  const auto cmd = static_cast<std::uint8_t>(msg.command);
  if (cmd > kOperatorCommandMax) {
    // A value outside the enum cannot be represented; refuse like a non-finite value.
    return EncodeStatus::kNonFinite;
  }
  startFrame(out, kId, kLength, kFd);
  out.data[kCommandByte] = cmd;
  e2eProtect(out, counter);
  return EncodeStatus::kOk;
}

DecodeStatus EStopArmCodec::decode(const hal::CanFrame& frame, Message& out) {
  const DecodeStatus env = checkEnvelope(frame, kId, kLength);
  if (env != DecodeStatus::kOk) {
    return env;
  }
  const std::uint8_t cmd = frame.data[kCommandByte];
  if (cmd > kOperatorCommandMax) {
    return DecodeStatus::kOutOfRange;
  }
  out.command = static_cast<OperatorCommand>(cmd);
  return DecodeStatus::kOk;
}

}  // namespace auv::protocol
