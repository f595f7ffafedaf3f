// MEAS / TE Connectivity MS5611-01BA03 barometric pressure sensor, per its datasheet (DS) and
// application note AN520 (PROM CRC). The chip has no registers: it takes commands (reset 0x1E,
// PROM read 0xA0 + 2i, convert D1 0x40.. / D2 0x50.. by oversampling, ADC read 0x00) and converts
// one quantity at a time, so each reading is a small state machine across polls: convert D1,
// wait the conversion time, read it, convert D2, wait, read, compensate. An ADC read before the
// conversion ended, or a second one, returns 0 (DS): the cycle starts again.
#include <algorithm>

#include "baro_common.hpp"
#include "chip_common.hpp"
#include "insd/imu_io/baro_compensation.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

constexpr std::uint8_t kReset = 0x1E;
constexpr std::uint8_t kConvertD1 = 0x40;  // + 2 * oversampling index
constexpr std::uint8_t kConvertD2 = 0x50;
constexpr std::uint8_t kAdcRead = 0x00;
constexpr std::uint8_t kPromRead = 0xA0;  // + 2 * word
// Oversampling 256, 512, 1024, 2048, 4096 and the maximum conversion time of each (DS table).
constexpr std::int64_t kConversion_ns[] = {600'000, 1'170'000, 2'280'000, 4'540'000, 9'040'000};

class Ms5611 final : public BaroChip {
 public:
  std::string_view name() const override { return "ms5611"; }

  // No identity register: a reset, then a PROM whose CRC-4 checks, is the MS5611's identity.
  Status probe(I2cTransport& bus, std::uint8_t address) override {
    address_ = address;
    if (I2cError e = bus.write_command(address, kReset); e != I2cError::kOk)
      return bus_failure(bus, address, name(), "reset", e);
    wait_after_reset();
    for (std::size_t i = 0; i < prom_.size(); ++i) {
      std::uint8_t w[2] = {};
      if (I2cError e = bus.read_block(address, static_cast<std::uint8_t>(kPromRead + 2 * i), w); e != I2cError::kOk)
        return bus_failure(bus, address, name(), fmt::format("PROM word {} read", i), e);
      prom_[i] = static_cast<std::uint16_t>(w[0] << 8 | w[1]);
    }
    const bool blank = std::all_of(prom_.begin() + 1, prom_.begin() + 7, [](std::uint16_t c) { return c == 0 || c == 0xFFFF; });
    const std::uint8_t crc = ms5611_crc4(prom_);
    if (blank || crc != (prom_[7] & 0x0F))
      return Status::error(fmt::format("{}: no ms5611 there: PROM CRC-4 is 0x{:x}, word 7 says 0x{:x}{}",
                                       where(bus, address), crc, prom_[7] & 0x0F, blank ? " (coefficients blank)" : ""));
    return Status::ok();
  }

  Status configure(I2cTransport& bus, const BaroSettings& s) override {
    if (s.address != address_ || prom_[1] == 0)
      if (Status st = probe(bus, s.address); !st) return st;
    const double wanted_hz = s.rate_hz > 0.0 ? s.rate_hz : 50.0;
    const auto period_ns = static_cast<std::int64_t>(1e9 / wanted_hz);
    // The finest oversampling whose two conversions fit the period.
    osr_ = 0;
    for (int i = 0; i < static_cast<int>(std::size(kConversion_ns)); ++i)
      if (2 * kConversion_ns[i] <= period_ns) osr_ = i;
    applied_ = BaroSettings{.address = address_, .rate_hz = std::min(wanted_hz, 1e9 / (2.0 * static_cast<double>(kConversion_ns[osr_])))};
    pacer_.start(applied_.rate_hz);
    state_ = State::kIdle;
    return Status::ok();
  }

  I2cError poll(I2cTransport& bus, std::int64_t now_ns, BaroReading& out, bool& fresh) override {
    fresh = false;
    switch (state_) {
      case State::kIdle:
        if (!pacer_.due(now_ns)) return I2cError::kOk;
        return start(bus, kConvertD1, now_ns, State::kPressure);
      case State::kPressure: {
        if (now_ns - started_ns_ < kConversion_ns[osr_]) return I2cError::kOk;
        std::uint32_t d1 = 0;
        if (I2cError e = read_adc(bus, d1); e != I2cError::kOk) return e;
        if (d1 == 0) return restart();
        d1_ = d1;
        return start(bus, kConvertD2, now_ns, State::kTemperature);
      }
      case State::kTemperature: {
        if (now_ns - started_ns_ < kConversion_ns[osr_]) return I2cError::kOk;
        std::uint32_t d2 = 0;
        if (I2cError e = read_adc(bus, d2); e != I2cError::kOk) return e;
        if (d2 == 0) return restart();
        const Ms5611Result r = ms5611_compensate(prom_, d1_, d2);
        out.pressure_pa = r.pressure_pa;
        out.temperature_degc = r.temperature_cdegc / 100.0;
        fresh = true;
        state_ = State::kIdle;
        return I2cError::kOk;
      }
    }
    return I2cError::kOk;
  }

  BaroSettings applied() const override { return applied_; }

 private:
  enum class State : std::uint8_t { kIdle, kPressure, kTemperature };

  I2cError start(I2cTransport& bus, std::uint8_t convert, std::int64_t now_ns, State next) {
    if (I2cError e = bus.write_command(address_, static_cast<std::uint8_t>(convert + 2 * osr_)); e != I2cError::kOk) return e;
    if (next == State::kPressure) pacer_.done(now_ns);
    started_ns_ = now_ns;
    state_ = next;
    return I2cError::kOk;
  }
  I2cError read_adc(I2cTransport& bus, std::uint32_t& value) {
    std::uint8_t raw[3] = {};
    if (I2cError e = bus.read_block(address_, kAdcRead, raw); e != I2cError::kOk) return e;
    value = static_cast<std::uint32_t>(raw[0] << 16 | raw[1] << 8 | raw[2]);
    return I2cError::kOk;
  }
  I2cError restart() {
    state_ = State::kIdle;
    return I2cError::kOk;
  }

  std::uint8_t address_ = 0;
  Ms5611Prom prom_{};
  int osr_ = 0;
  BaroSettings applied_{};
  ReadPacer pacer_;
  State state_ = State::kIdle;
  std::int64_t started_ns_ = 0;
  std::uint32_t d1_ = 0;
};

}  // namespace

std::unique_ptr<BaroChip> make_ms5611() { return std::make_unique<Ms5611>(); }

}  // namespace insd::imu_io
