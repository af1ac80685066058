// CampaignTable.hpp — the merged campaign: every DIR/draw_K.csv (DrawRun.hpp) read back, checked to share one
// header, ordered by K and written as DIR/campaign.csv (the header once, one row per draw, the draw files'
// bytes otherwise unchanged). docs/campaign.md §4.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace auv::sim::campaign {

struct CampaignTable {
  std::vector<std::string> names;              //!< column names
  std::vector<std::vector<std::string>> rows;  //!< one per draw, ordered by the draw column

  /// Index of a column, nullopt when absent. O(columns).
  [[nodiscard]] std::optional<std::size_t> column(const std::string& name) const;
  /// The column as numbers (an empty or unreadable cell is NaN); empty when the column is absent. O(rows).
  [[nodiscard]] std::vector<double> numbers(const std::string& name) const;
};

/// The name of draw K's file inside the output folder: "draw_K.csv".
[[nodiscard]] std::string drawFileName(unsigned long long draw);

/// Reads every draw_*.csv of `dir`. False (and `error`: file and reason) when there is none, a file is
/// malformed, or two files disagree on the header. O(total bytes).
[[nodiscard]] bool readDraws(const std::string& dir, CampaignTable& table, std::string& error);

/// Writes the table as CSV to `path` (header, then rows). False when the file cannot be written.
[[nodiscard]] bool writeCsv(const std::string& path, const CampaignTable& table);

/// Splits one CSV line at commas (the rows have no quoted fields).
[[nodiscard]] std::vector<std::string> splitCsvLine(const std::string& line);

}  // namespace auv::sim::campaign
