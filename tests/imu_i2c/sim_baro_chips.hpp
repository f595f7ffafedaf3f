// Register-level (and, for the MS5611, command-level) models of the supported barometers,
// answering like their datasheets: identity, calibration memory holding a chip's coefficients,
// raw conversion results the test sets (the datasheets' worked examples are given as raw values,
// so the tests give raw values too), and the chips' rules about when data is there.
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include "sim_i2c_bus.hpp"

namespace insd::test {

inline void put_le16(std::uint8_t* p, std::uint16_t v) { p[0] = static_cast<std::uint8_t>(v & 0xFF); p[1] = static_cast<std::uint8_t>(v >> 8); }

// BMP280: chip id 0x58 at 0xD0; trimming at 0x88..0x9F; reset (0xB6 to 0xE0) clears ctrl_meas
// and config and puts 0x80000 ("skipped") in the data registers until a measurement in normal
// mode; data 0xF7..0xFC are 20-bit big-endian, the low nibble of the xlsb unused.
class SimBmp280 final : public SimDevice {
 public:
  // The datasheet's worked example (section 3.12): dig_T1..dig_P9.
  static constexpr std::array<std::int32_t, 12> kExampleTrim = {27504, 26435, -1000, 36477, -10685, 3024,
                                                               2855, 140, -7, 15500, -14600, 6000};
  explicit SimBmp280(const std::array<std::int32_t, 12>& trim = kExampleTrim) {
    regs[0xD0] = 0x58;
    for (std::size_t i = 0; i < trim.size(); ++i) put_le16(&regs[0x88 + 2 * i], static_cast<std::uint16_t>(trim[i] & 0xFFFF));
    clear_data();
  }
  bool normal_mode() const { return (regs[0xF4] & 0x03) == 0x03; }
  // A completed measurement, as raw 20-bit results; ignored outside normal mode (as in sleep).
  void publish(std::int32_t adc_t, std::int32_t adc_p) {
    if (!normal_mode()) return;
    put20(&regs[0xF7], adc_p);
    put20(&regs[0xFA], adc_t);
  }
  void write_reg(std::uint8_t reg, std::uint8_t value) override {
    if (reg == 0xE0) {
      if (value == 0xB6) {
        regs[0xF4] = regs[0xF5] = 0;
        clear_data();
        ++resets;
      }
      return;
    }
    regs[reg] = value;
  }
  int resets = 0;

 private:
  static void put20(std::uint8_t* p, std::int32_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 12);
    p[1] = static_cast<std::uint8_t>(v >> 4);
    p[2] = static_cast<std::uint8_t>((v & 0x0F) << 4);
  }
  void clear_data() {
    put20(&regs[0xF7], 0x80000);
    put20(&regs[0xFA], 0x80000);
  }
};

// BMP388: chip id 0x50 at 0x00; calibration NVM at 0x31..0x45; STATUS drdy_press/drdy_temp
// cleared by reading the data registers; ERR_REG conf_err when the conversion time of OSR does
// not fit the ODR period (datasheet 3.9.2), checked when the power mode is set.
class SimBmp388 final : public SimDevice {
 public:
  // NVM of a real BMP388, with a raw measurement and its compensated result, published as a test
  // vector by the elixir-sensors/bmp3xx project (test/bmp3xx/bmp388/calibration_test.exs).
  static constexpr std::array<std::uint8_t, 21> kExampleNvm = {0x23, 0x6B, 0x58, 0x49, 0xF6, 0x5C, 0xFF, 0xCE, 0xF4, 0x23, 0x00,
                                                              0xEA, 0x63, 0x6E, 0x79, 0xF3, 0xF6, 0xAA, 0x43, 0x12, 0xC4};
  explicit SimBmp388(const std::array<std::uint8_t, 21>& nvm = kExampleNvm) {
    regs[0x00] = 0x50;
    regs[0x03] = 0x10;  // cmd_rdy
    for (std::size_t i = 0; i < nvm.size(); ++i) regs[0x31 + i] = nvm[i];
  }
  bool normal_mode() const { return (regs[0x1B] & 0x30) == 0x30 && (regs[0x1B] & 0x03) == 0x03; }
  void publish(std::uint32_t raw_t, std::uint32_t raw_p) {
    if (!normal_mode() || (regs[0x02] & 0x04)) return;
    put24(&regs[0x04], raw_p);
    put24(&regs[0x07], raw_t);
    regs[0x03] |= 0x60;
  }
  void write_reg(std::uint8_t reg, std::uint8_t value) override {
    if (reg == 0x7E) {
      if (value == 0xB6) {
        for (int r : {0x1B, 0x1C, 0x1D, 0x1F, 0x02}) regs[r] = 0;
        regs[0x1C] = 0x02;  // reset values (datasheet register map)
        ++resets;
      }
      return;
    }
    regs[reg] = value;
    if (reg == 0x1B) check_config();
  }
  void after_block_read(std::uint8_t first, std::size_t n) override {
    if (first <= 0x09 && first + n > 0x04) regs[0x03] &= static_cast<std::uint8_t>(~0x60);
  }
  int resets = 0;

