// Register-map models of the supported chips, answering like their datasheets: identity
// registers, configuration registers that change the encoding, data registers holding a known
// physical value, data-ready bits set by publish() and cleared the way the chip clears them.
// The scale tables here are typed in from the datasheets independently of the drivers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "insd/records.hpp"
#include "sim_i2c_bus.hpp"

namespace insd::test {

inline constexpr double kG = 9.80665;
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

inline std::int16_t clamp16(double counts, double limit = 32767.0) {
  return static_cast<std::int16_t>(std::lround(std::clamp(counts, -limit - 1.0, limit)));
}
inline void put_be(std::uint8_t* p, std::int16_t v) { p[0] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8); p[1] = static_cast<std::uint8_t>(v & 0xFF); }
inline void put_le(std::uint8_t* p, std::int16_t v) { p[0] = static_cast<std::uint8_t>(v & 0xFF); p[1] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8); }

// ITG-3200: WHO_AM_I 0x68, 14.375 LSB/(deg/s), big-endian data at 0x1D, RAW_DATA_RDY in 0x1A
// cleared by reading INT_STATUS.
class SimItg3200 final : public SimDevice {
 public:
  SimItg3200() { regs[0x00] = 0x68; }
  void publish(const Vec3& rate_rad_s) {
    for (int i = 0; i < 3; ++i) put_be(&regs[0x1D + 2 * i], clamp16(rate_rad_s[i] / kDeg * 14.375));
    regs[0x1A] |= 0x01;
  }
  void after_block_read(std::uint8_t first, std::size_t) override {
    if (first == 0x1A) regs[0x1A] &= static_cast<std::uint8_t>(~0x01);
  }
};

// ADXL345: DEVID 0xE5; FULL_RES keeps 3.9 mg/LSB, otherwise 10 bits over the range; DATA_READY
// (INT_SOURCE bit 7) cleared by reading the data registers. Only measures with POWER_CTL Measure.
class SimAdxl345 final : public SimDevice {
 public:
  SimAdxl345() { regs[0x00] = 0xE5; }
  void publish(const Vec3& accel_m_s2) {
    if (!(regs[0x2D] & 0x08)) return;  // standby: no conversions
    const int range = regs[0x31] & 0x03;
    const double range_g = 2.0 * (1 << range);
    const bool full_res = regs[0x31] & 0x08;
    const double g_per_lsb = full_res ? 0.0039 : range_g * 2.0 / 1024.0;
    const double limit = range_g / g_per_lsb - 1.0;
    for (int i = 0; i < 3; ++i) put_le(&regs[0x32 + 2 * i], clamp16(accel_m_s2[i] / kG / g_per_lsb, limit));
    regs[0x30] |= 0x80;
  }
  void after_block_read(std::uint8_t first, std::size_t) override {
    if (first >= 0x32 && first <= 0x37) regs[0x30] &= 0x7F;
  }
};

// LSM303DLM accelerometer: auto-increment only with the sub-address MSB; 12-bit left-justified
// counts at 1/2/3.9 mg per digit for FS 00/01/11; ZYXDA (0x27 bit 3) cleared by reading data.
class SimLsm303Accel final : public SimDevice {
 public:
  SimLsm303Accel() { regs[0x20] = 0x07; }
  std::pair<std::uint8_t, bool> start(std::uint8_t sub) const override {
    return {static_cast<std::uint8_t>(sub & 0x7F), (sub & 0x80) != 0};
  }
  void publish(const Vec3& accel_m_s2) {
    if ((regs[0x20] & 0xE0) == 0) return;  // power-down
    const int fs = (regs[0x23] >> 4) & 0x03;
    const double mg = fs == 0 ? 1.0 : fs == 1 ? 2.0 : 3.9;
    for (int i = 0; i < 3; ++i) {
      const double digits = std::clamp(accel_m_s2[i] / kG * 1000.0 / mg, -2048.0, 2047.0);
      put_le(&regs[0x28 + 2 * i], static_cast<std::int16_t>(std::lround(digits) * 16));
    }
    regs[0x27] |= 0x08;
  }
  void after_block_read(std::uint8_t first, std::size_t) override {
    if (first >= 0x28 && first <= 0x2D) regs[0x27] &= static_cast<std::uint8_t>(~0x08);
  }
};

