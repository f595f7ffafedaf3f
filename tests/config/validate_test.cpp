#include "insd/config/validate.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_text.hpp"

using insd::OptionSpec;
using insd::OptionType;
using insd::config::Issue;
using insd::config::test::all;
using insd::config::test::line_of;

namespace {

constexpr OptionSpec kLimits[] = {
    {.key = "lo_hz", .type = OptionType::kFloat, .default_toml = "1.0", .meaning = "low",
     .min = 0.0, .max = 100.0},
    {.key = "taps", .type = OptionType::kInteger, .default_toml = "4", .meaning = "taps", .min = 1,
     .max = 64},
};

constexpr OptionSpec kItem[] = {
    {.key = "id", .type = OptionType::kInteger, .default_toml = nullptr, .meaning = "item id",
     .min = 0, .max = 9},
    {.key = "weight", .type = OptionType::kFloat, .default_toml = "1.0", .meaning = "weight"},
};

constexpr OptionSpec kSpecs[] = {
    {.key = "device", .type = OptionType::kString, .default_toml = nullptr, .meaning = "device"},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "100", .meaning = "rate",
     .min = 1.0, .max = 2000.0},
    {.key = "count", .type = OptionType::kInteger, .default_toml = "3", .meaning = "count",
     .min = 0, .max = 10},
    {.key = "verbose", .type = OptionType::kBool, .default_toml = "false", .meaning = "verbose"},
    {.key = "chip", .type = OptionType::kEnum, .default_toml = "\"mpu9250\"", .meaning = "chip",
     .choices = "mpu9250|icm20948|bmi088"},
    {.key = "offset", .type = OptionType::kFloatArray, .default_toml = "[0, 0, 0]",
     .meaning = "offset", .min = -10.0, .max = 10.0, .length = 3},
    {.key = "ids", .type = OptionType::kIntegerArray, .default_toml = "[]", .meaning = "ids"},
    {.key = "names", .type = OptionType::kStringArray, .default_toml = "", .meaning = "names"},
    {.key = "windows", .type = OptionType::kPairArray, .default_toml = "", .meaning = "windows",
     .min = 0.0},
    {.key = "matrix", .type = OptionType::kMatrix, .default_toml = "", .meaning = "matrix",
     .length = 2},
    {.key = "speed", .type = OptionType::kNumberOrKeyword, .default_toml = "\"max\"",
     .meaning = "speed", .min = 0.1, .max = 10.0, .choices = "max"},
    {.key = "limits", .type = OptionType::kTable, .default_toml = "{}", .meaning = "limits",
     .children = kLimits, .n_children = std::size(kLimits)},
    {.key = "items", .type = OptionType::kTableArray, .default_toml = "", .meaning = "items",
     .children = kItem, .n_children = std::size(kItem)},
};

constexpr const char* kFile = "config/x.toml";

struct Result {
  toml::table out;
  std::vector<Issue> issues;
};

// Validates `text` (a document whose [t] table is checked against kSpecs).
Result run(const std::string& text, std::span<const std::string_view> ignore = {}) {
  Result r;
  const toml::table doc = toml::parse(text, std::string_view{kFile});
  r.out = insd::config::validate(*doc["t"].as_table(), insd::options_of(kSpecs), kFile, "[t]",
                                 r.issues, ignore);
  return r;
}

// The one issue a document must produce.
Issue only_issue(const std::string& text) {
  const Result r = run(text);
  EXPECT_EQ(r.issues.size(), 1u) << all(r.issues);
  return r.issues.empty() ? Issue{} : r.issues.front();
}

}  // namespace

