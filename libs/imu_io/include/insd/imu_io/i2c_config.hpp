// The imu_i2c source's declared options and their translation into sampler settings.
//
// Lives in the library (not the plugin) so the tests check the shipped config files against the
// same table the runtime validates with.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "insd/imu_io/i2c_sampler.hpp"
#include "insd/imu_io/linux_i2c.hpp"
#include "insd/options.hpp"

namespace insd::imu_io {

// What the options say (no defaults of its own: they are kI2cSourceOptions' below).
struct I2cSourceConfig {
  std::string bus;
  I2cMode mode = I2cMode::kSmbus;
  SamplerTiming timing;
  std::vector<DeviceSpec> devices;
  std::optional<BaroSpec> baro;
  double stats_interval_s = 0.0;
  // The IMU chip as SiteInfo::imu_model names it (a noise preset: imu_noise_presets.hpp), from
  // the chips that supply the gyro and the accelerometer; "" when no preset fits them.
  std::string imu_model;
};

// Reads a validated options table through the options view (defaults from the declaration below,
// filled in for hand-built tables too; types and ranges are not checked again) and checks what a
// per-key range cannot: roles covered exactly once, roles the chip has, bypass order, a
// barometer on a free address.
Status parse_i2c_source_config(const toml::table& options, I2cSourceConfig& out);

inline constexpr OptionSpec kI2cDeviceOptions[] = {
    {.key = "chip", .type = OptionType::kEnum, .default_toml = nullptr, .meaning = "chip driver", .choices = kChipChoices},
    {.key = "address", .type = OptionType::kInteger, .default_toml = nullptr, .meaning = "7-bit I2C address (e.g. 0x68)", .min = 0x03, .max = 0x77},
    {.key = "role", .type = OptionType::kEnum, .default_toml = "\"all\"", .meaning = "what this device supplies: gyro, accel, mag, imu (gyro+accel) or all it measures", .choices = "all|gyro|accel|mag|imu"},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "", .meaning = "output data rate (default: the source's rate_hz; magnetometers their own)", .min = 0.5, .max = 8000.0},
    {.key = "lpf_hz", .type = OptionType::kFloat, .default_toml = "", .meaning = "digital low-pass bandwidth (default: widest at or below half the rate)", .min = 1.0, .max = 4000.0},
    {.key = "gyro_range_dps", .type = OptionType::kFloat, .default_toml = "", .meaning = "gyro full scale, deg/s (smallest range holding it is chosen)", .min = 1.0, .max = 2000.0},
    {.key = "accel_range_g", .type = OptionType::kFloat, .default_toml = "", .meaning = "accelerometer full scale, g", .min = 0.5, .max = 16.0},
    {.key = "mag_range_uT", .type = OptionType::kFloat, .default_toml = "", .meaning = "magnetometer full scale, uT", .min = 10.0, .max = 5000.0},
    {.key = "axes", .type = OptionType::kStringArray, .default_toml = "[\"x\", \"y\", \"z\"]", .meaning = "chip axes to the source's chip frame, e.g. [\"y\", \"x\", \"-z\"]", .length = 3},
};

inline constexpr OptionSpec kI2cBaroOptions[] = {
    {.key = "chip", .type = OptionType::kEnum, .default_toml = nullptr, .meaning = "barometer driver", .choices = kBaroChipChoices},
    {.key = "address", .type = OptionType::kInteger, .default_toml = nullptr, .meaning = "7-bit I2C address (bmp280/bmp388 0x76 or 0x77, ms5611 0x77 or 0x76)", .min = 0x03, .max = 0x77},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "25.0", .meaning = "pressure output rate (the nearest the chip offers; at most the source's rate_hz)", .min = 0.5, .max = 200.0},
};

inline constexpr OptionSpec kI2cSourceOptions[] = {
    {.key = "bus", .type = OptionType::kString, .default_toml = "\"/dev/i2c-1\"", .meaning = "i2c-dev device node"},
    {.key = "transfer", .type = OptionType::kEnum, .default_toml = "\"smbus\"", .meaning = "smbus (I2C_SMBUS block reads; works on i2c-stub) or rdwr (I2C_RDWR, one transaction per burst)", .choices = "smbus|rdwr"},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "100.0", .meaning = "IMU sample rate (the source's thread wakes at this rate)", .min = 1.0, .max = 1000.0},
    {.key = "devices", .type = OptionType::kTableArray, .default_toml = nullptr, .meaning = "the chips: [{chip, address, role, ...}, ...]", .children = kI2cDeviceOptions, .n_children = std::size(kI2cDeviceOptions)},
    {.key = "baro", .type = OptionType::kTable, .default_toml = "", .meaning = "an optional barometer on the same bus: {chip, address, rate_hz}; pushes BaroSample records", .children = kI2cBaroOptions, .n_children = std::size(kI2cBaroOptions)},
    {.key = "max_retries", .type = OptionType::kInteger, .default_toml = "3", .meaning = "retries of a NACKed or failed transfer (backoff doubles each time)", .min = 0, .max = 10},
    {.key = "retry_backoff_us", .type = OptionType::kFloat, .default_toml = "100.0", .meaning = "first retry delay, microseconds", .min = 0.0, .max = 10000.0},
    {.key = "stale_after_s", .type = OptionType::kFloat, .default_toml = "0.1", .meaning = "a device failing this long is reported stale", .min = 0.001, .max = 10.0},
    {.key = "reprobe_interval_s", .type = OptionType::kFloat, .default_toml = "1.0", .meaning = "how often a stale device is probed again", .min = 0.01, .max = 60.0},
    {.key = "stats_interval_s", .type = OptionType::kFloat, .default_toml = "10.0", .meaning = "how often rate, drift and fault counters are logged (0 = never)", .min = 0.0, .max = 3600.0},
};

}  // namespace insd::imu_io
