// ST LSM303DLM accelerometer + magnetometer (the seed's compass), per the LSM303DLM data sheet
// (Doc ID 018116 rev 1): two I2C devices in one package, the accelerometer at 0x18/0x19 and the
// magnetometer at 0x1E. Both share the package axes, so no axis mapping between them is needed.
#include "chip_driver.hpp"
#include "chips.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

// ---- accelerometer (sec. 9 "Register description", linear acceleration) ----
constexpr std::uint8_t kCtrlReg1A = 0x20;   // PM bits 7:5, DR bits 4:3, Z/Y/X enable bits 2:0
constexpr std::uint8_t kCtrlReg4A = 0x23;   // BDU bit 7, FS bits 5:4
constexpr std::uint8_t kReferenceA = 0x26;  // high-pass reference; inert while the filter is off
constexpr std::uint8_t kStatusRegA = 0x27;  // bit 3 ZYXDA
constexpr std::uint8_t kOutXLA = 0x28;      // X, Y, Z little-endian, 12-bit left-justified
constexpr std::uint8_t kAutoIncrement = 0x80;  // MSB of the sub-address enables auto-increment
constexpr double kAccelRange_g[] = {2.0, 4.0, 8.0};
constexpr std::uint8_t kAccelFsBits[] = {0x00, 0x10, 0x30};  // FS = 00, 01, 11
// Table 3 "Linear acceleration sensitivity" in mg/digit for the 12-bit value.
constexpr double kAccelMgPerDigit[] = {1.0, 2.0, 3.9};
constexpr double kAccelRate_hz[] = {50.0, 100.0, 400.0, 1000.0};
// Low-pass cut-off that goes with each data rate (CTRL_REG1_A data-rate table); not separately settable.
constexpr double kAccelCutoff_hz[] = {37.0, 74.0, 292.0, 780.0};

class Lsm303dlmAccel final : public ChipDriver {
 public:
  Lsm303dlmAccel()
      : ChipDriver({.name = "lsm303dlm_accel", .roles = kRoleAccel, .default_address = 0x18,
                    .status_reg = kStatusRegA, .ready_mask = 0x08}) {}

  // This accelerometer has no identity register (the register map has none for it), so the probe
  // proves a live LSM303-style register file: REFERENCE_A must read back what was written.
  Status probe(I2cTransport& bus, std::uint8_t address) override {
    constexpr std::uint8_t kPattern = 0xA5;
    if (I2cError e = write_reg(bus, address, kReferenceA, kPattern); e != I2cError::kOk)
      return bus_failure(bus, address, name(), "REFERENCE_A write", e);
    std::uint8_t back = 0;
    if (I2cError e = read_reg(bus, address, kReferenceA, back); e != I2cError::kOk)
      return bus_failure(bus, address, name(), "REFERENCE_A read", e);
    if (back != kPattern) return id_mismatch(bus, address, name(), kReferenceA, kPattern, back);
    (void)write_reg(bus, address, kReferenceA, 0x00);
    return Status::ok();
  }

  Status configure_chip(I2cTransport& bus, const ChipSettings& s) override {
    const int range = pick_at_least(s.accel_range_g, kAccelRange_g, 2);
    if (range < 0) return Status::error(fmt::format("{}: lsm303dlm_accel range {} g exceeds its +-8 g", where(bus, address_), s.accel_range_g));
    int rate = pick_at_least(s.rate_hz > 0.0 ? s.rate_hz : 100.0, kAccelRate_hz, 1);
    if (rate < 0) rate = 3;
    applied_.accel_range_g = kAccelRange_g[range];
    applied_.rate_hz = kAccelRate_hz[rate];
    applied_.lpf_hz = kAccelCutoff_hz[rate];
    mg_per_digit_ = kAccelMgPerDigit[range];
    const RegisterWrite writes[] = {
        // normal power mode (PM = 001), the data rate, all three axes on
        {kCtrlReg1A, static_cast<std::uint8_t>(0x20 | (rate << 3) | 0x07)},
        // BDU: the high and low bytes of one axis always come from the same sample
        {kCtrlReg4A, static_cast<std::uint8_t>(0x80 | kAccelFsBits[range])},
    };
    return write_sequence(bus, address_, name(), writes);
  }

  I2cError read(I2cTransport& bus, ChipReading& out) override {
    std::uint8_t raw[6];
    if (I2cError e = bus.read_block(address_, kOutXLA | kAutoIncrement, raw); e != I2cError::kOk) return e;
    const auto left_justified_12_bits = [](const std::uint8_t* p) { return le16(p) / 16; };
    out.accel_saturated = axes_to_si(raw, left_justified_12_bits, 2047,
                                     mg_per_digit_ * 1e-3 * kStandardGravity_m_s2, out.accel_m_s2);
    return I2cError::kOk;
  }

