// CsvTestSupport.hpp — small helpers for the closed-loop tests: load a scenario or fail the test, read a
// whole file, a temp path, split a CSV into a header and numeric rows, find a column. Test-only (heap and
// iostreams are fine here).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim_host/offline/Scenario.hpp"

namespace auv::sim::testing {

/// The scenario, or a default one after reporting every load error as a test failure.
inline Scenario loadOrDie(const std::string& path) {
  config::Loaded<Scenario> l = loadScenario(path);
  for (const config::ConfigError& e : l.errors) {
    ADD_FAILURE() << e.message();
  }
  return l.ok() ? *l.value : Scenario{};
}

inline std::string slurp(const std::string& path) {
  std::string out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return out;
  }
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) {
    out.append(buf, n);
  }
  static_cast<void>(std::fclose(f));
  return out;
}

inline std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("auv_sim_test_" + name)).string();
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Column index of `name`, or -1.
  [[nodiscard]] int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) {
        return static_cast<int>(i);
      }
    }
    return -1;
  }
  [[nodiscard]] double at(std::size_t row, const std::string& name) const {
    const int c = col(name);
    return c < 0 ? std::nan("") : rows[row][static_cast<std::size_t>(c)];
  }
};

inline Csv parseCsv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      cells.push_back(cell);
    }
    if (first) {
      csv.header = cells;
      first = false;
      continue;
    }
    std::vector<double> row;
    for (const std::string& c : cells) {
      row.push_back(std::strtod(c.c_str(), nullptr));
    }
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace auv::sim::testing
