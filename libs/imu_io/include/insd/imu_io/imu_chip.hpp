// One I2C sensor chip: identity probe, configuration, data-ready test and a burst read in SI units.
//
// A source combines several chips (gyro from one, accelerometer from another, magnetometer from a
// third), each behind this interface. Every driver converts to SI with its datasheet's scale
// factors and delivers the source's common chip frame: where two chips of one package disagree on
// axes (the MPU-9250's AK8963), the driver maps them; board-level differences are a per-device
// `axes` option, and the mounting rotation to body FRD is the runtime's job.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "insd/imu_io/i2c_transport.hpp"
#include "insd/plugin.hpp"
#include "insd/records.hpp"

namespace insd::imu_io {

enum ChipRole : std::uint8_t { kRoleGyro = 1u << 0, kRoleAccel = 1u << 1, kRoleMag = 1u << 2 };

struct ChipSettings {
  std::uint8_t address = 0;
  double rate_hz = 0.0;  // output data rate; 0 = the chip's default for its role
  double lpf_hz = 0.0;   // digital low-pass bandwidth; 0 = the widest at or below rate/2
  // Full scales (0 = the chip's default); each chip reads the ones of its roles.
  double gyro_range_dps = 0.0;
  double accel_range_g = 0.0;
  double mag_range_uT = 0.0;
};

struct ChipReading {
  Vec3 gyro_rad_s{};
  Vec3 accel_m_s2{};
  Vec3 mag_uT{};
  bool gyro_saturated = false;
  bool accel_saturated = false;
  bool mag_saturated = false;
};

class ImuChip {
 public:
  virtual ~ImuChip() = default;
  virtual std::string_view name() const = 0;
  virtual std::uint8_t roles() const = 0;  // ChipRole bits this chip can measure
  // Reads the identity register. The error names the bus, the address, the expected and read id.
  virtual Status probe(I2cTransport& bus, std::uint8_t address) = 0;
  // Writes range, output data rate and low-pass filter; may be called again after a re-probe.
  virtual Status configure(I2cTransport& bus, const ChipSettings& settings) = 0;
  // Whether a new sample is waiting (the chip's data-ready status bit).
  virtual I2cError data_ready(I2cTransport& bus, bool& ready) = 0;
  // One burst read of all data registers, converted to SI in the chip frame.
  virtual I2cError read(I2cTransport& bus, ChipReading& out) = 0;
  // What configure() really set (the nearest the chip offers to what was asked).
  virtual ChipSettings applied() const = 0;
};

// "itg3200", "adxl345", "lsm303dlm_accel", "lsm303dlm_mag", "mpu9250", "ak8963"; nullptr if unknown.
std::unique_ptr<ImuChip> make_chip(std::string_view name);
inline constexpr const char* kChipChoices = "itg3200|adxl345|lsm303dlm_accel|lsm303dlm_mag|mpu9250|ak8963";

}  // namespace insd::imu_io
