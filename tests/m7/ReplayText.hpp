// ReplayText.hpp — host half of the M7 comparison (docs/m7-image.md): turns the firmware configuration
// into firmware/targets/m7/replay/ReplayParams.hpp and a replay run into tests/data/m7/replay_expected.inc,
// both C++ source the bare-metal image compiles in (it has no file system). Doubles are written as
// hexadecimal floating literals (%a), so the text carries every bit. Used by M7ReplayTest (the committed
// files must equal what the host produces now) and by auv_m7_replay_gen (regenerates them).
#pragma once

#include <string>

#include "config/FirmwareConfig.hpp"
#include "firmware/targets/m7/replay/Replay.hpp"

namespace auv::m7 {

/// The firmware file every M7 replay uses (relative to the source tree).
inline constexpr const char* kReplayFirmwareFile = "config/firmware/npsauv_paper.toml";

/// ReplayParams.hpp for `fw` (its core parameters, initial η and lock-step node configuration).
[[nodiscard]] std::string paramsHeader(const config::FirmwareConfig& fw);

/// replay_expected.inc: one brace-initialised ReplayRow per line.
[[nodiscard]] std::string tableText(const ReplayTable& table);

/// Whole file as a string ("" if unreadable).
[[nodiscard]] std::string readFile(const std::string& path);

}  // namespace auv::m7
