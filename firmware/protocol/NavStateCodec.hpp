// NavStateCodec.hpp — pack/unpack of frame NavState (config/can/auv.dbc, BO_ 272): nav source or
// simulator → controller at 1 kHz. CAN FD, 64 bytes (54 used; FD has no 56-byte length).
// Layout: 0 CRC | 1 counter | 2–3 reserved | 4–7 Tick u32 | 8–55 twelve int32 LE: x y z φ θ ψ u v w p q r
// | 56–63 reserved. Resolution and range of each int32 below (and in the DBC, which is authoritative).
#pragma once

#include <cstdint>

#include "hal/CanFrame.hpp"
#include "protocol/CodecStatus.hpp"
#include "protocol/NavStateMsg.hpp"
#include "protocol/Quantize.hpp"

namespace auv::protocol {

struct NavStateCodec {
  using Message = NavStateMsg;
  static constexpr std::uint32_t kId = 0x110U;
  static constexpr std::uint8_t kLength = 64U;
  static constexpr bool kFd = true;
  static constexpr std::uint32_t kPeriodUs = 1'000U;  //!< 1 kHz, the base tick
  static constexpr std::size_t kTickByte = 4U;
  static constexpr std::size_t kFirstValueByte = 8U;  //!< η then ν, 4 bytes each

  /// Position x, y, z: 0.1 mm, ±100 km (raw ±1e9 of int32's ±2.147e9).
  static constexpr FixedPoint kPosition{1e-4, 1e4, -1'000'000'000, 1'000'000'000};
  /// Roll and yaw: 1e-7 rad, wrapped to (−π, π] by the encoder; raw ±31415927 = ±π rounded up.
  static constexpr FixedPoint kAngle{1e-7, 1e7, -31'415'927, 31'415'927};
  /// Pitch: 1e-7 rad, ±π/2 (ZYX Euler range; the encoder clamps); raw ±15707964.
  static constexpr FixedPoint kPitch{1e-7, 1e7, -15'707'964, 15'707'964};
  /// Linear velocity u, v, w: 1 µm/s, ±50 m/s (plausibility envelope for an AUV).
  static constexpr FixedPoint kLinearVelocity{1e-6, 1e6, -50'000'000, 50'000'000};
  /// Angular rate p, q, r: 1 µrad/s, ±20 rad/s.
  static constexpr FixedPoint kAngularRate{1e-6, 1e6, -20'000'000, 20'000'000};

  /// Fixed-point format of value i of the 12 (0–5 η, 6–11 ν). O(1).
  [[nodiscard]] static const FixedPoint& format(int index);

  /// What encode() writes for a value beyond its DBC range.
  enum class Overflow : std::uint8_t {
    kClamp,  //!< the nearest end of the range (a plausible, wrong value)
    /// The out-of-range marker: one LSB beyond the end of the range (raw_max + 1 or raw_min − 1), which
    /// decode() rejects as kOutOfRange, so every receiver rejects and counts the frame (nav_out_of_range)
    /// instead of using it. The fixed-point wire's NaN.
    kMark,
  };
  static constexpr std::int64_t kMarkBeyond = 1;  //!< LSBs beyond the range of the kMark marker

  /// Pure. kNonFinite (frame untouched) if any value is NaN/Inf; kSaturated if a value was beyond its range,
  /// which is then written as `overflow` says: clamped, or as the out-of-range marker (the frame is written
  /// and receivers will reject it). O(len).
  [[nodiscard]] static EncodeStatus encode(const Message& msg, std::uint8_t counter, hal::CanFrame& out,
                                           Overflow overflow = Overflow::kClamp);
  /// Pure. `out` is written only on kOk. O(len).
  [[nodiscard]] static DecodeStatus decode(const hal::CanFrame& frame, Message& out);
};

}  // namespace auv::protocol
