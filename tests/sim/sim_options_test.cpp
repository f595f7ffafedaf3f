// The sim's declared options are usable as declared, and the built plugin exports them.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "../support/built_plugin.hpp"
#include "insd/plugin.hpp"
#include "insd/sim/sim_options.hpp"
#include "sim_fixture.hpp"

namespace insd::sim {
namespace {

void check_defaults(const OptionSpec* specs, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const OptionSpec& s = specs[i];
    SCOPED_TRACE(s.key);
    ASSERT_NE(std::string(s.meaning), "");
    if (s.children != nullptr) check_defaults(s.children, s.n_children);
    if (s.default_toml == nullptr || s.default_toml[0] == '\0') continue;
    toml::table t;
    ASSERT_NO_THROW(t = toml::parse(std::string("v = ") + s.default_toml));
    const toml::node& v = *t.get("v");
    auto in_range = [&](const toml::node& x) {
      if (!x.is_number()) return true;
      const double d = x.is_integer() ? static_cast<double>(x.as_integer()->get())
                                      : x.as_floating_point()->get();
      return d >= s.min && d <= s.max;
    };
    if (s.type == OptionType::kFloat || s.type == OptionType::kInteger ||
        s.type == OptionType::kNumberOrKeyword) {
      EXPECT_TRUE(in_range(v)) << "default out of its own range";
    }
    if (s.type == OptionType::kFloatArray) {
      ASSERT_TRUE(v.is_array());
      EXPECT_EQ(static_cast<int>(v.as_array()->size()), s.length);
      for (const toml::node& x : *v.as_array()) EXPECT_TRUE(in_range(x));
    }
  }
}

TEST(SimOptions, EveryDeclaredDefaultParsesAndIsInItsRange) {
  check_defaults(kSimOptions, std::size(kSimOptions));
}

// The robot's course and the multirotor's flight are segment tables read alike: a kind among the
// vehicle's own, and a positive duration.
TEST(SimOptions, ASegmentOfAnUnknownKindOrWithoutADurationIsRefusedNamingWhy) {
  const auto refusal = [](const std::string& options) {
    SimSource sim;
    const Status s = testing::configure(sim, options);
    EXPECT_FALSE(s) << options;
    return s.message();
  };
  EXPECT_NE(refusal("course = [{kind = \"straight\", duration_s = 1.0}, {kind = \"jump\", duration_s = 1.0}]\n")
                .find("course[1]: kind must be straight, turn, slope or stop, not \"jump\""),
            std::string::npos);
  EXPECT_NE(refusal("course = [{kind = \"stop\"}]\n").find("course[0]: needs a positive duration_s"),
            std::string::npos);
  EXPECT_NE(refusal("vehicle = \"multirotor\"\nflight = [{kind = \"roll\", duration_s = 1.0}]\n")
                .find("flight[0]: kind must be takeoff, hover, yaw, leg or land, not \"roll\""),
            std::string::npos);
  EXPECT_NE(refusal("vehicle = \"multirotor\"\nflight = [{kind = \"hover\", duration_s = -1.0}]\n")
                .find("flight[0]: needs a positive duration_s"),
            std::string::npos);
}

TEST(SimPlugin, BuiltLibraryExportsTheSimSourceDescriptor) {
  if (std::getenv("INSD_PLUGIN_PATH") == nullptr) GTEST_SKIP() << "INSD_PLUGIN_PATH not set (run through ctest)";
  const test::BuiltPlugin plugin("sim");
  const PluginDescriptor* d = plugin.descriptor;
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(std::string(d->name), "sim");
  EXPECT_EQ(d->kind, PluginKind::kSource);
  EXPECT_EQ(d->options.size, std::size(kSimOptions));
  const auto source = plugin.create<Source>();
  ASSERT_NE(source, nullptr);
}

}  // namespace
}  // namespace insd::sim
