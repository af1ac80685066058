// FuzzConfig.cpp — fuzz target fuzz_config (docs/fuzzing.md §2.2): every TOML loader fed arbitrary text —
// the firmware file (config::loadFirmware, with the files it names and includes), the controller, thruster
// and trajectory files, and the simulator's scenario (sim::loadScenario, sim_host/offline). The loaders
// read files, so each input is written to one file in a private folder under /tmp laid out like config/
// (controller/, vehicles/, trajectories/, firmware/, scenarios/ link to the shipped folders, and the input's
// own folder holds links to the shipped firmware files), so a real file used as a seed resolves its names and
// includes as it does in config/. Properties (firmware/config/Loaded.hpp, ConfigError.hpp, TomlReader.hpp):
//   - an input is accepted (a value, no error) or rejected (no value, at least one error) — never both or
//     neither, never a crash, a hang or an exception out of the loader;
//   - every error names a file and gives a reason, and its message() carries both (and the key when set);
//   - an accepted input is valid TOML; an accepted firmware file gives a node configuration the supervisor
//     accepts (SupervisorConfig::valid(): otherwise the node would sit in a permanent configuration fault,
//     a silent default) and a law the core accepts (auv_fw's second check), in both timing modes.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "FuzzSupport.hpp"
#include "app/ControlLaw.hpp"
#include "config/ControllerConfig.hpp"
#include "config/FirmwareConfig.hpp"
#include "config/ThrusterConfig.hpp"
#include "config/TomlFile.hpp"
#include "config/TrajectoryConfig.hpp"
#include "sim_host/offline/Scenario.hpp"

namespace auv::fuzz {
namespace {

namespace fs = std::filesystem;

/// The private folder and the input's path in it (made once per process).
struct Workspace {
  fs::path root;
  std::string input;  //!< <root>/input/fuzz_input.toml
};

void removeWorkspace();

const Workspace& workspace() {
  static const Workspace w = [] {
    Workspace out;
    std::string templ = (fs::temp_directory_path() / "auv_fuzz_config_XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) {
      std::perror("fuzz_config: mkdtemp");
      std::abort();
    }
    out.root = templ;
    const fs::path config(AUV_CONFIG_DIR);
    std::error_code ec;
    for (const char* dir : {"controller", "vehicles", "trajectories", "firmware", "scenarios", "can"}) {
      fs::create_directory_symlink(config / dir, out.root / dir, ec);
    }
    fs::create_directory(out.root / "input", ec);
    for (const auto& entry : fs::directory_iterator(config / "firmware")) {
      fs::create_symlink(entry.path(), out.root / "input" / entry.path().filename(), ec);
    }
    out.input = (out.root / "input" / "fuzz_input.toml").string();
    std::atexit(removeWorkspace);
    return out;
  }();
  return w;
}

void removeWorkspace() {
  std::error_code ec;
  fs::remove_all(workspace().root, ec);
}

/// The properties every load result must have.
template <class T>
bool checkLoaded(const config::Loaded<T>& l) {
  AUV_FUZZ_CHECK(l.value.has_value() == l.errors.empty(),
                 "accepted (value, no error) or rejected (errors, no value)");
  for (const config::ConfigError& e : l.errors) {
    AUV_FUZZ_CHECK(!e.file.empty(), "every error names a file");
    AUV_FUZZ_CHECK(!e.reason.empty(), "every error has a reason");
    const std::string m = e.message();
    AUV_FUZZ_CHECK(m.find(e.file) != std::string::npos && m.find(e.reason) != std::string::npos,
                   "the message carries the file and the reason");
    AUV_FUZZ_CHECK(e.key.empty() || m.find(e.key) != std::string::npos, "the message carries the key");
  }
  return l.ok();
}

void checkFirmware(const config::FirmwareConfig& fw) {
  for (const config::LoopTiming t : {config::LoopTiming::kFreeRunning, config::LoopTiming::kLockStep}) {
    const app::ControllerNodeConfig c = fw.nodeConfig(t);
    AUV_FUZZ_CHECK(c.supervisor.valid(), "an accepted firmware file gives a valid supervisor configuration");
    AUV_FUZZ_CHECK(c.period_ns > 0U && c.status_every >= 1U, "an accepted firmware file gives a loop period");
  }
  AUV_FUZZ_CHECK(fw.rate_hz >= config::kMinLoopRate_hz && fw.rate_hz <= config::kMaxLoopRate_hz,
                 "an accepted firmware file has a loop rate in range");
  static std::optional<app::CoreControlLaw> law;  // large: static storage
  law.emplace();
  AUV_FUZZ_CHECK(law->init(fw.core, fw.initial_eta),
                 "an accepted firmware file gives a law the core accepts");
}

}  // namespace
}  // namespace auv::fuzz

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  static_cast<void>(auv::fuzz::workspace());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auv::fuzz;
  if (size > 16384U) {
    return 0;  // config files are a few kB; longer inputs only slow the parser down
  }
  const std::string& path = workspace().input;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  bool any_accepted = false;

  const auto fw = auv::config::loadFirmware(path);
  if (checkLoaded(fw)) {
    checkFirmware(*fw.value);
    any_accepted = true;
  }
  any_accepted = checkLoaded(auv::config::loadController(path)) || any_accepted;
  any_accepted = checkLoaded(auv::config::loadThrusters(path)) || any_accepted;
  any_accepted = checkLoaded(auv::config::loadTrajectory(path)) || any_accepted;
  any_accepted = checkLoaded(auv::sim::loadScenario(path)) || any_accepted;

  if (any_accepted) {
    std::vector<auv::config::ConfigError> errors;
    AUV_FUZZ_CHECK(auv::config::parseTomlText(text, "input", errors).has_value() && errors.empty(),
                   "an accepted input is valid TOML");
  }
  return 0;
}
