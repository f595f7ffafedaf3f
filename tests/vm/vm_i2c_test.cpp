// imu_i2c's kernel layer against a real i2c-dev: /dev/i2c-0 of i2c-stub in the test VM
// (tests/vm/README.md), loaded with chip_addr=0x68,0x0c,0x76,0x77,0x75 (the MPU-9250, its AK8963,
// a BMP280, a BMP388 and an MS5611). The stub's registers are preloaded with i2cset the way the
// chips would hold them; the driver code is the plugin's own (LinuxI2cTransport in SMBus mode,
// the chip drivers, I2cImuSampler).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "insd/imu_io/baro_compensation.hpp"
#include "insd/imu_io/i2c_sampler.hpp"
#include "insd/imu_io/linux_i2c.hpp"
#include "insd/imu_io/monotonic_clock.hpp"
#include "vm_bus.hpp"

namespace insd::imu_io {
namespace {

constexpr std::uint8_t kMpu = 0x68, kAk = 0x0c, kAbsent = 0x69;
// On a board the MS5611 answers at 0x76/0x77 like the Bosch parts; the stub serves any address.
constexpr std::uint8_t kBmp280 = 0x76, kBmp388 = 0x77, kMs5611 = 0x75;
constexpr double kG_m_s2 = 9.80665;
constexpr double kPi = 3.14159265358979323846;

void set_reg(std::uint8_t address, std::uint8_t reg, std::uint8_t value) {
  char cmd[96];
  std::snprintf(cmd, sizeof cmd, "i2cset -y 0 0x%02x 0x%02x 0x%02x", address, reg, value);
  ASSERT_EQ(vmtest::run(cmd), 0) << cmd;
}

int get_reg(std::uint8_t address, std::uint8_t reg) {
  char cmd[96];
  std::snprintf(cmd, sizeof cmd, "i2cget -y 0 0x%02x 0x%02x", address, reg);
  const std::string out = vmtest::output_of(cmd);
  return out.empty() ? -1 : static_cast<int>(std::strtol(out.c_str(), nullptr, 16));
}

// A big-endian (MPU) or little-endian (AK8963) 16-bit register pair.
void set_be16(std::uint8_t address, std::uint8_t reg, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  set_reg(address, reg, static_cast<std::uint8_t>(u >> 8));
  set_reg(address, static_cast<std::uint8_t>(reg + 1), static_cast<std::uint8_t>(u & 0xff));
}
void set_le16(std::uint8_t address, std::uint8_t reg, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  set_reg(address, reg, static_cast<std::uint8_t>(u & 0xff));
  set_reg(address, static_cast<std::uint8_t>(reg + 1), static_cast<std::uint8_t>(u >> 8));
}

DeviceSpec mpu9250_at(std::uint8_t address) {
  DeviceSpec d;
  d.chip = "mpu9250";
  d.roles = kRoleGyro | kRoleAccel;
  d.settings.address = address;
  d.settings.rate_hz = 100.0;
  d.settings.gyro_range_dps = 500.0;  // FS_SEL 1: 65.5 LSB/(deg/s)
  d.settings.accel_range_g = 8.0;     // AFS_SEL 2: 4096 LSB/g
  return d;
}

DeviceSpec ak8963() {
  DeviceSpec d;
  d.chip = "ak8963";
  d.roles = kRoleMag;
  d.settings.address = kAk;
  return d;
}

class VmI2c : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(bus_.open(vmtest::kI2cBus, I2cMode::kSmbus, error)) << error;
    // What a powered MPU-9250 holds: its identity, data ready, and one sample.
    set_reg(kMpu, 0x75, 0x71);        // WHO_AM_I
    set_reg(kMpu, 0x3a, 0x01);        // INT_STATUS: RAW_DATA_RDY_INT
    set_be16(kMpu, 0x3b, 4096);       // ACCEL_XOUT: +1 g at +-8 g
    set_be16(kMpu, 0x3d, -2048);      // ACCEL_YOUT: -0.5 g
    set_be16(kMpu, 0x3f, -4096);      // ACCEL_ZOUT: -1 g
    set_be16(kMpu, 0x41, 0);          // TEMP_OUT
    set_be16(kMpu, 0x43, 655);        // GYRO_XOUT: +10 deg/s at +-500 deg/s
    set_be16(kMpu, 0x45, -1310);      // GYRO_YOUT: -20 deg/s
    set_be16(kMpu, 0x47, 131);        // GYRO_ZOUT: +2 deg/s
    // The AK8963: identity, data ready, fuse ROM ASA = 128 (adjustment 1.0), one sample.
    set_reg(kAk, 0x00, 0x48);         // WIA
    set_reg(kAk, 0x02, 0x01);         // ST1: DRDY
    for (std::uint8_t r = 0x10; r <= 0x12; ++r) set_reg(kAk, r, 128);
    set_le16(kAk, 0x03, 100);         // HX: 15 uT at 0.15 uT/LSB
    set_le16(kAk, 0x05, -200);        // HY: -30 uT
    set_le16(kAk, 0x07, 300);         // HZ: 45 uT
    set_reg(kAk, 0x09, 0x00);         // ST2: no overflow
  }

