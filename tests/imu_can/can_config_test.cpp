// The imu_can options and the shipped config/pi-can.toml.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "insd/config/validate.hpp"
#include "../support/shipped_config.hpp"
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
  const toml::table file = shipped_config("pi-can.toml");
  const toml::table* source = source_of(file, "imu_can");
  ASSERT_NE(source, nullptr);
  expect_declared_keys(*source, imu_io::kCanSourceOptions);
  imu_io::CanSourceConfig c;
  const Status s = imu_io::parse_can_source_config(*source, c);
  EXPECT_TRUE(s) << s.message();
  expect_ekf_with_complementary_fallback(file);
}

}  // namespace
}  // namespace insd::test
