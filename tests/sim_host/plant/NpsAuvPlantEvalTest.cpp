// NpsAuvPlantEvalTest.cpp — end-to-end test of the auv_plant_eval tool: pipe the golden CSV through the
// built binary and compare its output with Octave (mss) and with the library (corrected); bad options fail.
// The binary is found next to this test's build tree (<build>/sim_host/auv_plant_eval, the layout
// sim_host/CMakeLists.txt produces) or via the AUV_PLANT_EVAL environment variable.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim_host/plant/NpsAuv.hpp"

namespace auv::sim {
namespace {

namespace fs = std::filesystem;

std::string toolPath() {
  if (const char* env = std::getenv("AUV_PLANT_EVAL"); env != nullptr) {
    return env;
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  return (exe.parent_path().parent_path() / "sim_host" / "auv_plant_eval").string();
}

const std::string kGolden = std::string(AUV_TEST_DATA_DIR) + "/npsauv_golden.csv";

struct RunResult {
  int exit_code{-1};
  std::string out;
};

RunResult run(const std::string& args, const std::string& input_file) {
  // Built with append(): GCC 12 -O3 raises a false -Wrestrict on chained operator+ of std::string.
  std::string cmd;
  // In a cross build the tool is a target binary: run it through qemu-user (empty on the host).
  cmd.append(AUV_TEST_EMULATOR).append(" ");
  cmd.append(1, '\'').append(toolPath()).append("' ").append(args).append(" < '").append(input_file);
  cmd.append("' 2>/dev/null");
  RunResult result;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    return result;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.out.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') {  // the golden file has CRLF line ends
      line.pop_back();
    }
    if (line.empty()) {
      continue;
    }
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      cells.push_back(cell);
    }
    rows.push_back(cells);
  }
  return rows;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class NpsAuvPlantEvalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(toolPath())) << "build the auv_plant_eval target first: " << toolPath();
  }
};

TEST_F(NpsAuvPlantEvalTest, MssVariantReproducesGoldenFile) {
  const RunResult r = run("--vehicle npsauv --variant mss", kGolden);
  ASSERT_EQ(r.exit_code, 0);
  const auto golden = parseCsv(readFile(kGolden));
  const auto out = parseCsv(r.out);
  ASSERT_EQ(out.size(), golden.size());
  EXPECT_EQ(out[0], golden[0]);  // header passes through
  for (std::size_t row = 1; row < golden.size(); ++row) {
    ASSERT_EQ(out[row].size(), 43U);
    for (std::size_t c = 0; c < 26; ++c) {
      EXPECT_EQ(out[row][c], golden[row][c]);  // inputs unchanged, as text
    }
    for (std::size_t c = 26; c < 43; ++c) {
      const double ref = std::stod(golden[row][c]);
      const double got = std::stod(out[row][c]);
      EXPECT_LE(std::abs(got - ref), std::max(1e-12 * std::abs(ref), 1e-15))
          << golden[row][0] << " " << golden[0][c];
    }
  }
}

TEST_F(NpsAuvPlantEvalTest, CorrectedVariantWritesLibraryValuesExactlyAndAcceptsInputOnlyRows) {
  // Strip the xdot columns: the tool must accept 26-column rows and append xdot names to the header.
  const auto golden = parseCsv(readFile(kGolden));
  std::string name = "nps_eval_in_";
  name.append(std::to_string(::getpid())).append(".csv");
  const fs::path input = fs::temp_directory_path() / name;
  {
    std::ofstream f(input);
    for (const auto& row : golden) {
      for (std::size_t c = 0; c < 26; ++c) {
        f << (c == 0 ? "" : ",") << row[c];
      }
      f << '\n';
    }
  }
  const RunResult r = run("--variant corrected", input.string());
  fs::remove(input);
  ASSERT_EQ(r.exit_code, 0);
  const auto out = parseCsv(r.out);
  ASSERT_EQ(out.size(), golden.size());
  EXPECT_EQ(out[0], golden[0]);
  const NpsAuv model(NpsAuvConfig{NpsVariant::kCorrected, true});
  bool any_differs_from_mss = false;
  for (std::size_t row = 1; row < golden.size(); ++row) {
    ASSERT_EQ(out[row].size(), 43U);
    State17 x;
    Input5 ui;
    for (int i = 0; i < 17; ++i) {
      x[i] = std::stod(golden[row][static_cast<std::size_t>(1 + i)]);
    }
    for (int i = 0; i < 5; ++i) {
      ui[i] = std::stod(golden[row][static_cast<std::size_t>(18 + i)]);
    }
    const NpsCurrent c{std::stod(golden[row][23]), std::stod(golden[row][24]), std::stod(golden[row][25])};
    const State17 xdot = model.derivative(x, ui, c);
    for (int i = 0; i < 17; ++i) {
      const std::size_t col = static_cast<std::size_t>(26 + i);
      EXPECT_EQ(std::stod(out[row][col]), xdot[i]) << "round trip " << golden[row][0] << " xdot" << (i + 1);
      if (std::abs(xdot[i] - std::stod(golden[row][col])) > 1e-9 * std::abs(xdot[i])) {
        any_differs_from_mss = true;
      }
    }
  }
  EXPECT_TRUE(any_differs_from_mss);  // the flag really switched the model
}

TEST_F(NpsAuvPlantEvalTest, RejectsUnknownVehicleAndVariant) {
  EXPECT_NE(run("--vehicle bluerov2", kGolden).exit_code, 0);
  EXPECT_NE(run("--variant fossen", kGolden).exit_code, 0);
  EXPECT_TRUE(run("--vehicle bluerov2", kGolden).out.empty());
}

}  // namespace
}  // namespace auv::sim
