// TomlReader.cpp — typed, range-checked reads from a toml++ table with full-key error messages.
#include "config/TomlReader.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace auv::config {

TomlReader::TomlReader(const toml::table& table, std::string file, std::string prefix,
                       std::vector<ConfigError>& errors)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)), errors_(&errors) {}

std::string TomlReader::keyPath(std::string_view key) const {
  if (prefix_.empty()) {
    return std::string(key);
  }
  if (key.empty()) {
    return prefix_;
  }
  return prefix_ + "." + std::string(key);
}

bool TomlReader::has(std::string_view key) const {
  return table_->get(key) != nullptr;
}

std::string TomlReader::sourceOf(std::string_view key) const {
  const std::string_view own = key.substr(0, key.find('['));
  const toml::node* node = own.empty() ? nullptr : table_->get(own);
  if (node != nullptr && node->source().path != nullptr && !node->source().path->empty()) {
    return *node->source().path;
  }
  return file_;
}

void TomlReader::error(std::string_view key, std::string reason) {
  errors_->push_back(ConfigError{sourceOf(key), keyPath(key), std::move(reason)});
}

std::string TomlReader::lineOf(const toml::node& node) {
  const toml::source_position& at = node.source().begin;
  if (at.line == 0) {
    return {};
  }
  return " (line " + std::to_string(at.line) + ")";
}

std::string TomlReader::lineOf(std::string_view key) const {
  const toml::node* node = table_->get(key);
  return node != nullptr ? lineOf(*node) : std::string();
}

std::string TomlReader::typeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
    default:
      return "nothing";
  }
}

void TomlReader::ignore(std::string_view key) {
  if (std::find(known_keys_.begin(), known_keys_.end(), key) == known_keys_.end()) {
    known_keys_.emplace_back(key);
  }
}

const toml::node* TomlReader::lookup(std::string_view key, Presence presence) {
  ignore(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr && presence == Presence::kRequired) {
    const std::string where = prefix_.empty() ? std::string() : " in [" + prefix_ + "]";
    error(key, "missing required key" + where);
  }
  return node;
}

namespace {

/// The node as a double (integers widened), or nothing.
std::optional<double> numberOf(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) {
    return f->get();
  }
  if (const auto* i = node.as_integer()) {
    return static_cast<double>(i->get());
  }
  return std::nullopt;
}

}  // namespace

bool TomlReader::readDouble(std::string_view key, double& out, Presence presence, const NumberCheck& check) {
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return presence == Presence::kOptional;
  }
  const std::optional<double> v = numberOf(*node);
  if (!v) {
    error(key, "expected a number, got " + typeName(*node) + lineOf(*node));
    return false;
  }
  const std::string bad = check.violation(*v);
  if (!bad.empty()) {
    error(key, bad + lineOf(*node));
    return false;
  }
  out = *v;
  return true;
}

bool TomlReader::readInt(std::string_view key, std::int64_t& out, Presence presence, std::int64_t min,
                         std::int64_t max) {
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return presence == Presence::kOptional;
  }
  const auto* i = node->as_integer();
  if (i == nullptr) {
    error(key, "expected an integer, got " + typeName(*node) + lineOf(*node));
    return false;
  }
  const std::int64_t v = i->get();
  if (v < min || v > max) {
    error(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                   std::to_string(v) + lineOf(*node));
    return false;
  }
  out = v;
  return true;
}

bool TomlReader::readInt(std::string_view key, int& out, Presence presence, int min, int max) {
  std::int64_t v = out;
  if (!readInt(key, v, presence, std::int64_t{min}, std::int64_t{max})) {
    return false;
  }
  out = static_cast<int>(v);  // in [min, max] ⊂ int
  return true;
}

bool TomlReader::readBool(std::string_view key, bool& out, Presence presence) {
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return presence == Presence::kOptional;
  }
  const auto* b = node->as_boolean();
  if (b == nullptr) {
    error(key, "expected a boolean (true or false), got " + typeName(*node) + lineOf(*node));
    return false;
  }
  out = b->get();
  return true;
}

bool TomlReader::readString(std::string_view key, std::string& out, Presence presence, bool allow_empty) {
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return presence == Presence::kOptional;
  }
  const auto* s = node->as_string();
  if (s == nullptr) {
    error(key, "expected a string, got " + typeName(*node) + lineOf(*node));
    return false;
  }
  if (!allow_empty && s->get().empty()) {
    error(key, "must not be empty" + lineOf(*node));
    return false;
  }
  out = s->get();
  return true;
}

