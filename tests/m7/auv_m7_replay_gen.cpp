// auv_m7_replay_gen — regenerates the two files the bare-metal M7 image compiles in (docs/m7-image.md):
//   firmware/targets/m7/replay/ReplayParams.hpp   from config/firmware/npsauv_paper.toml (TOML loader)
//   tests/data/m7/replay_expected.inc             the host's replay rows with those parameters
// Usage: auv_m7_replay_gen <source dir>. Exit 0 on success, 1 on a configuration or write error.
// The replay runs with the parameters as loaded now (not the compiled-in header), so one run regenerates
// both.
#include <cstdio>
#include <fstream>
#include <string>

#include "config/FirmwareConfig.hpp"
#include "firmware/targets/m7/replay/Replay.hpp"
#include "tests/m7/ReplayText.hpp"

namespace {

bool writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <source dir>\n", argv[0]);
    return 1;
  }
  const std::string root = argv[1];
  const auto loaded = auv::config::loadFirmware(root + "/" + auv::m7::kReplayFirmwareFile);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s", auv::config::formatErrors(loaded.errors).c_str());
    return 1;
  }
  const auv::config::FirmwareConfig& fw = *loaded.value;
  auv::m7::ReplayCoreLaw law(nullptr);
  if (!law.init(fw.core, fw.initial_eta)) {
    std::fprintf(stderr, "the core rejects %s\n", auv::m7::kReplayFirmwareFile);
    return 1;
  }
  static auv::m7::ReplayTable table{};
  const auv::m7::ReplayResult res =
      auv::m7::runReplay(law, fw.core.thrusters, fw.nodeConfig(auv::config::LoopTiming::kLockStep), table);
  if (!res.ok) {
    std::fprintf(stderr, "replay failed (armed steps %u)\n", res.armed_steps);
    return 1;
  }
  const std::string params = root + "/firmware/targets/m7/replay/ReplayParams.hpp";
  const std::string expected = root + "/tests/data/m7/replay_expected.inc";
  if (!writeFile(params, auv::m7::paramsHeader(fw)) || !writeFile(expected, auv::m7::tableText(table))) {
    std::fprintf(stderr, "cannot write %s or %s\n", params.c_str(), expected.c_str());
    return 1;
  }
  std::printf("wrote %s and %s (%d rows, %u armed steps)\n", params.c_str(), expected.c_str(),
              auv::m7::kReplayRows, res.armed_steps);
  return 0;
}
