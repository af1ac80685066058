// CampaignTable.cpp — see CampaignTable.hpp.
#include "sim_host/campaign/CampaignTable.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace auv::sim::campaign {

namespace fs = std::filesystem;

std::optional<std::size_t> CampaignTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    return std::nullopt;
  }
  return static_cast<std::size_t>(it - names.begin());
}

std::vector<double> CampaignTable::numbers(const std::string& name) const {
  std::vector<double> out;
  const std::optional<std::size_t> c = column(name);
  if (!c) {
    return out;
  }
  out.reserve(rows.size());
  for (const std::vector<std::string>& row : rows) {
    const std::string& cell = row[*c];
    double v = std::numeric_limits<double>::quiet_NaN();
    const char* end = cell.data() + cell.size();
    const std::from_chars_result r = std::from_chars(cell.data(), end, v);
    if (cell.empty() || r.ec != std::errc{} || r.ptr != end) {
      v = std::numeric_limits<double>::quiet_NaN();
    }
    out.push_back(v);
  }
  return out;
}

std::string drawFileName(unsigned long long draw) {
  return "draw_" + std::to_string(draw) + ".csv";
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') {
    out.emplace_back();  // getline drops a trailing empty field
  }
  return out;
}

bool readDraws(const std::string& dir, CampaignTable& table, std::string& error) {
  table = CampaignTable{};
  std::vector<std::pair<unsigned long long, fs::path>> files;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    constexpr std::string_view kPrefix = "draw_";
    constexpr std::string_view kSuffix = ".csv";
    if (name.size() <= kPrefix.size() + kSuffix.size() || name.rfind(kPrefix, 0) != 0 ||
        name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0) {
      continue;
    }
    const std::string digits = name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
    unsigned long long k = 0;
    const std::from_chars_result r = std::from_chars(digits.data(), digits.data() + digits.size(), k);
    if (r.ec == std::errc{} && r.ptr == digits.data() + digits.size()) {
      files.emplace_back(k, e.path());
    }
  }
  if (ec) {
    error = dir + ": " + ec.message();
    return false;
  }
  if (files.empty()) {
    error = dir + ": no draw_*.csv (run `auv_campaign run` or `local` first)";
    return false;
  }
  std::sort(files.begin(), files.end());
  for (const auto& [k, path] : files) {
    std::ifstream in(path);
    std::string header;
    std::string data;
    std::string extra;
    if (!std::getline(in, header) || !std::getline(in, data) || (std::getline(in, extra) && !extra.empty())) {
      error = path.string() + ": expected a header line and one data line";
      return false;
    }
    const std::vector<std::string> names = splitCsvLine(header);
    std::vector<std::string> values = splitCsvLine(data);
    if (values.size() != names.size()) {
      error = path.string() + ": " + std::to_string(values.size()) + " values for " +
              std::to_string(names.size()) + " columns";
      return false;
    }
    if (table.names.empty()) {
      table.names = names;
    } else if (names != table.names) {
      error = path.string() + ": its columns differ from " + files.front().second.string() +
              "'s (draws of different scenarios or program versions in one folder)";
      return false;
    }
    table.rows.push_back(std::move(values));
  }
  return true;
}

bool writeCsv(const std::string& path, const CampaignTable& table) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const auto line = [&out](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      out << (i == 0 ? "" : ",") << cells[i];
    }
    out << '\n';
  };
  line(table.names);
  for (const std::vector<std::string>& row : table.rows) {
    line(row);
  }
  out.close();
  return static_cast<bool>(out);
}

}  // namespace auv::sim::campaign
