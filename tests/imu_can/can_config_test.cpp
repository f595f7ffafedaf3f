// The imu_can options and the shipped config/pi-can.toml.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "insd/config/validate.hpp"
#include "insd/imu_io/can_config.hpp"

namespace insd::test {
namespace {

TEST(CanConfig, ReplayNeedsALogFile) {
  const toml::table t = toml::parse(R"(transport = "candump")");
  imu_io::CanSourceConfig c;
  const Status s = imu_io::parse_can_source_config(t, c);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("log_file"), std::string::npos);
}

TEST(CanConfig, ReadsSpeedAsFactorOrMax) {
  imu_io::CanSourceConfig c;
  ASSERT_TRUE(imu_io::parse_can_source_config(toml::parse(R"(transport = "candump"
log_file = "a.log"
replay_speed = 2.5)"), c));
  EXPECT_TRUE(c.replay);
  EXPECT_DOUBLE_EQ(c.replay_speed, 2.5);
  ASSERT_TRUE(imu_io::parse_can_source_config(toml::parse(R"(transport = "candump"
log_file = "a.log"
replay_speed = "max")"), c));
  EXPECT_LE(c.replay_speed, 0.0);
  // A keyword other than "max" is the runtime's validation's to reject (the reader checks
  // nothing again): against the declared table it is one issue on replay_speed.
  std::vector<config::Issue> issues;
  (void)config::validate(toml::parse(R"(replay_speed = "fast")"), options_of(imu_io::kCanSourceOptions),
                         "test.toml", "[source.0]", issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "replay_speed") << issues[0].format();
}

TEST(CanConfig, TheMbedBoardsImuChipIsTheSitesImuModel) {
  imu_io::CanSourceConfig c;
  ASSERT_TRUE(imu_io::parse_can_source_config(toml::parse(R"(imu_model = "mpu9250")"), c));
  EXPECT_EQ(c.imu_model, "mpu9250");
  ASSERT_TRUE(imu_io::parse_can_source_config(toml::table{}, c));
  EXPECT_EQ(c.imu_model, "") << "no chip configured: unknown";
  // The declared choices are the noise presets' names.
  std::vector<config::Issue> issues;
  (void)config::validate(toml::parse(R"(imu_model = "l3gd20")"), options_of(imu_io::kCanSourceOptions),
                         "test.toml", "[source.0]", issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].message.find("\"mpu9250\""), std::string::npos) << issues[0].format();
  EXPECT_NE(issues[0].message.find("\"itg3200-adxl345\""), std::string::npos) << issues[0].format();
}

TEST(CanConfig, ShippedPiConfigUsesOnlyDeclaredKeysAndParses) {
  const char* src = std::getenv("INSD_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "run through ctest (INSD_SOURCE_DIR)";
  const toml::table file = toml::parse_file(std::string(src) + "/config/pi-can.toml");
  const toml::table* source = nullptr;
  for (const auto& s : *file["source"].as_array())
    if ((*s.as_table())["plugin"].value_or(std::string()) == "imu_can") source = s.as_table();
  ASSERT_NE(source, nullptr);
  std::set<std::string> declared = {"plugin", "name", "mounting", "calibration", "ring_capacity", "priority", "cpu", "required"};
  for (const auto& o : imu_io::kCanSourceOptions) declared.insert(o.key);
  for (const auto& [key, value] : *source) EXPECT_TRUE(declared.count(std::string(key.str()))) << "undeclared key " << key.str();
  imu_io::CanSourceConfig c;
  const Status s = imu_io::parse_can_source_config(*source, c);
  EXPECT_TRUE(s) << s.message();
  EXPECT_EQ(file["estimator"]["primary"].value_or(std::string()), "ekf");
  EXPECT_EQ(file["estimator"]["fallback"].value_or(std::string()), "complementary");
}

}  // namespace
}  // namespace insd::test