// LSM303DLM magnetometer: WHO_AM_I_M 0x3C; gain from CRB_REG_M; data X_H X_L Z_H Z_L Y_H Y_L;
// -4096 when out of range; DRDY (0x09 bit 0) cleared by reading data.
class SimLsm303Mag final : public SimDevice {
 public:
  SimLsm303Mag() { regs[0x0F] = 0x3C; regs[0x01] = 0x20; regs[0x02] = 0x03; }
  void publish(const Vec3& field_uT) {
    if ((regs[0x02] & 0x03) != 0) return;  // not in continuous conversion
    static constexpr double xy[] = {0, 1100, 855, 670, 450, 400, 330, 230};
    static constexpr double z[] = {0, 980, 760, 600, 400, 355, 295, 205};
    const int gn = regs[0x01] >> 5;
    const auto encode = [](double counts) {
      return counts > 2047.0 || counts < -2048.0 ? std::int16_t{-4096} : static_cast<std::int16_t>(std::lround(counts));
    };
    put_be(&regs[0x03], encode(field_uT[0] / 100.0 * xy[gn]));
    put_be(&regs[0x05], encode(field_uT[2] / 100.0 * z[gn]));
    put_be(&regs[0x07], encode(field_uT[1] / 100.0 * xy[gn]));
    regs[0x09] |= 0x01;
  }
  void after_block_read(std::uint8_t first, std::size_t) override {
    if (first >= 0x03 && first <= 0x08) regs[0x09] &= static_cast<std::uint8_t>(~0x01);
  }
};

// MPU-9250: WHO_AM_I 0x71 at 0x75; gyro 131/65.5/32.8/16.4 LSB/(deg/s), accel 16384/8192/4096/2048
// LSB/g; RAW_DATA_RDY (0x3A bit 0) cleared by reading INT_STATUS; BYPASS_EN is INT_PIN_CFG bit 1.
class SimMpu9250 final : public SimDevice {
 public:
  SimMpu9250() { regs[0x75] = 0x71; regs[0x6B] = 0x40; }  // resets asleep
  bool bypass() const { return (regs[0x37] & 0x02) && !(regs[0x6A] & 0x20); }
  void publish(const Vec3& rate_rad_s, const Vec3& accel_m_s2) {
    if (regs[0x6B] & 0x40) return;  // SLEEP
    static constexpr double gyro_lsb[] = {131.0, 65.5, 32.8, 16.4};
    static constexpr double accel_lsb[] = {16384.0, 8192.0, 4096.0, 2048.0};
    const int gfs = (regs[0x1B] >> 3) & 3, afs = (regs[0x1C] >> 3) & 3;
    for (int i = 0; i < 3; ++i) {
      put_be(&regs[0x3B + 2 * i], clamp16(accel_m_s2[i] / kG * accel_lsb[afs]));
      put_be(&regs[0x43 + 2 * i], clamp16(rate_rad_s[i] / kDeg * gyro_lsb[gfs]));
    }
    regs[0x3A] |= 0x01;
  }
  void after_block_read(std::uint8_t first, std::size_t) override {
    if (first == 0x3A) regs[0x3A] &= static_cast<std::uint8_t>(~0x01);
  }
};

// AK8963 behind the MPU-9250: reachable only with the bypass on; WIA 0x48; fuse ROM (ASA at
// 0x10..0x12) readable only in fuse-ROM mode; 0.15 uT/LSB (16-bit) or 0.6 (14-bit) divided by the
// ASA adjustment; little-endian data, ST1 DRDY cleared and ST2 HOFL reported by reading ST2.
class SimAk8963 final : public SimDevice {
 public:
  explicit SimAk8963(const SimMpu9250& host, std::uint8_t asa_x = 176, std::uint8_t asa_y = 128, std::uint8_t asa_z = 100)
      : host_(host), asa_{asa_x, asa_y, asa_z} { regs[0x00] = 0x48; }
  bool reachable() const override { return !dead && host_.bypass(); }
  std::uint8_t read_reg(std::uint8_t reg) override {
    if (reg >= 0x10 && reg <= 0x12) return (regs[0x0A] & 0x0F) == 0x0F ? asa_[reg - 0x10] : 0;
    return regs[reg];
  }
  // field in the AK8963's own axes
  void publish(const Vec3& field_uT) {
    const int mode = regs[0x0A] & 0x0F;
    if (mode != 0x02 && mode != 0x06) return;
    const double ut_per_lsb = (regs[0x0A] & 0x10) ? 0.15 : 0.6;
    const double limit = (regs[0x0A] & 0x10) ? 32760.0 : 8190.0;
    bool overflow = false;
    for (int i = 0; i < 3; ++i) {
      const double adj = (asa_[i] - 128) * 0.5 / 128.0 + 1.0;
      const double counts = field_uT[i] / (ut_per_lsb * adj);
      overflow |= std::fabs(counts) > limit;
      put_le(&regs[0x03 + 2 * i], clamp16(counts, limit));
    }
    regs[0x09] = overflow ? 0x18 : 0x10;
    regs[0x02] |= 0x01;
  }
  void after_block_read(std::uint8_t first, std::size_t n) override {
    if (first <= 0x09 && first + n > 0x09) regs[0x02] &= static_cast<std::uint8_t>(~0x01);
  }
  double adjustment(int axis) const { return (asa_[axis] - 128) * 0.5 / 128.0 + 1.0; }

 private:
  const SimMpu9250& host_;
  std::uint8_t asa_[3];
};

}  // namespace insd::test
