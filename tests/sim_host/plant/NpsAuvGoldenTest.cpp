// NpsAuvGoldenTest.cpp — the kMss variant against every row of the Octave golden file (MSS npsauv.m
// @736a3d1 run in GNU Octave 7.3.0; tests/data/npsauv_golden.csv, provenance in tests/data/README.md):
// all 17 derivatives within 1e-12 relative, or 1e-15 absolute for values near zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim_host/plant/NpsAuv.hpp"

namespace auv::sim {
namespace {

constexpr double kRelTol = 1e-12;  // [-]
constexpr double kAbsTol = 1e-15;  // [same unit as the derivative]

struct GoldenRow {
  std::string name;
  State17 x;
  Input5 ui;
  NpsCurrent current;
  State17 xdot;
};

std::vector<GoldenRow> readGolden() {
  const std::string path = std::string(AUV_TEST_DATA_DIR) + "/npsauv_golden.csv";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::vector<GoldenRow> rows;
  std::string line;
  std::getline(in, line);  // header
  EXPECT_EQ(line.rfind("case,x1,", 0), 0U) << "unexpected header: " << line;
  while (std::getline(in, line)) {
    if (line.empty()) {
      continue;
    }
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) {
      cells.push_back(cell);
    }
    EXPECT_EQ(cells.size(), 43U) << line;
    if (cells.size() != 43U) {
      continue;
    }
    GoldenRow row;
    row.name = cells[0];
    for (int i = 0; i < 17; ++i) {
      row.x[i] = std::stod(cells[static_cast<std::size_t>(1 + i)]);
      row.xdot[i] = std::stod(cells[static_cast<std::size_t>(26 + i)]);
    }
    for (int i = 0; i < 5; ++i) {
      row.ui[i] = std::stod(cells[static_cast<std::size_t>(18 + i)]);
    }
    row.current = NpsCurrent{std::stod(cells[23]), std::stod(cells[24]), std::stod(cells[25])};
    rows.push_back(row);
  }
  return rows;
}

TEST(NpsAuvGoldenTest, EveryRowMatchesOctaveToRoundOff) {
  const std::vector<GoldenRow> rows = readGolden();
  ASSERT_GE(rows.size(), 9U);  // cases A B C D E G K L N
  const NpsAuv model(NpsAuvConfig{NpsVariant::kMss, true});
  double worst_rel = 0.0;  // over entries with |ref| above the absolute floor
  double worst_abs = 0.0;
  std::string worst_where;
  for (const GoldenRow& row : rows) {
    const State17 xdot = model.derivative(row.x, row.ui, row.current);
    for (int i = 0; i < 17; ++i) {
      const double ref = row.xdot[i];
      const double err = std::abs(xdot[i] - ref);
      ASSERT_TRUE(std::isfinite(xdot[i])) << row.name << " xdot" << (i + 1);
      EXPECT_LE(err, std::max(kRelTol * std::abs(ref), kAbsTol))
          << "case " << row.name << " xdot" << (i + 1) << ": got " << xdot[i] << " expected " << ref;
      worst_abs = std::max(worst_abs, err);
      if (std::abs(ref) > kAbsTol / kRelTol * 1e-6) {  // |ref| > 1e-9: a meaningful relative error
        const double rel = err / std::abs(ref);
        if (rel > worst_rel) {
          worst_rel = rel;
          worst_where = row.name + " xdot" + std::to_string(i + 1);
        }
      }
    }
  }
  std::printf("golden: %zu rows, worst relative error %.3g (%s), worst absolute error %.3g\n", rows.size(),
              worst_rel, worst_where.c_str(), worst_abs);
  RecordProperty("worst_relative_error", std::to_string(worst_rel));
}

}  // namespace
}  // namespace auv::sim
