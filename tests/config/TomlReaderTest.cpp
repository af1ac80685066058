// TomlReaderTest.cpp — the typed TOML reader every loader is built on: each check names the full key, the
// reason, and the file; all errors are collected; unknown keys are errors.
#include "config/TomlReader.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "ConfigTestSupport.hpp"
#include "config/ConfigError.hpp"
#include "config/TomlFile.hpp"

namespace auv::config {
namespace {

using test::describe;
using test::hasError;

constexpr const char* kFile = "mem.toml";

struct Doc {
  std::vector<ConfigError> errors;
  std::optional<toml::table> table;
  explicit Doc(const char* text) { table = parseTomlText(text, kFile, errors); }
  TomlReader root() { return TomlReader(*table, kFile, "", errors); }
};

enum class Colour { kRed, kGreen };
constexpr std::array<EnumName<Colour>, 2> kColours{{{"red", Colour::kRed}, {"green", Colour::kGreen}}};

TEST(TomlReader, ReadsScalarsOfEveryKindAndAcceptsIntegersAsDoubles) {
  Doc d(R"(
a = 1.5
b = 220
n = 7
flag = true
s = "hello"
c = "green"
)");
  ASSERT_TRUE(d.table) << describe(d.errors);
  TomlReader r = d.root();
  double a = 0.0;
  double b = 0.0;
  int n = 0;
  bool flag = false;
  std::string s;
  Colour c = Colour::kRed;
  EXPECT_TRUE(r.readDouble("a", a, Presence::kRequired));
  EXPECT_TRUE(r.readDouble("b", b, Presence::kRequired, NumberCheck::positive()));
  EXPECT_TRUE(r.readInt("n", n, Presence::kRequired, 0, 10));
  EXPECT_TRUE(r.readBool("flag", flag, Presence::kRequired));
  EXPECT_TRUE(r.readString("s", s, Presence::kRequired));
  EXPECT_TRUE(r.readEnum("c", c, Presence::kRequired, kColours));
  r.finish();
  EXPECT_TRUE(d.errors.empty()) << describe(d.errors);
  EXPECT_EQ(a, 1.5);
  EXPECT_EQ(b, 220.0);
  EXPECT_EQ(n, 7);
  EXPECT_TRUE(flag);
  EXPECT_EQ(s, "hello");
  EXPECT_EQ(c, Colour::kGreen);
}

TEST(TomlReader, OptionalAbsentKeepsDefaultRequiredAbsentIsAnError) {
  Doc d("x = 1.0\n");
  TomlReader r = d.root();
  double opt = 42.0;
  double req = 42.0;
  EXPECT_TRUE(r.readDouble("opt", opt, Presence::kOptional));
  EXPECT_FALSE(r.readDouble("req", req, Presence::kRequired));
  double x = 0.0;
  EXPECT_TRUE(r.readDouble("x", x, Presence::kRequired));
  r.finish();
  EXPECT_EQ(opt, 42.0);
  EXPECT_EQ(req, 42.0);
  ASSERT_EQ(d.errors.size(), 1U) << describe(d.errors);
  EXPECT_EQ(d.errors[0].message(), "mem.toml: req: missing required key");
}

TEST(TomlReader, WrongTypesAreNamed) {
  Doc d(R"(
num = "five"
int = 2.5
flag = 1
str = 3
)");
  TomlReader r = d.root();
  double num = 0.0;
  int i = 0;
  bool flag = false;
  std::string str;
  EXPECT_FALSE(r.readDouble("num", num, Presence::kRequired));
  EXPECT_FALSE(r.readInt("int", i, Presence::kRequired, 0, 10));
  EXPECT_FALSE(r.readBool("flag", flag, Presence::kRequired));
  EXPECT_FALSE(r.readString("str", str, Presence::kRequired));
  r.finish();
  EXPECT_TRUE(hasError(d.errors, kFile, "num", "expected a number, got a string (line 2)"))
      << describe(d.errors);
  EXPECT_TRUE(hasError(d.errors, kFile, "int", "expected an integer, got a floating-point number"));
  EXPECT_TRUE(hasError(d.errors, kFile, "flag", "expected a boolean"));
  EXPECT_TRUE(hasError(d.errors, kFile, "str", "expected a string, got an integer"));
  EXPECT_EQ(d.errors.size(), 4U);
}

TEST(TomlReader, RangeChecksRejectNonFiniteAndOutOfRangeValues) {
  Doc d(R"(
neg = -3.0
zero = 0.0
nan_value = nan
inf_value = +inf
one = 1.0
big = 11
)");
  TomlReader r = d.root();
  double v = 7.0;
  int big = 0;
  EXPECT_FALSE(r.readDouble("neg", v, Presence::kRequired, NumberCheck::nonNegative()));
  EXPECT_FALSE(r.readDouble("zero", v, Presence::kRequired, NumberCheck::positive()));
  EXPECT_FALSE(r.readDouble("nan_value", v, Presence::kRequired));  // finite is always required
  EXPECT_FALSE(r.readDouble("inf_value", v, Presence::kRequired));
  EXPECT_FALSE(r.readDouble("one", v, Presence::kRequired, NumberCheck::halfOpen(0.0, 1.0)));
  EXPECT_FALSE(r.readInt("big", big, Presence::kRequired, 1, 10));
  r.finish();
  EXPECT_EQ(v, 7.0);  // untouched on error
  EXPECT_TRUE(hasError(d.errors, kFile, "neg", "must be >= 0, got -3")) << describe(d.errors);
  EXPECT_TRUE(hasError(d.errors, kFile, "zero", "must be > 0, got 0"));
  EXPECT_TRUE(hasError(d.errors, kFile, "nan_value", "must be finite, got nan"));
  EXPECT_TRUE(hasError(d.errors, kFile, "inf_value", "must be finite, got inf"));
  EXPECT_TRUE(hasError(d.errors, kFile, "one", "must be in [0, 1), got 1"));
  EXPECT_TRUE(hasError(d.errors, kFile, "big", "must be in [1, 10], got 11"));
}

TEST(TomlReader, FixedSizeArraysCheckSizeTypeAndEveryElement) {
  Doc d(R"(
good = [1, 2.5, 3]
short = [1.0, 2.0]
notarray = 4.0
mixed = [1.0, "x", -2.0]
)");
  TomlReader r = d.root();
  core::Vector3 good = core::Vector3::Zero();
  core::Vector3 other = core::Vector3::Constant(9.0);
  EXPECT_TRUE(r.readVector("good", good, Presence::kRequired));
  EXPECT_FALSE(r.readVector("short", other, Presence::kRequired));
  EXPECT_FALSE(r.readVector("notarray", other, Presence::kRequired));
  EXPECT_FALSE(r.readVector("mixed", other, Presence::kRequired, NumberCheck::positive()));
  r.finish();
  EXPECT_EQ(good, core::Vector3(1.0, 2.5, 3.0));
  EXPECT_EQ(other, core::Vector3::Constant(9.0));  // nothing partial
  EXPECT_TRUE(hasError(d.errors, kFile, "short", "expected an array of 3 numbers, got 2 elements"))
      << describe(d.errors);
  EXPECT_TRUE(hasError(d.errors, kFile, "notarray", "expected an array of 3 numbers, got a floating-point"));
  EXPECT_TRUE(hasError(d.errors, kFile, "mixed[1]", "expected a number, got a string"));
  EXPECT_TRUE(hasError(d.errors, kFile, "mixed[2]", "must be > 0, got -2"));
}

TEST(TomlReader, UnitVectorsWithinToleranceAreNormalisedOthersRejected) {
  Doc d(R"(
exact = [0.7071067811865476, -0.7071067811865476, 0.0]
seven_digits = [0.7071068, 0.7071068, 0.0]
typo = [0.707, 0.707, 0.0]
zero = [0.0, 0.0, 0.0]
)");
  TomlReader r = d.root();
  core::Vector3 exact;
  core::Vector3 seven;
  core::Vector3 typo = core::Vector3::UnitX();
  core::Vector3 zero = core::Vector3::UnitX();
  EXPECT_TRUE(r.readUnitVector3("exact", exact, Presence::kRequired));
  EXPECT_TRUE(r.readUnitVector3("seven_digits", seven, Presence::kRequired));
  EXPECT_FALSE(r.readUnitVector3("typo", typo, Presence::kRequired));
  EXPECT_FALSE(r.readUnitVector3("zero", zero, Presence::kRequired));
  r.finish();
  EXPECT_NEAR(seven.norm(), 1.0, 1e-15);
  EXPECT_EQ(typo, core::Vector3::UnitX());
  EXPECT_TRUE(hasError(d.errors, kFile, "typo", "must be a unit vector")) << describe(d.errors);
  EXPECT_TRUE(hasError(d.errors, kFile, "zero", "got |d| = 0"));
  EXPECT_EQ(d.errors.size(), 2U);
}

TEST(TomlReader, UnknownEnumValueListsTheAcceptedSpellings) {
  Doc d("c = \"blue\"\n");
  TomlReader r = d.root();
  Colour c = Colour::kRed;
  EXPECT_FALSE(r.readEnum("c", c, Presence::kRequired, kColours));
  r.finish();
  ASSERT_EQ(d.errors.size(), 1U);
  EXPECT_EQ(d.errors[0].message(),
            "mem.toml: c: unknown value \"blue\" (expected one of \"red\", \"green\") (line 1)");
}

TEST(TomlReader, UnknownKeysAreErrorsWithFullDottedKeys) {
  Doc d(R"(
known = 1.0
typo = 2.0
[section]
inner = 1.0
innr = 2.0
[[item]]
x = 1.0
[[item]]
x = 1.0
y = 2.0
)");
  TomlReader r = d.root();
  double v = 0.0;
  r.readDouble("known", v, Presence::kRequired);
  std::optional<TomlReader> s = r.table("section", Presence::kRequired);
  ASSERT_TRUE(s);
  s->readDouble("inner", v, Presence::kRequired);
  s->finish();
  std::vector<TomlReader> items = r.tableArray("item", Presence::kRequired, 1, 4);
  ASSERT_EQ(items.size(), 2U);
  for (TomlReader& it : items) {
    it.readDouble("x", v, Presence::kRequired);
    it.finish();
  }
  r.finish();
  EXPECT_TRUE(
      hasError(d.errors, kFile, "typo", "unknown key (expected one of: known, section, item) (line 3)"))
      << describe(d.errors);
  EXPECT_TRUE(hasError(d.errors, kFile, "section.innr", "unknown key (expected one of: inner)"));
  EXPECT_TRUE(hasError(d.errors, kFile, "item[1].y", "unknown key"));
  EXPECT_EQ(d.errors.size(), 3U);
}

TEST(TomlReader, TableArraysCheckCountAndShape) {
  Doc d(R"(
values = [1, 2]
[[t]]
a = 1
[[t]]
a = 2
[[t]]
a = 3
)");
  TomlReader r = d.root();
  std::vector<TomlReader> t = r.tableArray("t", Presence::kRequired, 1, 2);
  EXPECT_EQ(t.size(), 2U);  // capped at the capacity
  std::vector<TomlReader> v = r.tableArray("values", Presence::kRequired, 1, 2);
  EXPECT_TRUE(v.empty());
  std::optional<TomlReader> not_table = r.table("values", Presence::kRequired);
  EXPECT_FALSE(not_table);
  EXPECT_TRUE(hasError(d.errors, kFile, "t", "expected 1 to 2 entries, got 3")) << describe(d.errors);
  EXPECT_TRUE(hasError(d.errors, kFile, "values", "expected an array of tables ([[values]])"));
  EXPECT_TRUE(hasError(d.errors, kFile, "values", "expected a table ([values])"));
}

TEST(TomlReader, SyntaxErrorsGiveLineAndColumnAndNoTable) {
  std::vector<ConfigError> errors;
  const std::optional<toml::table> t = parseTomlText("a = 1.0\nb = [1.0, 2.0\nc = 3\n", kFile, errors);
  EXPECT_FALSE(t);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].file, kFile);
  EXPECT_EQ(errors[0].key, "");
  EXPECT_NE(errors[0].reason.find("TOML syntax error at line 3"), std::string::npos) << errors[0].reason;
  EXPECT_EQ(errors[0].message().rfind("mem.toml: TOML syntax error at line ", 0), 0U);
}

TEST(TomlReader, MissingFileIsReported) {
  std::vector<ConfigError> errors;
  EXPECT_FALSE(parseTomlFile("/nonexistent/dir/x.toml", errors));
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].message(), "/nonexistent/dir/x.toml: cannot read file (missing or no permission)");
}

TEST(NumberCheck, DescribesRanges) {
  EXPECT_EQ(NumberCheck::positive().describe(), "> 0");
  EXPECT_EQ(NumberCheck::nonNegative().describe(), ">= 0");
  EXPECT_EQ(NumberCheck::halfOpen(0.0, 1.0).describe(), "in [0, 1)");
  EXPECT_EQ(NumberCheck::anyFinite().describe(), "finite");
  EXPECT_TRUE(NumberCheck::halfOpen(0.0, 1.0).accepts(0.0));
  EXPECT_FALSE(NumberCheck::halfOpen(0.0, 1.0).accepts(1.0));
  EXPECT_FALSE(NumberCheck::anyFinite().accepts(std::nan("")));
  EXPECT_EQ(NumberCheck::positive().violation(2.0), "");
}

}  // namespace
}  // namespace auv::config
