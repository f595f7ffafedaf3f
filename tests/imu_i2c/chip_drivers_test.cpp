// Each chip driver end to end against its register-map model: identity probe, configuration
// registers, conversion of data registers to SI, data-ready handling, saturation flags.
#include <gtest/gtest.h>

#include "insd/imu_io/imu_chip.hpp"
#include "sim_chips.hpp"

namespace insd::test {
namespace {

using imu_io::ChipReading;
using imu_io::ChipSettings;
using imu_io::make_chip;

constexpr double kGyroTol_rad_s = 1.0 / 14.375 * kDeg;  // one ITG-3200 LSB

TEST(Itg3200, ConfiguresFullScaleFilterAndRateFromSettings) {
  SimI2cBus bus;
  SimItg3200 dev;
  bus.attach(0x68, dev);
  auto chip = make_chip("itg3200");
  ASSERT_TRUE(chip->probe(bus, 0x68));
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x68, .rate_hz = 100.0, .lpf_hz = 42.0}));
  EXPECT_EQ(dev.regs[0x16], 0x18 | 3);  // FS_SEL = 3, DLPF_CFG = 3 (42 Hz): datasheet table
  EXPECT_EQ(dev.regs[0x15], 9);         // 1 kHz / (9 + 1) = 100 Hz
  EXPECT_DOUBLE_EQ(chip->applied().rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(chip->applied().lpf_hz, 42.0);
}

TEST(Itg3200, ConvertsRegistersToRadiansPerSecond) {
  SimI2cBus bus;
  SimItg3200 dev;
  bus.attach(0x68, dev);
  auto chip = make_chip("itg3200");
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x68, .rate_hz = 200.0}));
  const Vec3 rate{0.5, -1.25, 3.0};
  dev.publish(rate);
  bool ready = false;
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  EXPECT_TRUE(ready);
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.gyro_rad_s[i], rate[i], kGyroTol_rad_s);
  EXPECT_FALSE(r.gyro_saturated);
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  EXPECT_FALSE(ready) << "reading INT_STATUS clears RAW_DATA_RDY";
}

TEST(Itg3200, FlagsSaturationBeyondFullScale) {
  SimI2cBus bus;
  SimItg3200 dev;
  bus.attach(0x68, dev);
  auto chip = make_chip("itg3200");
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x68}));
  dev.publish({0.0, 2500.0 * kDeg, 0.0});
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  EXPECT_TRUE(r.gyro_saturated);
}

TEST(Itg3200, ProbeErrorNamesBusAddressExpectedAndReadId) {
  SimI2cBus bus;
  SimAdxl345 wrong;  // an accelerometer where the gyro should be
  bus.attach(0x68, wrong);
  auto chip = make_chip("itg3200");
  const Status s = chip->probe(bus, 0x68);
  ASSERT_FALSE(s);
  {
    EXPECT_NE(s.message().find("/dev/sim-i2c-7"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("0x68"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("0xe5"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("itg3200"), std::string::npos) << s.message();
  }
}

TEST(Itg3200, ProbeReportsAbsentDeviceAsNoAcknowledge) {
  SimI2cBus bus;
  auto chip = make_chip("itg3200");
  const Status s = chip->probe(bus, 0x69);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("no acknowledge"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0x69"), std::string::npos) << s.message();
}

TEST(Adxl345, SelectsFullResolutionRangeAndRate) {
  SimI2cBus bus;
  SimAdxl345 dev;
  bus.attach(0x53, dev);
  auto chip = make_chip("adxl345");
  ASSERT_TRUE(chip->probe(bus, 0x53));
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x53, .rate_hz = 200.0, .accel_range_g = 3.0}));
  EXPECT_EQ(dev.regs[0x31], 0x08 | 0x01);  // FULL_RES, +-4 g (smallest range holding 3 g)
  EXPECT_EQ(dev.regs[0x2C], 0x0B);         // 200 Hz rate code (Table 7)
  EXPECT_EQ(dev.regs[0x2D], 0x08);         // measuring
  EXPECT_DOUBLE_EQ(chip->applied().accel_range_g, 4.0);
}

TEST(Adxl345, ConvertsCountsToMetresPerSecondSquared) {
  SimI2cBus bus;
  SimAdxl345 dev;
  bus.attach(0x53, dev);
  auto chip = make_chip("adxl345");
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x53, .rate_hz = 100.0, .accel_range_g = 8.0}));
  const Vec3 a{1.5, -9.80665, 40.0};
  dev.publish(a);
  bool ready = false;
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  ASSERT_TRUE(ready);
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.accel_m_s2[i], a[i], 0.0039 * kG);
  EXPECT_FALSE(r.accel_saturated);
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  EXPECT_FALSE(ready) << "reading the data registers clears DATA_READY";
}

