// Bosch BMP388 barometric pressure sensor, per its datasheet BST-BMP388-DS001 (DS): chip id 0x50
// at 0x00, calibration NVM at 0x31..0x45 (DS 9.1), normal mode at an output data rate of
// 200 / 2^n Hz with the finest oversampling whose conversion fits it (DS 3.9.2: a rate the
// conversion does not fit sets ERR_REG conf_err), data-ready bits in STATUS, floating-point
// compensation (DS 9.2, 9.3).
#include <cmath>

#include "baro_common.hpp"
#include "chip_common.hpp"
#include "insd/imu_io/baro_compensation.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

constexpr std::uint8_t kChipId = 0x00;  // reads 0x50
constexpr std::uint8_t kErrReg = 0x02;  // fatal_err 0, cmd_err 1, conf_err 2
constexpr std::uint8_t kStatus = 0x03;  // cmd_rdy 4, drdy_press 5, drdy_temp 6
constexpr std::uint8_t kData = 0x04;    // press xlsb, lsb, msb, temp xlsb, lsb, msb
constexpr std::uint8_t kPwrCtrl = 0x1B; // press_en 0, temp_en 1, mode 5:4 (11 = normal)
constexpr std::uint8_t kOsr = 0x1C;     // osr_p 2:0, osr_t 5:3 (x1..x32 = 0..5)
constexpr std::uint8_t kOdr = 0x1D;     // odr_sel: 200 / 2^odr_sel Hz
constexpr std::uint8_t kConfig = 0x1F;  // iir_filter 3:1
constexpr std::uint8_t kCmd = 0x7E;     // 0xB6 soft reset
constexpr std::uint8_t kDrdyPress = 1u << 5;
constexpr int kMaxOdrSel = 17;
constexpr int kMaxOsr = 5;

// DS 3.9.2: conversion time, microseconds, both pressure and temperature enabled.
double conversion_us(int osr_p, int osr_t) { return 234.0 + 392.0 + std::ldexp(2020.0, osr_p) + 163.0 + std::ldexp(2020.0, osr_t); }
// Temperature oversampling x1, x2 with pressure x16 and x32 (DS table 9's recommendations).
int osr_t_for(int osr_p) { return osr_p >= 4 ? 1 : 0; }
std::uint32_t raw24_le(const std::uint8_t* p) { return static_cast<std::uint32_t>(p[0] | (p[1] << 8) | (p[2] << 16)); }

class Bmp388 final : public BaroChip {
 public:
  std::string_view name() const override { return "bmp388"; }

  Status probe(I2cTransport& bus, std::uint8_t address) override {
    return expect_id(bus, address, name(), kChipId, 0x50);
  }

  Status configure(I2cTransport& bus, const BaroSettings& s) override {
    address_ = s.address;
    const double wanted_hz = s.rate_hz > 0.0 ? s.rate_hz : 50.0;
    // The output data rate nearest the wanted one (log scale), then the finest oversampling it allows.
    int odr_sel = 0;
    for (int n = 0; n <= kMaxOdrSel; ++n)
      if (std::fabs(std::log(std::ldexp(200.0, -n) / wanted_hz)) < std::fabs(std::log(std::ldexp(200.0, -odr_sel) / wanted_hz))) odr_sel = n;
    const double odr_hz = std::ldexp(200.0, -odr_sel);
    int osr_p = 0;
    for (int o = 0; o <= kMaxOsr; ++o)
      if (conversion_us(o, osr_t_for(o)) <= 1e6 / odr_hz) osr_p = o;

    if (I2cError e = write_reg(bus, address_, kCmd, 0xB6); e != I2cError::kOk)
      return bus_failure(bus, address_, name(), "soft reset", e);
    wait_after_reset();
    std::uint8_t nvm[kBmp388NvmBytes] = {};
    if (I2cError e = bus.read_block(address_, kBmp388NvmFirstReg, nvm); e != I2cError::kOk)
      return bus_failure(bus, address_, name(), "calibration NVM read", e);
    calib_ = bmp388_calib_from_nvm(nvm);
    if (calib_.t1 == 0.0 || calib_.p5 == 0.0)
      return Status::error(fmt::format("{}: bmp388 calibration NVM is blank", where(bus, address_)));
    const RegisterWrite writes[] = {
        {kOsr, static_cast<std::uint8_t>(osr_t_for(osr_p) << 3 | osr_p)},
        {kOdr, static_cast<std::uint8_t>(odr_sel)},
        {kConfig, 0x00},  // IIR filter off: the estimator filters
        {kPwrCtrl, 0x33},  // pressure and temperature on, normal mode
    };
    if (Status st = write_sequence(bus, address_, name(), writes); !st) return st;
    std::uint8_t err = 0;
    if (I2cError e = read_reg(bus, address_, kErrReg, err); e != I2cError::kOk)
      return bus_failure(bus, address_, name(), "ERR_REG read", e);
    if (err & 0x07)
      return Status::error(fmt::format("{}: bmp388 refused its configuration (ERR_REG 0x{:02x}: OSR 0x{:02x}, ODR {} Hz)",
                                       where(bus, address_), err, osr_t_for(osr_p) << 3 | osr_p, odr_hz));
    applied_ = BaroSettings{.address = address_, .rate_hz = odr_hz};
    pacer_.start(odr_hz * 1.1);  // look for data-ready a little before each conversion is due
    return Status::ok();
  }

  I2cError poll(I2cTransport& bus, std::int64_t now_ns, BaroReading& out, bool& fresh) override {
    fresh = false;
    if (!pacer_.due(now_ns)) return I2cError::kOk;
    std::uint8_t status = 0;
    if (I2cError e = bus.read_byte(address_, kStatus, status); e != I2cError::kOk) return e;
    if (!(status & kDrdyPress)) return I2cError::kOk;  // not yet: look again next tick
    std::uint8_t raw[6] = {};
    if (I2cError e = bus.read_block(address_, kData, raw); e != I2cError::kOk) return e;
    pacer_.done(now_ns);
    out = bmp388_compensate(calib_, raw24_le(&raw[3]), raw24_le(&raw[0]));
    fresh = true;
    return I2cError::kOk;
  }

  BaroSettings applied() const override { return applied_; }

 private:
  std::uint8_t address_ = 0;
  Bmp388Calib calib_{};
  BaroSettings applied_{};
  ReadPacer pacer_;
};

}  // namespace

std::unique_ptr<BaroChip> make_bmp388() { return std::make_unique<Bmp388>(); }

}  // namespace insd::imu_io
