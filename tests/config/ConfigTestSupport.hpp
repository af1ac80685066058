// ConfigTestSupport.hpp — helpers shared by the config tests: shipped-config paths, temporary files made by
// mutating a shipped config (so every bad-config case is one visible edit of a real file), and matching of
// ConfigErrors by file, key and reason.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/ConfigError.hpp"

namespace auv::config::test {

inline std::string configPath(const std::string& relative) {
  return std::string(AUV_CONFIG_DIR) + "/" + relative;
}
inline std::string dataPath(const std::string& relative) {
  return std::string(AUV_TEST_DATA_DIR) + "/config/" + relative;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A directory per test binary run (pid in the name), removed when the binary's tests end.
inline std::filesystem::path tempDir() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("auv_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Removes tempDir() after the last test of the binary.
class TempDirEnvironment : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(tempDir(), ignored);
  }
};
inline ::testing::Environment* const kTempDirEnvironment =
    ::testing::AddGlobalTestEnvironment(new TempDirEnvironment);  // gtest owns it

inline std::string writeTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path p = tempDir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  return p.string();
}

/// `text` with the first occurrence of `from` replaced; the test fails when `from` is not there (so a
/// mutation cannot silently stop applying when a shipped file changes).
inline std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "mutation anchor not found: " << from;
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

/// config/firmware/npsauv_paper.toml with its relative includes made absolute (so the copy loads from the
/// temporary directory) and `extra` appended, written to tempDir()/name: how a test adds one optional table.
inline std::string paperFirmwareWith(const std::string& name, const std::string& extra) {
  std::string text = readText(configPath("firmware/npsauv_paper.toml"));
  for (const char* sub : {"controller", "vehicles", "trajectories"}) {
    const std::string from = std::string("\"../") + sub + "/";
    const std::string to = "\"" + std::string(AUV_CONFIG_DIR) + "/" + sub + "/";
    for (std::size_t p = text.find(from); p != std::string::npos; p = text.find(from)) {
      text.replace(p, from.size(), to);
    }
  }
  return writeTemp(name, text + "\n" + extra);
}

inline std::string describe(const std::vector<ConfigError>& errors) {
  std::string s;
  for (const ConfigError& e : errors) {
    s += "  " + e.message() + "\n";
  }
  return s.empty() ? "  (no errors)\n" : s;
}

/// True when some error has exactly this file and key and a reason containing `reason_part`.
inline bool hasError(const std::vector<ConfigError>& errors, const std::string& file, const std::string& key,
                     const std::string& reason_part) {
  for (const ConfigError& e : errors) {
    if (e.file == file && e.key == key && e.reason.find(reason_part) != std::string::npos) {
      return true;
    }
  }
  return false;
}

}  // namespace auv::config::test
