// Analog Devices ADXL345 three-axis accelerometer (SparkFun 6DOF Digital board), per the ADXL345
// data sheet rev. E. Register numbers from Table 19 "Register map".
#include "chip_driver.hpp"
#include "chips.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

constexpr std::uint8_t kDevId = 0x00;      // fixed 0xE5
constexpr std::uint8_t kBwRate = 0x2C;     // rate code bits 3:0 (Table 7)
constexpr std::uint8_t kPowerCtl = 0x2D;   // bit 3 Measure
constexpr std::uint8_t kIntEnable = 0x2E;
constexpr std::uint8_t kIntSource = 0x30;  // bit 7 DATA_READY
constexpr std::uint8_t kDataFormat = 0x31; // bit 3 FULL_RES, bits 1:0 range
constexpr std::uint8_t kDataX0 = 0x32;     // X0 X1 Y0 Y1 Z0 Z1, little-endian, auto-increment
// Full resolution keeps 3.9 mg/LSB in every range (Table 1 "Scale factor, full resolution").
constexpr double kG_per_lsb = 0.0039;
constexpr double kRange_g[] = {2.0, 4.0, 8.0, 16.0};
// Output data rates of codes 0x06..0x0F (Table 7); the bandwidth is half the rate.
constexpr double kRate_hz[] = {6.25, 12.5, 25.0, 50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0};
constexpr std::uint8_t kFirstRateCode = 0x06;

class Adxl345 final : public ChipDriver {
 public:
  Adxl345()
      : ChipDriver({.name = "adxl345", .roles = kRoleAccel, .default_address = 0x53, .id_reg = kDevId,
                    .id_read = "DEVID read", .id = 0xE5, .status_reg = kIntSource, .ready_mask = 0x80}) {}

  Status configure_chip(I2cTransport& bus, const ChipSettings& s) override {
    const int range = pick_at_least(s.accel_range_g, kRange_g, 3);
    if (range < 0) return Status::error(fmt::format("{}: adxl345 range {} g exceeds its +-16 g", where(bus, address_), s.accel_range_g));
    // Choose the rate whose half-bandwidth is nearest the asked low-pass, else the asked rate.
    const double want_rate = s.lpf_hz > 0.0 ? 2.0 * s.lpf_hz : (s.rate_hz > 0.0 ? s.rate_hz : 100.0);
    int rate = pick_at_least(want_rate, kRate_hz, 4);
    if (rate < 0) rate = static_cast<int>(std::size(kRate_hz)) - 1;  // 3200 Hz is the fastest
    applied_.accel_range_g = kRange_g[range];
    applied_.rate_hz = kRate_hz[rate];
    applied_.lpf_hz = applied_.rate_hz / 2.0;
    full_scale_lsb_ = static_cast<std::int32_t>(applied_.accel_range_g / kG_per_lsb * 0.999);
    const RegisterWrite writes[] = {
        {kPowerCtl, 0x00},  // standby while changing the format (data sheet, "Power sequencing")
        {kDataFormat, static_cast<std::uint8_t>(0x08 | range)},
        {kBwRate, static_cast<std::uint8_t>(kFirstRateCode + rate)},
        {kIntEnable, 0x80},
        {kPowerCtl, 0x08},
    };
    return write_sequence(bus, address_, name(), writes);
  }

  I2cError read(I2cTransport& bus, ChipReading& out) override {
    std::uint8_t raw[6];
    if (I2cError e = bus.read_block(address_, kDataX0, raw); e != I2cError::kOk) return e;
    out.accel_saturated =
        axes_to_si(raw, le16, full_scale_lsb_, kG_per_lsb * kStandardGravity_m_s2, out.accel_m_s2);
    return I2cError::kOk;
  }

 private:
  std::int32_t full_scale_lsb_ = 4096;
};

}  // namespace

std::unique_ptr<ImuChip> make_adxl345() { return std::make_unique<Adxl345>(); }

}  // namespace insd::imu_io