  LinuxI2cTransport bus_;
  I2cImuSampler sampler_;
  SamplerTiming timing_;
};

TEST_F(VmI2c, Mpu9250IsProbedConfiguredAndReadInSiUnits) {
  const Status s = sampler_.open(bus_, {mpu9250_at(kMpu)}, timing_);
  ASSERT_TRUE(s) << s.message();
  // The configuration really reached the chip's registers.
  EXPECT_EQ(get_reg(kMpu, 0x6b), 0x01);  // PWR_MGMT_1: awake, PLL clock
  EXPECT_EQ(get_reg(kMpu, 0x1b), 1 << 3);  // GYRO_CONFIG: +-500 deg/s
  EXPECT_EQ(get_reg(kMpu, 0x1c), 2 << 3);  // ACCEL_CONFIG: +-8 g
  EXPECT_EQ(get_reg(kMpu, 0x19), 9);     // SMPLRT_DIV: 1 kHz / (1 + 9) = 100 Hz
  EXPECT_EQ(get_reg(kMpu, 0x37), 0x02);  // INT_PIN_CFG: bypass on for the AK8963
  EXPECT_DOUBLE_EQ(sampler_.applied(0).rate_hz, 100.0);

  const I2cImuSampler::Output out = sampler_.tick(monotonic_now_ns() + 10'000'000);
  ASSERT_TRUE(out.has_imu) << "no sample; not ready " << sampler_.stats().not_ready << ", failures " << sampler_.stats().failures;
  const double rad_per_deg = kPi / 180.0;
  EXPECT_NEAR(out.imu.accel_m_s2[0], 1.0 * kG_m_s2, 1e-9);
  EXPECT_NEAR(out.imu.accel_m_s2[1], -0.5 * kG_m_s2, 1e-9);
  EXPECT_NEAR(out.imu.accel_m_s2[2], -1.0 * kG_m_s2, 1e-9);
  EXPECT_NEAR(out.imu.gyro_rad_s[0], 10.0 * rad_per_deg, 1e-9);
  EXPECT_NEAR(out.imu.gyro_rad_s[1], -20.0 * rad_per_deg, 1e-9);
  EXPECT_NEAR(out.imu.gyro_rad_s[2], 2.0 * rad_per_deg, 1e-9);
  EXPECT_EQ(out.imu.flags & (kImuGyroSaturated | kImuAccelSaturated), 0);
  EXPECT_EQ(sampler_.stats().failures, 0u);
}

TEST_F(VmI2c, Ak8963BehindTheBypassGivesFieldInTheMpuAxes) {
  const Status s = sampler_.open(bus_, {mpu9250_at(kMpu), ak8963()}, timing_);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(get_reg(kAk, 0x0a), 0x16);  // CNTL1: 16-bit output, continuous mode 2 (100 Hz)
  const I2cImuSampler::Output out = sampler_.tick(monotonic_now_ns() + 10'000'000);
  ASSERT_TRUE(out.has_mag);
  // PS sec. 9.1: mag X = MPU Y, mag Y = MPU X, mag Z = -MPU Z.
  EXPECT_NEAR(out.mag.mag_uT[0], -30.0, 1e-9);
  EXPECT_NEAR(out.mag.mag_uT[1], 15.0, 1e-9);
  EXPECT_NEAR(out.mag.mag_uT[2], -45.0, 1e-9);
}

