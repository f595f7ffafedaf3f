#include "insd/config/describe.hpp"

#include <string>

#include <gtest/gtest.h>

#include "insd/config/service_config.hpp"
#include "insd/loader/plugin_loader.hpp"

using insd::loader::PluginLoader;

namespace {

// The text of the line that starts (after indentation) with `key`, or "".
std::string line_starting(const std::string& text, const std::string& key) {
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    const std::size_t first = line.find_first_not_of(' ');
    if (first != std::string::npos && line.compare(first, key.size() + 1, key + " ") == 0) {
      return line;
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return {};
}

}  // namespace

TEST(Describe, PluginShowsIdentityAndEveryOptionWithTypeRangeDefaultAndMeaning) {
  PluginLoader loader{{INSD_TEST_PLUGIN_DIR}};
  std::string error;
  const insd::PluginDescriptor* d = loader.load("test_source", insd::PluginKind::kSource, error);
  ASSERT_NE(d, nullptr) << error;
  const std::string text = insd::config::describe(*d);
  EXPECT_NE(text.find("test_source"), std::string::npos);
  EXPECT_NE(text.find("source"), std::string::npos);
  EXPECT_NE(text.find("0.1"), std::string::npos);
  EXPECT_NE(text.find("test source for the loader"), std::string::npos);
  for (std::size_t i = 0; i < d->options.size; ++i) {
    const insd::OptionSpec& s = d->options.specs[i];
    EXPECT_NE(line_starting(text, s.key), "") << s.key << " missing from:\n" << text;
    EXPECT_NE(text.find(s.meaning), std::string::npos) << s.meaning;
  }
  const std::string rate = line_starting(text, "rate_hz");
  EXPECT_NE(rate.find("float"), std::string::npos) << rate;
  EXPECT_NE(rate.find("[1, 2000]"), std::string::npos) << rate;
  EXPECT_NE(rate.find("default 100"), std::string::npos) << rate;
  EXPECT_NE(line_starting(text, "device").find("required"), std::string::npos);
  EXPECT_NE(line_starting(text, "chip").find("\"icm20948\""), std::string::npos);
}

TEST(Describe, NestedOptionsAreIndentedUnderTheirTable) {
  const std::string text =
      insd::config::describe_options("source", insd::config::source_generic_options());
  const std::string table = line_starting(text, "calibration");
  const std::string child = line_starting(text, "mag_soft_iron");
  ASSERT_FALSE(table.empty()) << text;
  ASSERT_FALSE(child.empty()) << text;
  EXPECT_GT(child.find_first_not_of(' '), table.find_first_not_of(' '));
  EXPECT_NE(child.find("3 x 3"), std::string::npos) << child;
  EXPECT_EQ(text.rfind("source\n", 0), 0u);
}

TEST(Describe, RuntimeSectionsDeclareRealRanges) {
  const std::string text = insd::config::describe_options("runtime", insd::config::runtime_options());
  EXPECT_NE(line_starting(text, "rate_hz").find("[1, 2000]"), std::string::npos) << text;
  EXPECT_NE(line_starting(text, "priority").find("[1, 99]"), std::string::npos) << text;
  EXPECT_NE(line_starting(text, "mode").find("\"lockstep\""), std::string::npos) << text;
}
