// insd::Options (interfaces/insd/option_view.hpp): defaults come from the declaration alone, a
// validated table and a hand-built one read the same, and a plugin reading its options in a way
// its declaration does not allow is told so (OptionError), never handed a silent default.
#include "insd/option_view.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "insd/config/validate.hpp"

using insd::OptionError;
using insd::Options;
using insd::OptionSpec;
using OT = insd::OptionType;

namespace {

constexpr OptionSpec kChild[] = {
    {.key = "chip", .type = OT::kString, .default_toml = nullptr, .meaning = "chip"},
    {.key = "address", .type = OT::kInteger, .default_toml = "104", .meaning = "I2C address"},
};

constexpr OptionSpec kSpecs[] = {
    {.key = "rate_hz", .type = OT::kFloat, .default_toml = "100", .meaning = "rate", .min = 1.0},
    {.key = "count", .type = OT::kInteger, .default_toml = "3", .meaning = "count"},
    {.key = "enabled", .type = OT::kBool, .default_toml = "true", .meaning = "on"},
    {.key = "mode", .type = OT::kEnum, .default_toml = "\"fast\"", .meaning = "mode", .choices = "fast|slow"},
    {.key = "path", .type = OT::kString, .default_toml = "\"/dev/x\"", .meaning = "path"},
    {.key = "speed", .type = OT::kNumberOrKeyword, .default_toml = "\"max\"", .meaning = "speed",
     .min = 0.01, .max = 100.0, .choices = "max"},
    {.key = "declination_deg", .type = OT::kFloat, .default_toml = "", .meaning = "default: from the site"},
    {.key = "label", .type = OT::kString, .default_toml = "", .meaning = "default: the plugin's name"},
    {.key = "offset", .type = OT::kFloatArray, .default_toml = "[1, 2.5, 3]", .meaning = "offset", .length = 3},
    {.key = "ids", .type = OT::kIntegerArray, .default_toml = "[7, 8]", .meaning = "ids"},
    {.key = "names", .type = OT::kStringArray, .default_toml = "[\"a\", \"b\"]", .meaning = "names"},
    {.key = "windows", .type = OT::kPairArray, .default_toml = "[[0, 1.5]]", .meaning = "windows"},
    {.key = "soft_iron", .type = OT::kMatrix, .default_toml = "[[1, 0], [0, 2]]", .meaning = "m", .length = 2},
    {.key = "baro", .type = OT::kTable, .default_toml = "{}", .meaning = "baro", .children = kChild,
     .n_children = std::size(kChild)},
    {.key = "devices", .type = OT::kTableArray, .default_toml = "[]", .meaning = "devices",
     .children = kChild, .n_children = std::size(kChild)},
};

toml::table validated(std::string_view text) {
  std::vector<insd::config::Issue> issues;
  toml::table t = insd::config::validate(toml::parse(text), insd::options_of(kSpecs), "test.toml", "[x]", issues);
  EXPECT_TRUE(issues.empty());
  return t;
}

}  // namespace