TEST_F(VmI2c, WrongWhoAmIStopsWithBusAddressAndBothIds) {
  set_reg(kMpu, 0x75, 0x70);  // some other chip answers at 0x68
  const Status s = sampler_.open(bus_, {mpu9250_at(kMpu)}, timing_);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("/dev/i2c-0 address 0x68"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("register 0x75 reads 0x70, expected 0x71"), std::string::npos) << s.message();
}

// i2c-stub answers an address it does not serve with ENODEV, where real adapters say ENXIO or
// EREMOTEIO (kernel Documentation/i2c/fault-codes.rst); LinuxI2cTransport maps all three to a
// missing acknowledge.
TEST_F(VmI2c, AbsentAddressFailsTheProbeNamingAddressAndStep) {
  std::uint8_t id = 0;
  const I2cError e = bus_.read_byte(kAbsent, 0x75, id);
  EXPECT_EQ(e, I2cError::kNack) << to_string(e);
  const Status s = sampler_.open(bus_, {mpu9250_at(kAbsent)}, timing_);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("/dev/i2c-0 address 0x69"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("WHO_AM_I read failed: " + std::string(to_string(e))), std::string::npos) << s.message();
  // The chip that is there still answers on the same open bus afterwards.
  EXPECT_EQ(bus_.read_byte(kMpu, 0x75, id), I2cError::kOk);
  EXPECT_EQ(id, 0x71);
}

// ---------------------------------------------------------------------------------------------
// Barometers. i2c-stub is a plain SMBus register map: it holds what i2cset puts there and never
// converts, so each chip's data registers hold one measurement (the datasheets' raw examples).

// The BMP280 datasheet's example: trimming dig_T1..dig_P9 at 0x88, adc_P 415148 and adc_T 519888
// at 0xF7 (20-bit, left-justified in msb/lsb/xlsb).
void load_bmp280() {
  const int trim[] = {27504, 26435, -1000, 36477, -10685, 3024, 2855, 140, -7, 15500, -14600, 6000};
  set_reg(kBmp280, 0xd0, 0x58);
  for (int i = 0; i < 12; ++i) set_le16(kBmp280, static_cast<std::uint8_t>(0x88 + 2 * i), static_cast<std::int16_t>(trim[i] & 0xffff));
  const std::uint8_t data[] = {0x65, 0x5a, 0xc0, 0x7e, 0xed, 0x00};  // 0x655ac = 415148, 0x7eed0 = 519888
  for (int i = 0; i < 6; ++i) set_reg(kBmp280, static_cast<std::uint8_t>(0xf7 + i), data[i]);
}

TEST_F(VmI2c, Bmp280BesideTheMpu9250IsConfiguredAndReadThroughTheSampler) {
  load_bmp280();
  Status s = sampler_.open(bus_, {mpu9250_at(kMpu)}, timing_);
  ASSERT_TRUE(s) << s.message();
  s = sampler_.open_baro({.chip = "bmp280", .settings = {.address = kBmp280, .rate_hz = 25.0}});
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(get_reg(kBmp280, 0xf4), (1 << 5) | (4 << 2) | 0x03);  // ctrl_meas: x1 / x8, normal mode
  EXPECT_EQ(get_reg(kBmp280, 0xf5), 0x00);                       // config: 0.5 ms standby, no IIR
  const I2cImuSampler::Output out = sampler_.tick(monotonic_now_ns() + 10'000'000);
  ASSERT_TRUE(out.has_imu);
  ASSERT_TRUE(out.has_baro) << "failures " << sampler_.stats().failures;
  EXPECT_NEAR(out.baro.temperature_degc, 25.08, 1e-9);
  EXPECT_NEAR(out.baro.pressure_pa, 100653.27, 0.02);
}

