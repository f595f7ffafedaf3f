// One I2C barometer: identity probe, calibration read-out, conversions paced by the chip itself.
//
// A barometer differs from the inertial chips (imu_chip.hpp) in two ways: its raw counts mean
// nothing without the chip's own factory calibration (trimming / NVM / PROM coefficients read
// once at configure), and some parts (MS5611) convert only on command, one quantity at a time.
// So the driver owns its pacing: the source calls poll() every IMU tick and the driver decides,
// from the time it is given, whether to read, start a conversion or do nothing. poll() never
// sleeps, and does at most two transfers, so it cannot stretch an IMU tick.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "insd/imu_io/i2c_transport.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {

struct BaroSettings {
  std::uint8_t address = 0;
  double rate_hz = 0.0;  // wanted output rate; 0 = the chip's default
};

struct BaroReading {
  double pressure_pa = kNaN;
  double temperature_degc = kNaN;
};

class BaroChip {
 public:
  virtual ~BaroChip() = default;
  virtual std::string_view name() const = 0;
  // Checks the chip is there and is this chip (identity register, or the PROM's CRC). The error
  // names the bus, the address and what was read.
  virtual Status probe(I2cTransport& bus, std::uint8_t address) = 0;
  // Reads the calibration coefficients and starts measuring at the nearest rate the chip offers.
  virtual Status configure(I2cTransport& bus, const BaroSettings& settings) = 0;
  // Called often (every IMU tick) with CLOCK_MONOTONIC now_ns; `fresh` is true when `out` holds a
  // new compensated reading. An error leaves the driver ready to be polled again.
  virtual I2cError poll(I2cTransport& bus, std::int64_t now_ns, BaroReading& out, bool& fresh) = 0;
  virtual BaroSettings applied() const = 0;
};

// "bmp280", "bmp388", "ms5611"; nullptr if unknown.
std::unique_ptr<BaroChip> make_baro_chip(std::string_view name);
inline constexpr const char* kBaroChipChoices = "bmp280|bmp388|ms5611";

}  // namespace insd::imu_io
