// Bosch BMP280 digital pressure sensor, per its datasheet BST-BMP280-DS001 (DS): chip id 0x58 at
// 0xD0, trimming parameters at 0x88..0x9F (DS 3.11.2), normal mode with oversampling and standby
// time chosen for the rate (DS 3.6, 3.8), a 6-byte burst read of 0xF7..0xFC (DS 3.9: the burst
// keeps pressure and temperature of one measurement together), 64-bit compensation (DS 8.2).
#include <algorithm>

#include "baro_common.hpp"
#include "chip_common.hpp"
#include "insd/imu_io/baro_compensation.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

constexpr std::uint8_t kChipId = 0xD0;  // reads 0x58
constexpr std::uint8_t kReset = 0xE0;   // 0xB6 resets
constexpr std::uint8_t kCtrlMeas = 0xF4;  // osrs_t 7:5, osrs_p 4:2, mode 1:0 (11 = normal)
constexpr std::uint8_t kConfig = 0xF5;    // t_sb 7:5, filter 4:2
constexpr std::uint8_t kPressMsb = 0xF7;  // press msb, lsb, xlsb(7:4), temp msb, lsb, xlsb(7:4)
constexpr std::int32_t kSkipped = 0x80000;  // a data register's value when nothing was measured
// Pressure oversampling x1..x16 (osrs_p 1..5); temperature x1, x2 with x16 (DS table 7).
constexpr int kPressureOversampling[] = {1, 2, 4, 8, 16};
constexpr double kStandby_ms[] = {0.5, 62.5, 125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0};  // t_sb 0..7

// DS 3.8.1: maximum measurement time.
double measurement_ms(int osrs_t, int osrs_p) { return 1.25 + 2.3 * osrs_t + 2.3 * osrs_p + 0.575; }

std::int32_t raw20(const std::uint8_t* p) { return (p[0] << 12) | (p[1] << 4) | (p[2] >> 4); }

class Bmp280 final : public BaroChip {
 public:
  std::string_view name() const override { return "bmp280"; }

  Status probe(I2cTransport& bus, std::uint8_t address) override {
    return expect_id(bus, address, name(), kChipId, 0x58);
  }

  Status configure(I2cTransport& bus, const BaroSettings& s) override {
    address_ = s.address;
    const double wanted_hz = s.rate_hz > 0.0 ? s.rate_hz : 25.0;
    const double period_ms = 1000.0 / wanted_hz;
    // The finest pressure oversampling whose measurement, plus the shortest standby, fits the period.
    int pick = 0;
    for (int i = 0; i < static_cast<int>(std::size(kPressureOversampling)); ++i)
      if (measurement_ms(osrs_t_for(i), kPressureOversampling[i]) + kStandby_ms[0] <= period_ms) pick = i;
    const double meas_ms = measurement_ms(osrs_t_for(pick), kPressureOversampling[pick]);
    int standby = 0;
    for (int i = 0; i < static_cast<int>(std::size(kStandby_ms)); ++i)
      if (meas_ms + kStandby_ms[i] <= period_ms) standby = i;
    const double chip_hz = 1000.0 / (meas_ms + kStandby_ms[standby]);

    if (I2cError e = write_reg(bus, address_, kReset, 0xB6); e != I2cError::kOk)
      return bus_failure(bus, address_, name(), "soft reset", e);
    wait_after_reset();
    std::uint8_t trim[kBmp280TrimBytes] = {};
    if (I2cError e = bus.read_block(address_, kBmp280TrimFirstReg, trim); e != I2cError::kOk)
      return bus_failure(bus, address_, name(), "trimming parameter read", e);
    trim_ = bmp280_trim_from_registers(trim);
    if (trim_.t1 == 0 || trim_.p1 == 0)
      return Status::error(fmt::format("{}: bmp280 trimming parameters are blank (dig_T1 = {}, dig_P1 = {})",
                                       where(bus, address_), trim_.t1, trim_.p1));
    const int osrs_p_code = pick + 1, osrs_t_code = osrs_t_for(pick);  // codes 1..5 are x1..x16
    // config before ctrl_meas: the datasheet warns that config writes in normal mode may be ignored.
    const RegisterWrite writes[] = {
        {kConfig, static_cast<std::uint8_t>(standby << 5)},  // IIR filter off: the estimator filters
        {kCtrlMeas, static_cast<std::uint8_t>(osrs_t_code << 5 | osrs_p_code << 2 | 0x03)},
    };
    if (Status st = write_sequence(bus, address_, name(), writes); !st) return st;
    applied_ = BaroSettings{.address = address_, .rate_hz = std::min(wanted_hz, chip_hz)};
    pacer_.start(applied_.rate_hz);
    return Status::ok();
  }

  I2cError poll(I2cTransport& bus, std::int64_t now_ns, BaroReading& out, bool& fresh) override {
    fresh = false;
    if (!pacer_.due(now_ns)) return I2cError::kOk;
    std::uint8_t raw[6] = {};
    if (I2cError e = bus.read_block(address_, kPressMsb, raw); e != I2cError::kOk) return e;
    pacer_.done(now_ns);
    const std::int32_t adc_p = raw20(&raw[0]), adc_t = raw20(&raw[3]);
    if (adc_p == kSkipped || adc_t == kSkipped) return I2cError::kOk;  // no measurement yet (just reset)
    const Bmp280Result r = bmp280_compensate(trim_, adc_t, adc_p);
    out.temperature_degc = r.temperature_cdegc / 100.0;
    out.pressure_pa = r.pressure_q24_8 / 256.0;
    fresh = r.pressure_q24_8 != 0;
    return I2cError::kOk;
  }

  BaroSettings applied() const override { return applied_; }

 private:
  static int osrs_t_for(int pressure_pick) { return kPressureOversampling[pressure_pick] == 16 ? 2 : 1; }

  std::uint8_t address_ = 0;
  Bmp280Trim trim_{};
  BaroSettings applied_{};
  ReadPacer pacer_;
};

}  // namespace

std::unique_ptr<BaroChip> make_bmp280() { return std::make_unique<Bmp280>(); }

}  // namespace insd::imu_io