TEST(OptionView, AnEmptyTableReadsEveryDeclaredDefault) {
  const Options o(toml::table{}, kSpecs);
  EXPECT_EQ(o.number("rate_hz"), 100.0);  // an integer literal read as a float option
  EXPECT_EQ(o.integer("count"), 3);
  EXPECT_TRUE(o.flag("enabled"));
  EXPECT_EQ(o.text("mode"), "fast");
  EXPECT_EQ(o.text("path"), "/dev/x");
  EXPECT_EQ(o.keyword("speed"), "max");
  EXPECT_EQ(o.numbers("offset"), (std::vector<double>{1.0, 2.5, 3.0}));
  EXPECT_EQ(o.integers("ids"), (std::vector<std::int64_t>{7, 8}));
  EXPECT_EQ(o.texts("names"), (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(o.pairs("windows").size(), 1U);
  EXPECT_EQ(o.pairs("windows")[0][1], 1.5);
  EXPECT_EQ(o.matrix("soft_iron"), (std::vector<std::vector<double>>{{1.0, 0.0}, {0.0, 2.0}}));
  EXPECT_EQ(o.table("baro").integer("address"), 104);
  EXPECT_TRUE(o.tables("devices").empty());
  EXPECT_FALSE(o.maybe_number("declination_deg").has_value());
  EXPECT_FALSE(o.maybe_text("label").has_value());
  EXPECT_FALSE(o.has("declination_deg"));
  EXPECT_TRUE(o.has("rate_hz"));
}

TEST(OptionView, GivenValuesWinAndAValidatedTableReadsAsAHandBuiltOne) {
  const char* text = R"(rate_hz = 250
count = 9
enabled = false
mode = "slow"
speed = 2
declination_deg = -3
label = "imu"
offset = [0, 0, 1]
baro = { chip = "bmp280" }
devices = [{ chip = "mpu9250", address = 105 }, { chip = "ak8963" }])";
  const Options by_hand(toml::parse(text), kSpecs);
  const Options by_runtime(validated(text), kSpecs);
  for (const Options* o : {&by_hand, &by_runtime}) {
    EXPECT_EQ(o->number("rate_hz"), 250.0);
    EXPECT_EQ(o->integer("count"), 9);
    EXPECT_FALSE(o->flag("enabled"));
    EXPECT_EQ(o->text("mode"), "slow");
    EXPECT_FALSE(o->keyword("speed").has_value());
    EXPECT_EQ(o->number("speed"), 2.0);
    EXPECT_EQ(o->maybe_number("declination_deg"), -3.0);
    EXPECT_EQ(o->maybe_text("label"), "imu");
    EXPECT_EQ(o->numbers("offset"), (std::vector<double>{0.0, 0.0, 1.0}));
    EXPECT_EQ(o->table("baro").text("chip"), "bmp280");
    EXPECT_EQ(o->table("baro").integer("address"), 104);  // the child's declared default
    const std::vector<Options> devices = o->tables("devices");
    ASSERT_EQ(devices.size(), 2U);
    EXPECT_EQ(devices[0].integer("address"), 105);
    EXPECT_EQ(devices[1].text("chip"), "ak8963");
    EXPECT_EQ(devices[1].integer("address"), 104);
  }
  EXPECT_EQ(by_runtime.raw(), validated(text));  // the runtime's defaults are the view's
}

TEST(OptionView, AnUndeclaredKeyIsAProgrammingErrorNotASilentDefault) {
  const Options o(toml::parse("rate_hz = 5"), kSpecs);
  EXPECT_THROW((void)o.number("rate"), OptionError);
  EXPECT_THROW((void)o.has("rate"), OptionError);
  EXPECT_THROW((void)o.table("baro").integer("adress"), OptionError);
  try {
    (void)o.flag("enabeld");
    FAIL() << "no OptionError";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string{e.what()}.find("enabeld"), std::string::npos) << e.what();
  }
}

TEST(OptionView, AGetterMustFitTheDeclaredTypeAndDefault) {
  const Options o(toml::parse("declination_deg = 2.0\nspeed = \"max\""), kSpecs);
  EXPECT_THROW((void)o.flag("rate_hz"), OptionError);           // a float read as a boolean
  EXPECT_THROW((void)o.integer("rate_hz"), OptionError);        // a float read as an integer
  EXPECT_THROW((void)o.text("count"), OptionError);
  EXPECT_THROW((void)o.numbers("names"), OptionError);
  EXPECT_THROW((void)o.number("declination_deg"), OptionError);  // no default: maybe_number()
  EXPECT_THROW((void)o.maybe_number("rate_hz"), OptionError);    // has a default: number()
  EXPECT_THROW((void)o.number("speed"), OptionError);            // holds the keyword
}

TEST(OptionView, AnInvalidDeclaredDefaultIsReportedWhenTheViewIsMade) {
  constexpr OptionSpec kBad[] = {{.key = "x", .type = OT::kFloat, .default_toml = "1.0.0", .meaning = "x"}};
  EXPECT_THROW(Options(toml::table{}, kBad), OptionError);
}
