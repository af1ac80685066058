// auv_plant_eval.cpp — evaluates the plant's state derivative for rows of the golden-CSV layout, so
// the C++ model can be compared with MSS/Octave (or any other tool) outside the unit tests.
//
// stdin : header line, then rows `case, x1..x17, ui1..ui5, Vc, betaVc, wc[, xdot1..xdot17]`
// stdout: the header (xdot1..xdot17 names appended if missing) and each row with its first 26 fields
//         unchanged and xdot1..xdot17 replaced by the model's derivative, shortest round-trip decimals.
// Exit code 1 with a message on stderr for a malformed row or a bad option.
#include <CLI/CLI.hpp>

#include <array>
#include <charconv>
#include <cstddef>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "sim_host/plant/NpsAuv.hpp"

namespace {

constexpr std::size_t kInputFields = 26;  // case + 17 states + 5 inputs + 3 current
constexpr std::size_t kOutputFields = kInputFields + 17;

std::vector<std::string_view> splitCsv(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      break;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  return fields;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

bool parseDouble(std::string_view text, double& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
  }
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, out);
  return result.ec == std::errc() && result.ptr == end && !text.empty();
}

std::string shortest(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

int run(int argc, char** argv) {
  CLI::App app{"Evaluate the plant state derivative for golden-CSV rows read from stdin"};
  std::string vehicle = "npsauv";
  std::string variant = "mss";
  app.add_option("--vehicle", vehicle, "plant model (only: npsauv)")->capture_default_str();
  app.add_option("--variant", variant, "npsauv variant: mss | corrected")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (vehicle != "npsauv") {
    std::cerr << "auv_plant_eval: unsupported --vehicle '" << vehicle << "' (only 'npsauv' is available)\n";
    return 1;
  }
  auv::sim::NpsAuvConfig config;
  if (variant == "mss") {
    config.variant = auv::sim::NpsVariant::kMss;
  } else if (variant == "corrected") {
    config.variant = auv::sim::NpsVariant::kCorrected;
  } else {
    std::cerr << "auv_plant_eval: unknown --variant '" << variant << "' (use 'mss' or 'corrected')\n";
    return 1;
  }
  const auv::sim::NpsAuv model(config);

  std::string line;
  if (!std::getline(std::cin, line)) {
    std::cerr << "auv_plant_eval: empty input (expected a header line)\n";
    return 1;
  }
  {
    const std::string_view header = trim(line);
    const std::vector<std::string_view> names = splitCsv(header);
    if (names.size() == kInputFields) {
      std::cout << header;
      for (int i = 1; i <= 17; ++i) {
        std::cout << ",xdot" << i;
      }
      std::cout << '\n';
    } else if (names.size() == kOutputFields) {
      std::cout << header << '\n';
    } else {
      std::cerr << "auv_plant_eval: header has " << names.size() << " columns, expected " << kInputFields
                << " or " << kOutputFields << '\n';
      return 1;
    }
  }

  std::size_t line_number = 1;
  while (std::getline(std::cin, line)) {
    ++line_number;
    const std::string_view row = trim(line);
    if (row.empty()) {
      continue;
    }
    const std::vector<std::string_view> fields = splitCsv(row);
    if (fields.size() != kInputFields && fields.size() != kOutputFields) {
      std::cerr << "auv_plant_eval: line " << line_number << " has " << fields.size() << " fields, expected "
                << kInputFields << " or " << kOutputFields << '\n';
      return 1;
    }
    std::array<double, kInputFields - 1> values{};
    for (std::size_t i = 1; i < kInputFields; ++i) {
      if (!parseDouble(fields[i], values[i - 1])) {
        std::cerr << "auv_plant_eval: line " << line_number << " field " << (i + 1) << " is not a number: '"
                  << fields[i] << "'\n";
        return 1;
      }
    }
    auv::sim::State17 x;
    auv::sim::Input5 ui;
    for (int i = 0; i < 17; ++i) {
      x[i] = values[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < 5; ++i) {
      ui[i] = values[17U + static_cast<std::size_t>(i)];
    }
    const auv::sim::NpsCurrent current{values[22], values[23], values[24]};
    const auv::sim::State17 xdot = model.derivative(x, ui, current);

    for (std::size_t i = 0; i < kInputFields; ++i) {
      std::cout << (i == 0 ? "" : ",") << fields[i];
    }
    for (int i = 0; i < 17; ++i) {
      std::cout << ',' << shortest(xdot[i]);
    }
    std::cout << '\n';
  }
  return std::cout ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "auv_plant_eval: " << e.what() << '\n';
    return 1;
  }
}
