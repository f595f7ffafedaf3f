// The barometers' compensation formulas, from each datasheet, as pure functions of the chip's
// calibration coefficients and raw conversion results (public so the tests check each one
// against its datasheet's worked example without a bus).
//
// - BMP280 (Bosch BST-BMP280-DS001, sections 3.11.3 and 8.2): trimming parameters dig_T1..dig_P9
//   (registers 0x88..0x9F, little-endian), 32-bit integer temperature, 64-bit integer pressure.
// - BMP388 (Bosch BST-BMP388-DS001, section 9 / appendix): NVM coefficients NVM_PAR_T1..P11
//   (registers 0x31..0x45) scaled to floating point as the datasheet's table says, then the
//   floating-point polynomial.
// - MS5611-01BA03 (MEAS / TE datasheet): PROM words C1..C6, D1 (pressure) and D2 (temperature)
//   conversions, first-order compensation plus the second-order one below 20 degC; PROM CRC-4 as
//   in application note AN520.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "insd/imu_io/baro_chip.hpp"

namespace insd::imu_io {

struct Bmp280Trim {
  std::uint16_t t1 = 0;
  std::int16_t t2 = 0, t3 = 0;
  std::uint16_t p1 = 0;
  std::int16_t p2 = 0, p3 = 0, p4 = 0, p5 = 0, p6 = 0, p7 = 0, p8 = 0, p9 = 0;
};
inline constexpr std::uint8_t kBmp280TrimFirstReg = 0x88;
inline constexpr std::size_t kBmp280TrimBytes = 24;
Bmp280Trim bmp280_trim_from_registers(std::span<const std::uint8_t, kBmp280TrimBytes> regs);

struct Bmp280Result {
  std::int32_t t_fine = 0;             // the datasheet's fine temperature, carried into pressure
  std::int32_t temperature_cdegc = 0;  // 0.01 degC
  std::uint32_t pressure_q24_8 = 0;    // Pa in Q24.8 (divide by 256); 0 when the trim is invalid
};
// adc_t, adc_p: the 20-bit raw results.
Bmp280Result bmp280_compensate(const Bmp280Trim& trim, std::int32_t adc_t, std::int32_t adc_p);

struct Bmp388Calib {  // the datasheet's PAR_* values: NVM integers already scaled
  double t1 = 0, t2 = 0, t3 = 0;
  double p1 = 0, p2 = 0, p3 = 0, p4 = 0, p5 = 0, p6 = 0, p7 = 0, p8 = 0, p9 = 0, p10 = 0, p11 = 0;
};
inline constexpr std::uint8_t kBmp388NvmFirstReg = 0x31;
inline constexpr std::size_t kBmp388NvmBytes = 21;
Bmp388Calib bmp388_calib_from_nvm(std::span<const std::uint8_t, kBmp388NvmBytes> nvm);
// raw_t, raw_p: the 24-bit raw results.
BaroReading bmp388_compensate(const Bmp388Calib& c, std::uint32_t raw_t, std::uint32_t raw_p);

using Ms5611Prom = std::array<std::uint16_t, 8>;  // word 0 factory data, C1..C6, word 7 serial+CRC
// The CRC-4 of the PROM (AN520): compare with the low four bits of word 7.
std::uint8_t ms5611_crc4(const Ms5611Prom& prom);
struct Ms5611Result {
  std::int32_t temperature_cdegc = 0;  // TEMP, 0.01 degC
  std::int32_t pressure_pa = 0;        // P, Pa (the datasheet's 0.01 mbar)
};
// d1, d2: the 24-bit pressure and temperature conversions.
Ms5611Result ms5611_compensate(const Ms5611Prom& prom, std::uint32_t d1, std::uint32_t d2);

}  // namespace insd::imu_io