 private:
  double mg_per_digit_ = 1.0;
};

// ---- magnetometer (sec. 10 "Register description", magnetic field) ----
constexpr std::uint8_t kCraRegM = 0x00;   // DO bits 4:2 (data output rate)
constexpr std::uint8_t kCrbRegM = 0x01;   // GN bits 7:5 (gain)
constexpr std::uint8_t kMrRegM = 0x02;    // mode: 00 continuous conversion
constexpr std::uint8_t kOutXHM = 0x03;    // X_H X_L Z_H Z_L Y_H Y_L: note the X, Z, Y order
constexpr std::uint8_t kSrRegM = 0x09;    // bit 0 DRDY
constexpr std::uint8_t kWhoAmIM = 0x0F;   // 0x3C on the DLM (absent on the older DLH)
constexpr double kMagRate_hz[] = {0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0, 220.0};
// GN = 1..7 (Table 3 "Magnetic gain setting"): full scale in gauss, LSB/gauss for X/Y and for Z.
constexpr double kMagRange_uT[] = {130.0, 190.0, 250.0, 400.0, 470.0, 560.0, 810.0};
constexpr double kMagLsbPerGaussXY[] = {1100.0, 855.0, 670.0, 450.0, 400.0, 330.0, 230.0};
constexpr double kMagLsbPerGaussZ[] = {980.0, 760.0, 600.0, 400.0, 355.0, 295.0, 205.0};
constexpr double kUtPerGauss = 100.0;
constexpr std::int16_t kMagOverflow = -4096;  // the data sheet's overflow marker

class Lsm303dlmMag final : public ChipDriver {
 public:
  Lsm303dlmMag()
      : ChipDriver({.name = "lsm303dlm_mag", .roles = kRoleMag, .default_address = 0x1E, .id_reg = kWhoAmIM,
                    .id_read = "WHO_AM_I_M read", .id = 0x3C, .status_reg = kSrRegM, .ready_mask = 0x01}) {}

  Status configure_chip(I2cTransport& bus, const ChipSettings& s) override {
    const int gain = pick_at_least(s.mag_range_uT, kMagRange_uT, 0);  // +-1.3 gauss holds the Earth's field
    if (gain < 0) return Status::error(fmt::format("{}: lsm303dlm_mag range {} uT exceeds its +-810 uT", where(bus, address_), s.mag_range_uT));
    int rate = pick_at_least(s.rate_hz > 0.0 ? s.rate_hz : 75.0, kMagRate_hz, 6);
    if (rate < 0) rate = 7;
    applied_.mag_range_uT = kMagRange_uT[gain];
    applied_.rate_hz = kMagRate_hz[rate];
    applied_.lpf_hz = 0.0;  // no digital filter on this magnetometer
    lsb_per_uT_xy_ = kMagLsbPerGaussXY[gain] / kUtPerGauss;
    lsb_per_uT_z_ = kMagLsbPerGaussZ[gain] / kUtPerGauss;
    const RegisterWrite writes[] = {
        {kCraRegM, static_cast<std::uint8_t>(rate << 2)},
        {kCrbRegM, static_cast<std::uint8_t>((gain + 1) << 5)},
        {kMrRegM, 0x00},
    };
    return write_sequence(bus, address_, name(), writes);
  }

  I2cError read(I2cTransport& bus, ChipReading& out) override {
    std::uint8_t raw[6];
    if (I2cError e = bus.read_block(address_, kOutXHM, raw); e != I2cError::kOk) return e;
    const std::int16_t x = be16(&raw[0]), z = be16(&raw[2]), y = be16(&raw[4]);
    out.mag_saturated = x == kMagOverflow || y == kMagOverflow || z == kMagOverflow;
    out.mag_uT = {x / lsb_per_uT_xy_, y / lsb_per_uT_xy_, z / lsb_per_uT_z_};
    return I2cError::kOk;
  }

 private:
  double lsb_per_uT_xy_ = 11.0;
  double lsb_per_uT_z_ = 9.8;
};

}  // namespace

std::unique_ptr<ImuChip> make_lsm303dlm_accel() { return std::make_unique<Lsm303dlmAccel>(); }
std::unique_ptr<ImuChip> make_lsm303dlm_mag() { return std::make_unique<Lsm303dlmMag>(); }

}  // namespace insd::imu_io
