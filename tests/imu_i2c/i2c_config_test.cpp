// The imu_i2c options: translation into device specs, the checks a per-key range cannot make,
// and the shipped config/pi-i2c.toml against the declared options table.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "../support/shipped_config.hpp"
#include "insd/imu_io/i2c_config.hpp"

namespace insd::test {
namespace {

using imu_io::I2cSourceConfig;
using imu_io::parse_i2c_source_config;

toml::table parse(std::string_view text) { return toml::parse(text); }

// The error parse_i2c_source_config gives for `options`; the test fails if it accepts them.
Status rejection(std::string_view options) {
  I2cSourceConfig c;
  const Status s = parse_i2c_source_config(parse(options), c);
  EXPECT_FALSE(s) << options;
  return s;
}

TEST(I2cConfig, TranslatesDevicesRolesAndTiming) {
  const auto t = parse(R"(
    bus = "/dev/i2c-3"
    transfer = "rdwr"
    rate_hz = 200.0
    stale_after_s = 0.05
    devices = [{chip = "itg3200", address = 0x68, role = "gyro", lpf_hz = 42.0},
               {chip = "adxl345", address = 0x53, role = "accel", accel_range_g = 8.0, axes = ["-y", "x", "z"]},
               {chip = "lsm303dlm_mag", address = 0x1e, role = "mag", rate_hz = 75.0}]
  )");
  I2cSourceConfig c;
  const Status s = parse_i2c_source_config(t, c);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(c.bus, "/dev/i2c-3");
  EXPECT_EQ(c.mode, imu_io::I2cMode::kRdwr);
  ASSERT_EQ(c.devices.size(), 3u);
  EXPECT_EQ(c.devices[0].roles, imu_io::kRoleGyro);
  EXPECT_DOUBLE_EQ(c.devices[0].settings.rate_hz, 200.0) << "gyro/accel default to the source rate";
  EXPECT_DOUBLE_EQ(c.devices[0].settings.lpf_hz, 42.0);
  EXPECT_DOUBLE_EQ(c.devices[1].settings.accel_range_g, 8.0);
  EXPECT_EQ(c.devices[1].axes.apply({1.0, 2.0, 3.0}), (Vec3{-2.0, 1.0, 3.0}));
  EXPECT_DOUBLE_EQ(c.devices[2].settings.rate_hz, 75.0);
  EXPECT_EQ(c.timing.stale_after_ticks, 10u);  // 0.05 s at 200 Hz
}

TEST(I2cConfig, NamesTheImuModelOfItsGyroAndAccelerometerChips) {
  struct Case {
    const char* devices;
    const char* imu_model;
  };
  for (const Case& k : {Case{R"([{chip = "mpu9250", address = 0x68}, {chip = "ak8963", address = 0x0c}])", "mpu9250"},
                        Case{R"([{chip = "itg3200", address = 0x68}, {chip = "adxl345", address = 0x53},
                                {chip = "lsm303dlm_mag", address = 0x1e}])", "itg3200-adxl345"},
                        // A pair no datasheet preset describes: unknown (the estimator's declared noise).
                        Case{R"([{chip = "itg3200", address = 0x68}, {chip = "mpu9250", address = 0x69, role = "accel"}])", ""}}) {
    I2cSourceConfig c;
    const Status s = parse_i2c_source_config(parse(std::string("devices = ") + k.devices), c);
    ASSERT_TRUE(s) << s.message();
    EXPECT_EQ(c.imu_model, k.imu_model) << k.devices;
  }
}

TEST(I2cConfig, TranslatesTheOptionalBarometer) {
  const auto t = parse(R"(
    rate_hz = 200.0
    devices = [{chip = "mpu9250", address = 0x68}]
    baro = {chip = "ms5611", address = 0x77, rate_hz = 40.0}
  )");
  I2cSourceConfig c;
  const Status s = parse_i2c_source_config(t, c);
  ASSERT_TRUE(s) << s.message();
  ASSERT_TRUE(c.baro.has_value());
  EXPECT_EQ(c.baro->chip, "ms5611");
  EXPECT_EQ(c.baro->settings.address, 0x77);
  EXPECT_DOUBLE_EQ(c.baro->settings.rate_hz, 40.0);
  I2cSourceConfig none;
  ASSERT_TRUE(parse_i2c_source_config(parse(R"(devices = [{chip = "mpu9250", address = 0x68}])"), none));
  EXPECT_FALSE(none.baro.has_value());
}

TEST(I2cConfig, RejectsABarometerOnAnImuChipsAddressOrOfAnUnknownKind) {
  Status s = rejection(R"(devices = [{chip = "mpu9250", address = 0x68}]
    baro = {chip = "bmp280", address = 0x68})");
  EXPECT_NE(s.message().find("mpu9250"), std::string::npos) << s.message();
  s = rejection(R"(devices = [{chip = "mpu9250", address = 0x68}]
    baro = {chip = "bmp180", address = 0x77})");
  EXPECT_NE(s.message().find("bmp280|bmp388|ms5611"), std::string::npos) << s.message();
}

TEST(I2cConfig, RejectsTwoDevicesForOneRole) {
  const Status s = rejection(R"(devices = [{chip = "mpu9250", address = 0x68}, {chip = "adxl345", address = 0x53, role = "accel"}])");
  EXPECT_NE(s.message().find("devices[1]"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("already"), std::string::npos) << s.message();
}

TEST(I2cConfig, RejectsARoleTheChipDoesNotMeasure) {
  const Status s = rejection(R"(devices = [{chip = "itg3200", address = 0x68, role = "accel"}])");
  EXPECT_NE(s.message().find("cannot be the accel"), std::string::npos) << s.message();
}

TEST(I2cConfig, RequiresTheMpu9250BeforeItsAk8963) {
  const Status s = rejection(R"(devices = [{chip = "ak8963", address = 0x0c}, {chip = "mpu9250", address = 0x68}])");
  EXPECT_NE(s.message().find("bypass"), std::string::npos) << s.message();
}

TEST(I2cConfig, RequiresAGyroAndAnAccelerometer) {
  const Status s = rejection(R"(devices = [{chip = "itg3200", address = 0x68}])");
  EXPECT_NE(s.message().find("accelerometer"), std::string::npos) << s.message();
}

TEST(I2cConfig, RejectsABadAxisName) {
  rejection(R"(devices = [{chip = "mpu9250", address = 0x68, axes = ["x", "x", "z"]}])");
}

TEST(I2cConfig, ShippedPiConfigUsesOnlyDeclaredKeysAndParses) {
  const toml::table file = shipped_config("pi-i2c.toml");
  const toml::table* source = source_of(file, "imu_i2c");
  ASSERT_NE(source, nullptr) << "pi-i2c.toml has an imu_i2c source";
  expect_declared_keys(*source, imu_io::kI2cSourceOptions);
  std::set<std::string> device_keys;
  for (const auto& o : imu_io::kI2cDeviceOptions) device_keys.insert(o.key);
  for (const auto& d : *(*source)["devices"].as_array())
    for (const auto& [key, value] : *d.as_table()) EXPECT_TRUE(device_keys.count(std::string(key.str()))) << key.str();
  I2cSourceConfig c;
  const Status s = parse_i2c_source_config(*source, c);
  EXPECT_TRUE(s) << s.message();
  expect_ekf_with_complementary_fallback(file);
}

}  // namespace
}  // namespace insd::test