TEST(Adxl345, FlagsSaturationAtTheConfiguredRange) {
  SimI2cBus bus;
  SimAdxl345 dev;
  bus.attach(0x53, dev);
  auto chip = make_chip("adxl345");
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x53, .accel_range_g = 2.0}));
  dev.publish({0.0, 0.0, 3.0 * kG});
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  EXPECT_TRUE(r.accel_saturated);
  EXPECT_NEAR(r.accel_m_s2[2], 2.0 * kG, 0.01 * kG);
}

TEST(Adxl345, RejectsRangeBeyondSixteenG) {
  SimI2cBus bus;
  SimAdxl345 dev;
  bus.attach(0x53, dev);
  auto chip = make_chip("adxl345");
  const Status s = chip->configure(bus, ChipSettings{.address = 0x53, .accel_range_g = 20.0});
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("16 g"), std::string::npos) << s.message();
}

TEST(Lsm303dlmAccel, BurstReadSetsAutoIncrementAndConvertsLeftJustifiedCounts) {
  SimI2cBus bus;
  SimLsm303Accel dev;
  bus.attach(0x18, dev);
  auto chip = make_chip("lsm303dlm_accel");
  ASSERT_TRUE(chip->probe(bus, 0x18));
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x18, .rate_hz = 100.0, .accel_range_g = 4.0}));
  EXPECT_EQ(dev.regs[0x20], 0x20 | (1 << 3) | 0x07);  // normal mode, 100 Hz, XYZ on
  EXPECT_EQ(dev.regs[0x23], 0x80 | 0x10);             // BDU, +-4 g
  const Vec3 a{-2.0, 4.5, 9.80665};
  dev.publish(a);
  bool ready = false;
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  ASSERT_TRUE(ready);
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.accel_m_s2[i], a[i], 0.002 * kG);
}

TEST(Lsm303dlmAccel, ProbeFailsWhenTheRegisterDoesNotReadBack) {
  SimI2cBus bus;
  struct ReadOnly : SimDevice {
    void write_reg(std::uint8_t, std::uint8_t) override {}
  } rom;
  bus.attach(0x19, rom);
  auto chip = make_chip("lsm303dlm_accel");
  const Status s = chip->probe(bus, 0x19);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("0xa5"), std::string::npos) << s.message();
}

TEST(Lsm303dlmMag, ReadsTheXZYRegisterOrderWithPerAxisGain) {
  SimI2cBus bus;
  SimLsm303Mag dev;
  bus.attach(0x1E, dev);
  auto chip = make_chip("lsm303dlm_mag");
  ASSERT_TRUE(chip->probe(bus, 0x1E));
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x1E, .rate_hz = 30.0, .mag_range_uT = 180.0}));
  EXPECT_EQ(dev.regs[0x01], 2 << 5);  // GN = 010: +-1.9 gauss
  EXPECT_EQ(dev.regs[0x00], 5 << 2);  // DO = 101: 30 Hz
  EXPECT_EQ(dev.regs[0x02], 0x00);    // continuous conversion
  const Vec3 field{21.0, -3.5, 43.0};
  dev.publish(field);
  bool ready = false;
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  ASSERT_TRUE(ready);
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  EXPECT_NEAR(r.mag_uT[0], field[0], 100.0 / 855.0);
  EXPECT_NEAR(r.mag_uT[1], field[1], 100.0 / 855.0);
  EXPECT_NEAR(r.mag_uT[2], field[2], 100.0 / 760.0);
  EXPECT_FALSE(r.mag_saturated);
}

TEST(Lsm303dlmMag, FlagsTheOverflowMarker) {
  SimI2cBus bus;
  SimLsm303Mag dev;
  bus.attach(0x1E, dev);
  auto chip = make_chip("lsm303dlm_mag");
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x1E}));
  dev.publish({500.0, 0.0, 0.0});  // beyond +-1.3 gauss
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  EXPECT_TRUE(r.mag_saturated);
}

TEST(Mpu9250, ConvertsGyroAndAccelAtTheConfiguredRanges) {
  SimI2cBus bus;
  SimMpu9250 dev;
  bus.attach(0x68, dev);
  auto chip = make_chip("mpu9250");
  ASSERT_TRUE(chip->probe(bus, 0x68));
  ASSERT_TRUE(chip->configure(bus, ChipSettings{.address = 0x68, .rate_hz = 200.0, .lpf_hz = 41.0,
                                                .gyro_range_dps = 500.0, .accel_range_g = 4.0}));
  EXPECT_EQ(dev.regs[0x1B], 1 << 3);  // +-500 deg/s
  EXPECT_EQ(dev.regs[0x1C], 1 << 3);  // +-4 g
  EXPECT_EQ(dev.regs[0x1A], 3);       // DLPF_CFG 3: 41 Hz
  EXPECT_EQ(dev.regs[0x19], 4);       // 1 kHz / 5 = 200 Hz
  const Vec3 w{0.1, -2.0, 5.0}, a{0.3, -0.2, -9.80665};
  dev.publish(w, a);
  bool ready = false;
  ASSERT_EQ(chip->data_ready(bus, ready), I2cError::kOk);
  ASSERT_TRUE(ready);
  ChipReading r;
  ASSERT_EQ(chip->read(bus, r), I2cError::kOk);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.gyro_rad_s[i], w[i], kDeg / 65.5);
    EXPECT_NEAR(r.accel_m_s2[i], a[i], kG / 8192.0);
  }
}