bool TomlReader::readNumbers(std::string_view key, double* out, int count, Presence presence,
                             const NumberCheck& check) {
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return presence == Presence::kOptional;
  }
  const std::string expected = "expected an array of " + std::to_string(count) + " numbers";
  const auto* arr = node->as_array();
  if (arr == nullptr) {
    error(key, expected + ", got " + typeName(*node) + lineOf(*node));
    return false;
  }
  if (arr->size() != static_cast<std::size_t>(count)) {
    error(key, expected + ", got " + std::to_string(arr->size()) + " element" +
                   (arr->size() == 1 ? "" : "s") + lineOf(*node));
    return false;
  }
  std::vector<double> values(static_cast<std::size_t>(count));
  bool ok = true;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& element = *arr->get(i);
    const std::string element_key = std::string(key) + "[" + std::to_string(i) + "]";
    const std::optional<double> v = numberOf(element);
    if (!v) {
      error(element_key, "expected a number, got " + typeName(element) + lineOf(element));
      ok = false;
      continue;
    }
    const std::string bad = check.violation(*v);
    if (!bad.empty()) {
      error(element_key, bad + lineOf(element));
      ok = false;
      continue;
    }
    values[i] = *v;
  }
  if (ok) {
    std::copy(values.begin(), values.end(), out);
  }
  return ok;
}

bool TomlReader::readUnitVector3(std::string_view key, core::Vector3& out, Presence presence,
                                 double tolerance) {
  core::Vector3 d = out;
  if (!readNumbers(key, d.data(), 3, presence)) {
    return false;
  }
  if (!has(key)) {
    return true;  // optional and absent
  }
  const double norm = d.norm();
  if (!(std::abs(norm - 1.0) <= tolerance)) {
    error(key, "must be a unit vector (|d| = 1 within " + formatNumber(tolerance) +
                   "), got |d| = " + formatNumber(norm) +
                   "; write the components with enough digits (1/sqrt(2) = 0.7071067811865476)" +
                   lineOf(key));
    return false;
  }
  out = d / norm;
  return true;
}

void TomlReader::unknownChoice(std::string_view key, const std::string& text, const std::string_view* names,
                               std::size_t count) {
  std::string reason = "unknown value \"";
  reason.append(text).append("\" (expected one of ");
  for (std::size_t i = 0; i < count; ++i) {
    reason.append(i == 0 ? "\"" : ", \"").append(names[i]).append("\"");
  }
  reason.append(")").append(lineOf(key));
  error(key, std::move(reason));
}

std::optional<TomlReader> TomlReader::table(std::string_view key, Presence presence) {
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return std::nullopt;
  }
  const toml::table* sub = node->as_table();
  if (sub == nullptr) {
    error(key, "expected a table ([" + keyPath(key) + "]), got " + typeName(*node) + lineOf(*node));
    return std::nullopt;
  }
  return TomlReader(*sub, file_, keyPath(key), *errors_);
}

std::vector<TomlReader> TomlReader::tableArray(std::string_view key, Presence presence, std::size_t min_count,
                                               std::size_t max_count) {
  std::vector<TomlReader> out;
  const toml::node* node = lookup(key, presence);
  if (node == nullptr) {
    return out;
  }
  const auto* arr = node->as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    error(key, "expected an array of tables ([[" + keyPath(key) + "]]), got " +
                   (arr == nullptr ? typeName(*node) : std::string("an array of values")) + lineOf(*node));
    return out;
  }
  if (arr->size() < min_count || arr->size() > max_count) {
    error(key, "expected " + std::to_string(min_count) + " to " + std::to_string(max_count) +
                   " entries, got " + std::to_string(arr->size()) + lineOf(*node));
  }
  const std::size_t n = std::min(arr->size(), max_count);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const toml::node* element = arr->get(i);
    const toml::table* sub = element != nullptr ? element->as_table() : nullptr;
    if (sub != nullptr) {  // always true after is_array_of_tables(); the check keeps -Wnull-dereference quiet
      out.emplace_back(*sub, file_, keyPath(key) + "[" + std::to_string(i) + "]", *errors_);
    }
  }
  return out;
}

void TomlReader::finish() {
  for (const auto& [k, node] : *table_) {
    const std::string_view name = k.str();
    if (std::find(known_keys_.begin(), known_keys_.end(), name) != known_keys_.end()) {
      continue;
    }
    std::string allowed;
    for (const std::string& known : known_keys_) {
      allowed += allowed.empty() ? "" : ", ";
      allowed += known;
    }
    const std::string hint =
        allowed.empty() ? std::string(" (this table takes no keys)") : " (expected one of: " + allowed + ")";
    error(name, "unknown key" + hint + lineOf(node));
  }
}

}  // namespace auv::config
