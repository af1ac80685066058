// ParamTable.cpp — value text and Markdown tables for the schema printed from the parameter tables.
#include "config/ParamTable.hpp"

#include <charconv>
#include <cmath>

namespace auv::config {

std::string tomlNumber(double v) {
  if (std::isnan(v)) {
    return "nan";
  }
  if (std::isinf(v)) {
    return v > 0.0 ? "inf" : "-inf";
  }
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) {
    s += ".0";  // TOML spelling of a float
  }
  return s;
}

std::string tomlNumbers(const double* v, int count) {
  std::string s = "[";
  for (int i = 0; i < count; ++i) {
    s += (i == 0 ? "" : ", ") + tomlNumber(v[i]);
  }
  return s + "]";
}

std::string tomlString(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

namespace {

/// Markdown table cell: pipes escaped, line breaks as spaces.
std::string cell(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

/// Code span for keys and values (empty stays empty).
std::string code(const std::string& s) {
  return s.empty() ? s : "`" + s + "`";
}

}  // namespace

void printSchemaTable(std::ostream& out, std::span<const SchemaRow> rows) {
  out << "| key | type | unit | range | default | meaning |\n";
  out << "|---|---|---|---|---|---|\n";
  for (const SchemaRow& r : rows) {
    const std::string def = r.default_value == "required" ? r.default_value : code(r.default_value);
    out << "| " << code(r.key) << " | " << cell(r.type) << " | " << cell(r.unit) << " | " << cell(r.range)
        << " | " << cell(def) << " | " << cell(r.meaning) << " |\n";
  }
  out << "\n";
}

}  // namespace auv::config
