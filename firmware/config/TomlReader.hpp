// TomlReader.hpp — typed, checked reads from one TOML table, shared by every config loader (controller,
// thrusters, trajectory, later the scenario loader). Each read names the full dotted key in its error
// ("thruster[3].direction"), every problem is collected (not just the first), and finish() reports keys
// nobody asked for: an unknown key is an error, because a typo ("lamda") must not silently leave a default
// in force on a vehicle.
//
// Read semantics (all read* functions): returns true when `out` now holds a valid value or the key is
// optional and absent (then `out` keeps its default); returns false after appending an error, and `out`
// is left unchanged. Integers are accepted where a floating-point number is expected (`kv = 220`), not
// the other way round. Every number must be finite. Array indices in keys are 0-based.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "config/ConfigError.hpp"
#include "config/NumberCheck.hpp"
#include "core/Types.hpp"

namespace auv::config {

enum class Presence : std::uint8_t { kRequired, kOptional };

/// One accepted spelling of an enum value in a config file.
template <class E>
struct EnumName {
  std::string_view name;
  E value;
};

/// |‖d‖ − 1| allowed for a direction given as a unit vector. 1e-6 accepts 7 significant digits
/// (0.7071068) and rejects hand-normalisation slips such as 0.707 (‖(0.707, 0.707, 0)‖ − 1 = −1.6e-4).
inline constexpr double kUnitVectorTolerance = 1e-6;

class TomlReader {
 public:
  /// `prefix` is this table's full key ("" for the document root, "thruster[3]" for an array element).
  /// `errors` must outlive the reader and every reader made from it.
  TomlReader(const toml::table& table, std::string file, std::string prefix,
             std::vector<ConfigError>& errors);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& prefix() const { return prefix_; }
  /// Full dotted key of a key of this table ("gains" + "kv" → "gains.kv"); "" gives the table's own key.
  [[nodiscard]] std::string keyPath(std::string_view key) const;
  /// True when the key exists here (does not count as reading it).
  [[nodiscard]] bool has(std::string_view key) const;
  /// Record a problem found by the caller (cross-field checks). `key` is relative to this table. The error
  /// names the file the key's value came from (a document merged from an include: TomlFile.hpp), else file().
  void error(std::string_view key, std::string reason);
  /// The file a key of this table was written in (file() when absent or unknown); "kv[2]" looks up "kv".
  [[nodiscard]] std::string sourceOf(std::string_view key) const;
  /// " (line N)" for a key of this table (to end a reason with), "" when the key is absent.
  [[nodiscard]] std::string lineOf(std::string_view key) const;
  /// Errors recorded so far in the shared list (all readers of the document).
  [[nodiscard]] std::size_t errorCount() const { return errors_->size(); }

  bool readDouble(std::string_view key, double& out, Presence presence,
                  const NumberCheck& check = NumberCheck::anyFinite());
  bool readInt(std::string_view key, std::int64_t& out, Presence presence, std::int64_t min,
               std::int64_t max);
  bool readInt(std::string_view key, int& out, Presence presence, int min, int max);
  bool readBool(std::string_view key, bool& out, Presence presence);
  /// Strings must be non-empty unless allow_empty.
  bool readString(std::string_view key, std::string& out, Presence presence, bool allow_empty = false);

  /// An array of exactly `count` numbers (each checked) into out[0 … count−1].
  bool readNumbers(std::string_view key, double* out, int count, Presence presence,
                   const NumberCheck& check = NumberCheck::anyFinite());

  template <int N>
  bool readVector(std::string_view key, Eigen::Matrix<double, N, 1>& out, Presence presence,
                  const NumberCheck& check = NumberCheck::anyFinite()) {
    return readNumbers(key, out.data(), N, presence, check);
  }

  /// Three numbers forming a unit vector: rejected (not silently normalised) when |‖d‖ − 1| > tolerance,
  /// because a wrong direction in a file is more often a typo than rounding; accepted values are then
  /// normalised to full double precision.
  bool readUnitVector3(std::string_view key, core::Vector3& out, Presence presence,
                       double tolerance = kUnitVectorTolerance);

  /// A string that must be one of `names`; the error lists the accepted spellings.
  template <class E, std::size_t N>
  bool readEnum(std::string_view key, E& out, Presence presence, const std::array<EnumName<E>, N>& names) {
    std::string text;
    if (!readString(key, text, presence)) {
      return false;
    }
    if (!has(key)) {
      return true;  // optional and absent
    }
    for (const EnumName<E>& n : names) {
      if (n.name == text) {
        out = n.value;
        return true;
      }
    }
    std::array<std::string_view, N> spellings{};
    for (std::size_t i = 0; i < N; ++i) {
      spellings[i] = names[i].name;
    }
    unknownChoice(key, text, spellings.data(), N);
    return false;
  }

  /// A sub-table `[key]`. Nothing (and, if required, an error) when absent or not a table.
  [[nodiscard]] std::optional<TomlReader> table(std::string_view key, Presence presence);

  /// An array of tables `[[key]]` with min_count … max_count entries, as readers named "key[i]". Returns at
  /// most max_count readers (the loader's capacity) even when there are more (that is an error too).
  [[nodiscard]] std::vector<TomlReader> tableArray(std::string_view key, Presence presence,
                                                   std::size_t min_count, std::size_t max_count);

  /// Accept `key` as known without reading it (for a key that cannot be checked because something it
  /// depends on is already in error). Does not validate anything.
  void ignore(std::string_view key);

  /// Report every key of this table that no read asked for: "unknown key (expected one of …)".
  /// Call once, after all reads of this table.
  void finish();

 private:
  /// Error for a string that is none of the accepted spellings.
  void unknownChoice(std::string_view key, const std::string& text, const std::string_view* names,
                     std::size_t count);
  /// The node, marking the key as known. Missing + required → error and nullptr.
  const toml::node* lookup(std::string_view key, Presence presence);
  static std::string lineOf(const toml::node& node);
  static std::string typeName(const toml::node& node);

  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::vector<ConfigError>* errors_;
  std::vector<std::string> known_keys_;
};

}  // namespace auv::config
