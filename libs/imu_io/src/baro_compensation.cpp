#include "insd/imu_io/baro_compensation.hpp"

#include <cmath>

namespace insd::imu_io {
namespace {

std::uint16_t u16_le(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::int16_t s16_le(const std::uint8_t* p) { return static_cast<std::int16_t>(u16_le(p)); }
std::int8_t s8(std::uint8_t b) { return static_cast<std::int8_t>(b); }

// The datasheets write "x << n" on signed values; a product by 2^n says the same without the
// shift of a negative number.
constexpr std::int64_t pow2(int n) { return std::int64_t{1} << n; }

}  // namespace

// ---------------------------------------------------------------------------------------------
// BMP280

Bmp280Trim bmp280_trim_from_registers(std::span<const std::uint8_t, kBmp280TrimBytes> r) {
  Bmp280Trim t;
  t.t1 = u16_le(&r[0]);
  t.t2 = s16_le(&r[2]);
  t.t3 = s16_le(&r[4]);
  t.p1 = u16_le(&r[6]);
  std::int16_t* p[] = {&t.p2, &t.p3, &t.p4, &t.p5, &t.p6, &t.p7, &t.p8, &t.p9};
  for (std::size_t i = 0; i < std::size(p); ++i) *p[i] = s16_le(&r[8 + 2 * i]);
  return t;
}

Bmp280Result bmp280_compensate(const Bmp280Trim& k, std::int32_t adc_t, std::int32_t adc_p) {
  Bmp280Result out;
  // Temperature (datasheet 3.11.3): t_fine in 1/5120 degC steps. The datasheet computes in 32
  // bits; 64 gives the same digits and cannot overflow on a corrupt trim.
  const std::int64_t t1 = k.t1, t2 = k.t2, t3 = k.t3;
  const std::int64_t a = ((adc_t >> 3) - t1 * 2) * t2 >> 11;
  const std::int64_t d = (adc_t >> 4) - t1;
  const std::int64_t b = ((d * d) >> 12) * t3 >> 14;
  out.t_fine = static_cast<std::int32_t>(a + b);
  out.temperature_cdegc = (out.t_fine * 5 + 128) >> 8;

  // Pressure (64-bit integer version): Pa in Q24.8.
  std::int64_t v1 = std::int64_t{out.t_fine} - 128000;
  std::int64_t v2 = v1 * v1 * k.p6 + v1 * k.p5 * pow2(17) + std::int64_t{k.p4} * pow2(35);
  v1 = ((v1 * v1 * k.p3) >> 8) + v1 * k.p2 * pow2(12);
  v1 = (pow2(47) + v1) * k.p1 >> 33;
  if (v1 == 0) return out;  // dig_P1 = 0: an erased trim; avoids the division by zero
  std::int64_t p = 1048576 - std::int64_t{adc_p};
  p = (p * pow2(31) - v2) * 3125 / v1;
  const std::int64_t q = p >> 13;
  v1 = (std::int64_t{k.p9} * q * q) >> 25;
  v2 = (std::int64_t{k.p8} * p) >> 19;
  p = ((p + v1 + v2) >> 8) + std::int64_t{k.p7} * pow2(4);
  out.pressure_q24_8 = static_cast<std::uint32_t>(p);
  return out;
}

// ---------------------------------------------------------------------------------------------
// BMP388

Bmp388Calib bmp388_calib_from_nvm(std::span<const std::uint8_t, kBmp388NvmBytes> n) {
  // NVM layout and the scale of each coefficient: datasheet section 9.1 (the "PAR_x = NVM_PAR_x /
  // 2^k" table; the 2^14 offsets of P1 and P2 are the datasheet's).
  Bmp388Calib c;
  c.t1 = std::ldexp(u16_le(&n[0]), 8);
  c.t2 = std::ldexp(u16_le(&n[2]), -30);
  c.t3 = std::ldexp(s8(n[4]), -48);
  c.p1 = std::ldexp(s16_le(&n[5]) - 16384, -20);
  c.p2 = std::ldexp(s16_le(&n[7]) - 16384, -29);
  c.p3 = std::ldexp(s8(n[9]), -32);
  c.p4 = std::ldexp(s8(n[10]), -37);
  c.p5 = std::ldexp(u16_le(&n[11]), 3);
  c.p6 = std::ldexp(u16_le(&n[13]), -6);
  c.p7 = std::ldexp(s8(n[15]), -8);
  c.p8 = std::ldexp(s8(n[16]), -15);
  c.p9 = std::ldexp(s16_le(&n[17]), -48);
  c.p10 = std::ldexp(s8(n[19]), -48);
  c.p11 = std::ldexp(s8(n[20]), -65);
  return c;
}

BaroReading bmp388_compensate(const Bmp388Calib& c, std::uint32_t raw_t, std::uint32_t raw_p) {
  // Temperature: t_lin is in degC.
  const double dt = static_cast<double>(raw_t) - c.t1;
  const double t = dt * c.t2 + dt * dt * c.t3;
  // Pressure: an offset and a sensitivity, each cubic in temperature, plus the square and cube of
  // the raw pressure.
  const double up = static_cast<double>(raw_p);
  const double offset = c.p5 + c.p6 * t + c.p7 * t * t + c.p8 * t * t * t;
  const double sensitivity = c.p1 + c.p2 * t + c.p3 * t * t + c.p4 * t * t * t;
  const double nonlinear = up * up * (c.p9 + c.p10 * t) + up * up * up * c.p11;
  return BaroReading{.pressure_pa = offset + up * sensitivity + nonlinear, .temperature_degc = t};
}

// ---------------------------------------------------------------------------------------------
// MS5611

std::uint8_t ms5611_crc4(const Ms5611Prom& prom) {
  // AN520: a 16-bit remainder over the 16 PROM bytes, the CRC nibble itself counted as zero,
  // polynomial x^4 + x + 1 (0x3000 once aligned to the top of the register).
  std::uint32_t rem = 0;
  for (std::size_t i = 0; i < 16; ++i) {
    std::uint16_t word = prom[i / 2];
    if (i / 2 == 7) word &= 0xFF00;
    rem ^= (i % 2 == 0) ? (word >> 8) : (word & 0x00FF);
    for (int bit = 0; bit < 8; ++bit) rem = (rem & 0x8000) ? ((rem << 1) ^ 0x3000) : (rem << 1);
  }
  return static_cast<std::uint8_t>((rem >> 12) & 0x0F);
}

Ms5611Result ms5611_compensate(const Ms5611Prom& prom, std::uint32_t d1, std::uint32_t d2) {
  const std::int64_t c1 = prom[1], c2 = prom[2], c3 = prom[3], c4 = prom[4], c5 = prom[5], c6 = prom[6];
  // First order (datasheet "Pressure and temperature calculation").
  const std::int64_t dt = std::int64_t{d2} - c5 * pow2(8);
  std::int64_t temp = 2000 + ((dt * c6) >> 23);
  std::int64_t off = c2 * pow2(16) + ((c4 * dt) >> 7);
  std::int64_t sens = c1 * pow2(15) + ((c3 * dt) >> 8);
  // Second order, below 20 degC (and more below -15 degC).
  if (temp < 2000) {
    const std::int64_t t2 = (dt * dt) >> 31;
    const std::int64_t cold = temp - 2000;
    std::int64_t off2 = 5 * cold * cold / 2;
    std::int64_t sens2 = 5 * cold * cold / 4;
    if (temp < -1500) {
      const std::int64_t very_cold = temp + 1500;
      off2 += 7 * very_cold * very_cold;
      sens2 += 11 * very_cold * very_cold / 2;
    }
    temp -= t2;
    off -= off2;
    sens -= sens2;
  }
  const std::int64_t p = (((std::int64_t{d1} * sens) >> 21) - off) >> 15;
  return Ms5611Result{.temperature_cdegc = static_cast<std::int32_t>(temp), .pressure_pa = static_cast<std::int32_t>(p)};
}

}  // namespace insd::imu_io