TEST(Validate, UnknownKeyNamesFileLineValidKeysAndClosestKey) {
  const std::string text = "[t]\ndevice = \"/dev/i2c-1\"\n\nrate_hzz = 200\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.file, kFile);
  EXPECT_EQ(i.line, line_of(text, "rate_hzz"));
  EXPECT_EQ(i.column, 1);
  EXPECT_EQ(i.key, "rate_hzz");
  EXPECT_NE(i.message.find("unknown key"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("did you mean \"rate_hz\"?"), std::string::npos) << i.message;
  for (const OptionSpec& s : kSpecs) {
    EXPECT_NE(i.message.find(std::string{"\""} + s.key + "\""), std::string::npos)
        << s.key << " not listed in: " << i.message;
  }
  EXPECT_EQ(i.format().rfind("config/x.toml:4:1: [t] rate_hzz: unknown key", 0), 0u) << i.format();
}

TEST(Validate, WrongTypeSaysWhatWasExpectedAndWhatWasGiven) {
  const std::string text = "[t]\ndevice = \"d\"\nrate_hz = \"fast\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "rate_hz"));
  EXPECT_EQ(i.key, "rate_hz");
  EXPECT_NE(i.message.find("expected a number, got string"), std::string::npos) << i.message;
}

TEST(Validate, IntegerOptionRefusesAFloat) {
  const std::string text = "[t]\ndevice = \"d\"\ncount = 2.5\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "count"));
  EXPECT_EQ(i.key, "count");
  EXPECT_NE(i.message.find("expected an integer, got float 2.5"), std::string::npos) << i.message;
}

TEST(Validate, OutOfRangeNamesTheRangeAndTheValue) {
  const std::string text = "[t]\ndevice = \"d\"\nrate_hz = 5000\n";
  const Issue i = only_issue(text);
  // The position is the value's, so an editor jumps straight to what must change.
  EXPECT_EQ(i.format(), "config/x.toml:" + std::to_string(line_of(text, "rate_hz")) +
                            ":11: [t] rate_hz: must be in [1, 2000], got 5000");
}

TEST(Validate, ArrayElementOutOfRangeNamesTheElement) {
  const std::string text = "[t]\ndevice = \"d\"\noffset = [0.0,\n  11.0, 0.0]\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "11.0"));
  EXPECT_EQ(i.key, "offset[1]");
  EXPECT_NE(i.message.find("must be in [-10, 10], got 11.0"), std::string::npos) << i.message;
}

TEST(Validate, WrongArrayLengthSaysTheExpectedLength) {
  const std::string text = "[t]\ndevice = \"d\"\noffset = [1.0, 2.0]\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "offset"));
  EXPECT_EQ(i.key, "offset");
  EXPECT_NE(i.message.find("must have 3 elements, got 2"), std::string::npos) << i.message;
}

TEST(Validate, MatrixRowOfTheWrongLengthIsNamed) {
  const std::string text = "[t]\ndevice = \"d\"\nmatrix = [[1, 0], [0, 1, 0]]\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "matrix"));
  EXPECT_EQ(i.key, "matrix[1]");
  EXPECT_NE(i.message.find("must have 2 elements, got 3"), std::string::npos) << i.message;
}

TEST(Validate, EnumValueNotInChoicesListsThemAndSuggestsTheClosest) {
  const std::string text = "[t]\ndevice = \"d\"\nchip = \"mpu9205\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "chip"));
  EXPECT_EQ(i.key, "chip");
  EXPECT_NE(i.message.find("one of \"mpu9250\", \"icm20948\", \"bmi088\""), std::string::npos)
      << i.message;
  EXPECT_NE(i.message.find("did you mean \"mpu9250\"?"), std::string::npos) << i.message;
}

TEST(Validate, MissingRequiredKeyIsReportedAtTheTable) {
  const std::string text = "# comment\n\n[t]\nrate_hz = 10\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "[t]"));
  EXPECT_EQ(i.key, "device");
  EXPECT_NE(i.message.find("missing required key"), std::string::npos) << i.message;
}

TEST(Validate, FillsInDefaultsAndLeavesOptionalOnesAbsent) {
  const Result r = run("[t]\ndevice = \"d\"\n");
  ASSERT_TRUE(r.issues.empty()) << all(r.issues);
  EXPECT_EQ(r.out["device"].value<std::string>(), "d");
  EXPECT_EQ(r.out["rate_hz"].value<double>(), 100.0);
  EXPECT_EQ(r.out["count"].value<std::int64_t>(), 3);
  EXPECT_EQ(r.out["verbose"].value<bool>(), false);
  EXPECT_EQ(r.out["chip"].value<std::string>(), "mpu9250");
  EXPECT_EQ(r.out["speed"].value<std::string>(), "max");
  ASSERT_NE(r.out["offset"].as_array(), nullptr);
  EXPECT_EQ(r.out["offset"].as_array()->size(), 3u);
  EXPECT_NE(r.out["ids"].as_array(), nullptr);
  EXPECT_FALSE(r.out.contains("names"));  // "" default: absent stays absent
  EXPECT_FALSE(r.out.contains("items"));
  // An absent sub-table with default {} gets its own defaults.
  EXPECT_EQ(r.out["limits"]["lo_hz"].value<double>(), 1.0);
  EXPECT_EQ(r.out["limits"]["taps"].value<std::int64_t>(), 4);
}

TEST(Validate, WidensIntegersToFloatsEverywhereAFloatIsDeclared) {
  const Result r = run(
      "[t]\ndevice = \"d\"\nrate_hz = 200\noffset = [1, 2, 3]\nwindows = [[0, 5], [10, 20]]\n"
      "matrix = [[1, 0], [0, 1]]\nspeed = 2\nlimits = { lo_hz = 7 }\n");
  ASSERT_TRUE(r.issues.empty()) << all(r.issues);
  EXPECT_TRUE(r.out["rate_hz"].is_floating_point());
  EXPECT_EQ(r.out["rate_hz"].value<double>(), 200.0);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(r.out["offset"][k].is_floating_point());
  EXPECT_EQ(r.out["offset"][2].value<double>(), 3.0);
  EXPECT_TRUE(r.out["windows"][1][0].is_floating_point());
  EXPECT_EQ(r.out["windows"][1][1].value<double>(), 20.0);
  EXPECT_TRUE(r.out["matrix"][1][1].is_floating_point());
  EXPECT_TRUE(r.out["speed"].is_floating_point());
  EXPECT_TRUE(r.out["limits"]["lo_hz"].is_floating_point());
  EXPECT_TRUE(r.out["count"].is_integer());  // integer options stay integers
}

TEST(Validate, NumberOrKeywordAcceptsTheKeywordOrANumberInRange) {
  EXPECT_TRUE(run("[t]\ndevice = \"d\"\nspeed = \"max\"\n").issues.empty());
  EXPECT_TRUE(run("[t]\ndevice = \"d\"\nspeed = 0.5\n").issues.empty());
  const Issue word = only_issue("[t]\ndevice = \"d\"\nspeed = \"fast\"\n");
  EXPECT_NE(word.message.find("\"max\""), std::string::npos) << word.message;
  const Issue number = only_issue("[t]\ndevice = \"d\"\nspeed = 50\n");
  EXPECT_NE(number.message.find("must be in [0.1, 10], got 50"), std::string::npos)
      << number.message;
}

TEST(Validate, NestedTableIsValidatedWithItsOwnPath) {
  const std::string text = "[t]\ndevice = \"d\"\n\n[t.limits]\nlo_hz = 5\ntaps = 100\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.where, "[t.limits]");
  EXPECT_EQ(i.line, line_of(text, "taps"));
  EXPECT_EQ(i.key, "taps");
  EXPECT_NE(i.message.find("must be in [1, 64], got 100"), std::string::npos) << i.message;
}

TEST(Validate, UnknownKeyInANestedTableSuggestsFromThatTable) {
  const std::string text = "[t]\ndevice = \"d\"\n[t.limits]\nlo_h = 5\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.where, "[t.limits]");
  EXPECT_EQ(i.line, line_of(text, "lo_h ="));
  EXPECT_NE(i.message.find("did you mean \"lo_hz\"?"), std::string::npos) << i.message;
}

TEST(Validate, EveryTableOfATableArrayIsValidated) {
  const std::string text =
      "[t]\ndevice = \"d\"\n[[t.items]]\nid = 1\n[[t.items]]\nweight = 2\n[[t.items]]\nid = 12\n";
  const Result r = run(text);
  ASSERT_EQ(r.issues.size(), 2u) << all(r.issues);
  // Second table: id missing, reported at its [[t.items]] header.
  EXPECT_EQ(r.issues[0].where, "[t.items.1]");
  EXPECT_EQ(r.issues[0].key, "id");
  EXPECT_EQ(r.issues[0].line, 5);
  EXPECT_NE(r.issues[0].message.find("missing required key"), std::string::npos);
  // Third table: id out of range, at its own line.
  EXPECT_EQ(r.issues[1].where, "[t.items.2]");
  EXPECT_EQ(r.issues[1].line, line_of(text, "id = 12"));
  EXPECT_NE(r.issues[1].message.find("must be in [0, 9], got 12"), std::string::npos);
}

TEST(Validate, TableArrayGetsDefaultsInEachTable) {
  const Result r = run("[t]\ndevice = \"d\"\nitems = [{ id = 1 }, { id = 2, weight = 3 }]\n");
  ASSERT_TRUE(r.issues.empty()) << all(r.issues);
  EXPECT_EQ(r.out["items"][0]["weight"].value<double>(), 1.0);
  EXPECT_EQ(r.out["items"][1]["weight"].value<double>(), 3.0);
  EXPECT_TRUE(r.out["items"][1]["weight"].is_floating_point());
}

TEST(Validate, IgnoredKeysAreNeitherCheckedNorCopiedButAreSuggested) {
  const std::string_view ignore[] = {"plugin", "ring_capacity"};
  const Result ok = run("[t]\ndevice = \"d\"\nplugin = 5\n", ignore);
  EXPECT_TRUE(ok.issues.empty()) << all(ok.issues);
  EXPECT_FALSE(ok.out.contains("plugin"));
  const Result typo = run("[t]\ndevice = \"d\"\nring_capacty = 5\n", ignore);
  ASSERT_EQ(typo.issues.size(), 1u) << all(typo.issues);
  EXPECT_NE(typo.issues[0].message.find("did you mean \"ring_capacity\"?"), std::string::npos)
      << typo.issues[0].message;
}

TEST(Validate, ABadDeclaredDefaultIsReportedAsAnOptionTableBug) {
  constexpr OptionSpec kBad[] = {
      {.key = "gain", .type = OptionType::kFloat, .default_toml = "\"high\"", .meaning = "gain"},
  };
  std::vector<Issue> issues;
  const toml::table empty;
  insd::config::validate(empty, insd::options_of(kBad), kFile, "[t]", issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "gain");
  EXPECT_NE(issues[0].message.find("invalid declared default"), std::string::npos)
      << issues[0].message;
}