TEST(Mpu9250, ProbeRejectsAnotherInvenSensePart) {
  SimI2cBus bus;
  SimMpu9250 dev;
  dev.regs[0x75] = 0x70;  // an MPU-6500 answers 0x70
  bus.attach(0x69, dev);
  const Status s = make_chip("mpu9250")->probe(bus, 0x69);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("0x70"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0x71"), std::string::npos) << s.message();
}

TEST(Ak8963, AnswersOnlyOnceTheMpuBypassIsOn) {
  SimI2cBus bus;
  SimMpu9250 mpu;
  SimAk8963 mag(mpu);
  bus.attach(0x68, mpu);
  bus.attach(0x0C, mag);
  auto ak = make_chip("ak8963");
  EXPECT_FALSE(ak->probe(bus, 0x0C));
  ASSERT_TRUE(make_chip("mpu9250")->configure(bus, ChipSettings{.address = 0x68}));
  EXPECT_TRUE(ak->probe(bus, 0x0C));
}

TEST(Ak8963, AppliesFuseRomAdjustmentAndDeliversTheMpuAxes) {
  SimI2cBus bus;
  SimMpu9250 mpu;
  SimAk8963 mag(mpu, 176, 128, 100);
  bus.attach(0x68, mpu);
  bus.attach(0x0C, mag);
  ASSERT_TRUE(make_chip("mpu9250")->configure(bus, ChipSettings{.address = 0x68}));
  auto ak = make_chip("ak8963");
  ASSERT_TRUE(ak->configure(bus, ChipSettings{.address = 0x0C}));
  EXPECT_EQ(mag.regs[0x0A], 0x16);  // 16-bit, continuous mode 2 (100 Hz)
  const Vec3 field_ak{12.0, -30.0, 40.0};  // in the AK8963's own axes
  mag.publish(field_ak);
  bool ready = false;
  ASSERT_EQ(ak->data_ready(bus, ready), I2cError::kOk);
  ASSERT_TRUE(ready);
  ChipReading r;
  ASSERT_EQ(ak->read(bus, r), I2cError::kOk);
  // MPU frame: x = AK y, y = AK x, z = -AK z.
  EXPECT_NEAR(r.mag_uT[0], field_ak[1], 0.15 * mag.adjustment(1));
  EXPECT_NEAR(r.mag_uT[1], field_ak[0], 0.15 * mag.adjustment(0));
  EXPECT_NEAR(r.mag_uT[2], -field_ak[2], 0.15 * mag.adjustment(2));
  EXPECT_FALSE(r.mag_saturated);
  ASSERT_EQ(ak->data_ready(bus, ready), I2cError::kOk);
  EXPECT_FALSE(ready) << "reading ST2 ends the measurement cycle";
}

TEST(Ak8963, FlagsMagneticOverflow) {
  SimI2cBus bus;
  SimMpu9250 mpu;
  SimAk8963 mag(mpu);
  bus.attach(0x68, mpu);
  bus.attach(0x0C, mag);
  ASSERT_TRUE(make_chip("mpu9250")->configure(bus, ChipSettings{.address = 0x68}));
  auto ak = make_chip("ak8963");
  ASSERT_TRUE(ak->configure(bus, ChipSettings{.address = 0x0C}));
  mag.publish({6000.0, 0.0, 0.0});
  ChipReading r;
  ASSERT_EQ(ak->read(bus, r), I2cError::kOk);
  EXPECT_TRUE(r.mag_saturated);
}

TEST(ChipFactory, KnowsEveryAdvertisedChipAndNoOther) {
  for (const char* name : {"itg3200", "adxl345", "lsm303dlm_accel", "lsm303dlm_mag", "mpu9250", "ak8963"}) {
    auto chip = make_chip(name);
    ASSERT_NE(chip, nullptr) << name;
    EXPECT_EQ(chip->name(), name);
  }
  EXPECT_EQ(make_chip("bmi088"), nullptr);
}

}  // namespace
}  // namespace insd::test