 private:
  static void put24(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 3; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void check_config() {
    const int osr_p = regs[0x1C] & 0x07, osr_t = (regs[0x1C] >> 3) & 0x07;
    const double t_conv_us = 234.0 + 392.0 + 2020.0 * (1 << osr_p) + 163.0 + 2020.0 * (1 << osr_t);
    const double period_us = 5000.0 * (1 << (regs[0x1D] & 0x1F));
    if (t_conv_us > period_us) regs[0x02] |= 0x04;
  }
};

// MS5611: commands only. Reset 0x1E; PROM read 0xA0 + 2i returns word i (big-endian); convert
// D1 0x40..0x48 / D2 0x50..0x58 starts a conversion that takes the datasheet's maximum time for
// its oversampling on `clock_ns`; ADC read 0x00 returns the result once, and 0 when read early,
// twice, or with no conversion started (datasheet). Word 7's CRC nibble is computed here by a
// bitwise polynomial division, written independently of the driver's AN520-style loop.
class SimMs5611 final : public SimDevice {
 public:
  // The datasheet's example coefficients C1..C6.
  static constexpr std::array<std::uint16_t, 6> kExampleC = {40127, 36924, 23317, 23282, 33464, 28312};
  explicit SimMs5611(const std::array<std::uint16_t, 6>& c = kExampleC, std::uint16_t factory = 0x0042, std::uint16_t serial = 0x1230) {
    prom[0] = factory;
    for (std::size_t i = 0; i < 6; ++i) prom[i + 1] = c[i];
    prom[7] = static_cast<std::uint16_t>(serial & 0xFFF0);
    prom[7] = static_cast<std::uint16_t>(prom[7] | crc4(prom));
  }
  // CRC-4, polynomial x^4 + x + 1: the remainder of (the PROM's first 15 bytes, MSB first) * x^4.
  // AN520's loop runs over 16 bytes with word 7's low byte zeroed, but its last byte never
  // reaches the top four bits it keeps, so this long division over 15 bytes is the same CRC.
  static std::uint8_t crc4(const std::array<std::uint16_t, 8>& words) {
    std::uint32_t rem = 0;  // 5-bit window of the division
    auto feed = [&rem](unsigned bit) {
      rem = (rem << 1) | bit;
      if (rem & 0x10) rem ^= 0x13;
    };
    for (int w = 0; w < 8; ++w)
      for (int b = 15; b >= (w == 7 ? 8 : 0); --b) feed((words[static_cast<std::size_t>(w)] >> b) & 1u);
    for (int i = 0; i < 4; ++i) feed(0);
    return static_cast<std::uint8_t>(rem & 0x0F);
  }

  std::function<std::int64_t()> clock_ns = [] { return std::int64_t{0}; };
  std::uint32_t d1 = 9085466, d2 = 8569150;  // the datasheet's example conversions
  std::array<std::uint16_t, 8> prom{};
  int conversions = 0;
  int resets = 0;

  void command(std::uint8_t cmd) override {
    SimDevice::command(cmd);
    if (cmd == 0x1E) { pending_ = kNone; ++resets; return; }
    if ((cmd & 0xF0) == 0x40 || (cmd & 0xF0) == 0x50) {
      const int osr = (cmd & 0x0F) / 2;
      static constexpr std::int64_t kConv_ns[] = {600'000, 1'170'000, 2'280'000, 4'540'000, 9'040'000};
      pending_ = (cmd & 0xF0) == 0x40 ? kD1 : kD2;
      done_ns_ = clock_ns() + kConv_ns[osr > 4 ? 4 : osr];
      ++conversions;
    }
  }
  // read_block(0xA0 + 2i) and read_block(0x00): the sub-address is the command.
  std::pair<std::uint8_t, bool> start(std::uint8_t sub) const override {
    cmd_ = sub;
    return {0, true};
  }
  std::uint8_t read_reg(std::uint8_t index) override {
    if (cmd_ >= 0xA0 && cmd_ <= 0xAE) {
      const std::uint16_t w = prom[(cmd_ - 0xA0) / 2];
      return static_cast<std::uint8_t>(index == 0 ? w >> 8 : w & 0xFF);
    }
    if (cmd_ == 0x00) {
      if (index == 0) latch_adc();
      return static_cast<std::uint8_t>(adc_ >> (8 * (2 - (index > 2 ? 2 : index))));
    }
    return 0;
  }

 private:
  enum Pending { kNone, kD1, kD2 };
  void latch_adc() {
    adc_ = 0;
    if (pending_ != kNone && clock_ns() >= done_ns_) adc_ = pending_ == kD1 ? d1 : d2;
    pending_ = kNone;  // a second read gives 0
  }
  mutable std::uint8_t cmd_ = 0;
  Pending pending_ = kNone;
  std::int64_t done_ns_ = 0;
  std::uint32_t adc_ = 0;
};

}  // namespace insd::test