TEST_F(VmI2c, Bmp388ReadsItsNvmAndDataThroughI2cBlockReads) {
  const std::uint8_t nvm[] = {0x23, 0x6B, 0x58, 0x49, 0xF6, 0x5C, 0xFF, 0xCE, 0xF4, 0x23, 0x00,
                              0xEA, 0x63, 0x6E, 0x79, 0xF3, 0xF6, 0xAA, 0x43, 0x12, 0xC4};
  set_reg(kBmp388, 0x00, 0x50);
  set_reg(kBmp388, 0x02, 0x00);  // ERR_REG clear
  for (int i = 0; i < 21; ++i) set_reg(kBmp388, static_cast<std::uint8_t>(0x31 + i), nvm[i]);
  const std::uint8_t data[] = {0x97, 0x9f, 0x6d, 0x73, 0xd8, 0x85};
  for (int i = 0; i < 6; ++i) set_reg(kBmp388, static_cast<std::uint8_t>(0x04 + i), data[i]);
  set_reg(kBmp388, 0x03, 0x70);  // STATUS: cmd_rdy, drdy_press, drdy_temp
  auto chip = make_baro_chip("bmp388");
  ASSERT_TRUE(chip->probe(bus_, kBmp388));
  const Status s = chip->configure(bus_, {.address = kBmp388, .rate_hz = 50.0});
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(get_reg(kBmp388, 0x1b), 0x33);  // PWR_CTRL: pressure, temperature, normal mode
  EXPECT_EQ(get_reg(kBmp388, 0x1c), 0x03);  // OSR x8 / x1
  EXPECT_EQ(get_reg(kBmp388, 0x1d), 0x02);  // ODR 50 Hz
  BaroReading r;
  bool fresh = false;
  ASSERT_EQ(chip->poll(bus_, monotonic_now_ns(), r, fresh), I2cError::kOk);
  ASSERT_TRUE(fresh);
  EXPECT_NEAR(r.temperature_degc, 30.499314453874284, 1e-9);
  EXPECT_NEAR(r.pressure_pa, 100876.00634692199, 1e-6);
}

// The MS5611 takes commands, which the stub cannot act on: SMBus "send byte" only moves its
// register pointer. So what this covers is the kernel path of every transfer the driver makes
// (send byte for reset and conversions, I2C-block reads of the PROM words at 0xA0..0xAE and of
// the ADC at 0x00), the PROM CRC and the compensation of what was read; not covered here (the
// host simulator covers it): a different D1 and D2 (the stub's register 0x00 holds one value for
// both), conversion times, and the zero an early ADC read returns.
TEST_F(VmI2c, Ms5611CommandsPromAndAdcReadsGoThroughTheKernel) {
  const Ms5611Prom prom = [] {
    Ms5611Prom p{0x0042, 40127, 36924, 23317, 23282, 33464, 28312, 0x1230};
    p[7] = static_cast<std::uint16_t>(p[7] | ms5611_crc4(p));
    return p;
  }();
  for (int i = 0; i < 8; ++i) set_be16(kMs5611, static_cast<std::uint8_t>(0xa0 + 2 * i), static_cast<std::int16_t>(prom[i]));
  constexpr std::uint32_t kAdc = 8569150;  // the datasheet's D2
  for (int i = 0; i < 3; ++i) set_reg(kMs5611, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(kAdc >> (16 - 8 * i)));
  auto chip = make_baro_chip("ms5611");
  Status s = chip->probe(bus_, kMs5611);
  ASSERT_TRUE(s) << s.message();
  s = chip->configure(bus_, {.address = kMs5611, .rate_hz = 50.0});
  ASSERT_TRUE(s) << s.message();
  BaroReading r;
  bool fresh = false;
  std::int64_t t = monotonic_now_ns();
  for (int step = 0; step < 3 && !fresh; ++step, t += 10'000'000)  // convert D1, read + convert D2, read
    ASSERT_EQ(chip->poll(bus_, t, r, fresh), I2cError::kOk) << "step " << step;
  ASSERT_TRUE(fresh);
  const Ms5611Result expected = ms5611_compensate(prom, kAdc, kAdc);
  EXPECT_DOUBLE_EQ(r.temperature_degc, 20.07);
  EXPECT_DOUBLE_EQ(r.pressure_pa, expected.pressure_pa);
  // A corrupt PROM word in the chip is caught by the CRC through the same path.
  set_be16(kMs5611, 0xa6, static_cast<std::int16_t>(prom[3] ^ 0x0100));
  EXPECT_FALSE(chip->probe(bus_, kMs5611));
}

}  // namespace
}  // namespace insd::imu_io
