// LinuxI2cTransport in `transfer = "rdwr"` mode, down to the ioctl: every chip driver probes,
// configures and reads the simulated chips through struct i2c_rdwr_ioctl_data exactly as it
// does over the simulated bus directly, a burst read is one I2C_RDWR transaction (register
// pointer write and read joined by a repeated start), and the adapter's errors map to I2cError.
#include <gtest/gtest.h>
#include <linux/i2c-dev.h>

#include <string>

#include "fake_i2c_dev.hpp"
#include "insd/imu_io/i2c_sampler.hpp"
#include "insd/imu_io/imu_chip.hpp"
#include "insd/imu_io/linux_i2c.hpp"
#include "insd/imu_io/monotonic_clock.hpp"
#include "sim_chips.hpp"

namespace insd::test {
namespace {

using imu_io::ChipReading;
using imu_io::ChipSettings;
using imu_io::I2cMode;
using imu_io::LinuxI2cTransport;
using imu_io::make_chip;

class Rdwr : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(transport_.open(dev_.path(), I2cMode::kRdwr, error)) << error;
  }
  // Every request the node saw was I2C_RDWR (never I2C_SLAVE or I2C_SMBUS) and succeeded.
  void expect_only_rdwr() const {
    for (const FakeIoctl& c : dev_.calls()) {
      EXPECT_EQ(c.request, static_cast<unsigned long>(I2C_RDWR));
      EXPECT_EQ(c.result, static_cast<int>(c.msgs.size()));
    }
  }

  SimI2cBus bus_;
  FakeI2cDev dev_{bus_};
  LinuxI2cTransport transport_;
};

TEST_F(Rdwr, ABurstReadIsOneTransactionOfARegisterWriteAndARead) {
  SimItg3200 gyro;
  bus_.attach(0x68, gyro);
  auto chip = make_chip("itg3200");
  ASSERT_TRUE(chip->configure(transport_, ChipSettings{.address = 0x68, .rate_hz = 200.0}));
  gyro.publish({0.5, -1.25, 3.0});
  dev_.clear_calls();
  ChipReading r;
  ASSERT_EQ(chip->read(transport_, r), I2cError::kOk);
  ASSERT_EQ(dev_.calls().size(), 1u) << "one burst, one I2C_RDWR";
  const FakeIoctl& c = dev_.calls()[0];
  ASSERT_EQ(c.msgs.size(), 2u);
  EXPECT_EQ(c.msgs[0].addr, 0x68);
  EXPECT_EQ(c.msgs[0].flags, 0);
  EXPECT_EQ(c.msgs[0].len, 1);
  EXPECT_EQ(c.msgs[1].addr, 0x68);
  EXPECT_EQ(c.msgs[1].flags, I2C_M_RD);
  EXPECT_EQ(c.msgs[1].len, 6) << "X, Y, Z, two bytes each";
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.gyro_rad_s[i], (Vec3{0.5, -1.25, 3.0})[i], 1.0 / 14.375 * kDeg);
  expect_only_rdwr();
}

TEST_F(Rdwr, ARegisterWriteIsOneMessageOfRegisterAndValue) {
  SimItg3200 gyro;
  bus_.attach(0x68, gyro);
  auto chip = make_chip("itg3200");
  ASSERT_TRUE(chip->configure(transport_, ChipSettings{.address = 0x68, .rate_hz = 100.0, .lpf_hz = 42.0}));
  // The same registers as over the simulated bus directly (chip_drivers_test).
  EXPECT_EQ(gyro.regs[0x16], 0x18 | 3);
  EXPECT_EQ(gyro.regs[0x15], 9);
  std::size_t writes = 0;
  for (const FakeIoctl& c : dev_.calls()) {
    if (c.msgs.size() != 1) continue;
    ++writes;
    EXPECT_EQ(c.msgs[0].flags, 0);
    EXPECT_EQ(c.msgs[0].len, 2);
  }
  EXPECT_EQ(writes, gyro.writes.size());
  expect_only_rdwr();
}

// The seed's board and the MPU-9250 with its AK8963, read through the sampler (the plugin's
// acquisition core): every value as the simulated chips hold it.
TEST_F(Rdwr, TheSamplerReadsEverySupportedChipThroughI2cRdwr) {
  SimItg3200 gyro;
  SimAdxl345 accel;
  SimLsm303Mag mag;
  bus_.attach(0x68, gyro);
  bus_.attach(0x53, accel);
  bus_.attach(0x1E, mag);
  using imu_io::DeviceSpec;
  std::vector<DeviceSpec> d(3);
  d[0] = {.chip = "itg3200", .roles = imu_io::kRoleGyro, .settings = {.address = 0x68, .rate_hz = 100.0}, .axes = {}};
  d[1] = {.chip = "adxl345", .roles = imu_io::kRoleAccel, .settings = {.address = 0x53, .rate_hz = 100.0}, .axes = {}};
  d[2] = {.chip = "lsm303dlm_mag", .roles = imu_io::kRoleMag, .settings = {.address = 0x1E}, .axes = {}};
  const imu_io::SamplerTiming timing{.rate_hz = 1000.0, .max_retries = 2, .retry_backoff_ns = 1000,
                                     .stale_after_ticks = 3, .reprobe_ticks = 5};
  imu_io::I2cImuSampler sampler;
  ASSERT_TRUE(sampler.open(transport_, d, timing));
  gyro.publish({0.1, 0.2, 0.3});
  accel.publish({0.0, 0.0, -9.80665});
  mag.publish({20.0, -5.0, 40.0});
  const auto out = sampler.tick(imu_io::monotonic_now_ns());
  ASSERT_TRUE(out.has_imu);
  EXPECT_NEAR(out.imu.gyro_rad_s[2], 0.3, 0.002);
  EXPECT_NEAR(out.imu.accel_m_s2[2], -9.80665, 0.04);
  ASSERT_TRUE(out.has_mag);
  EXPECT_NEAR(out.mag.mag_uT[0], 20.0, 0.1);
  EXPECT_NEAR(out.mag.mag_uT[1], -5.0, 0.1);
  EXPECT_NEAR(out.mag.mag_uT[2], 40.0, 0.15);
  expect_only_rdwr();
}

TEST_F(Rdwr, TheLsm303AccelGetsItsAutoIncrementBitInTheRegisterByte) {
  SimLsm303Accel accel;
  bus_.attach(0x18, accel);
  auto chip = make_chip("lsm303dlm_accel");
  ASSERT_TRUE(chip->configure(transport_, ChipSettings{.address = 0x18, .rate_hz = 100.0}));
  const Vec3 a{1.0, -2.0, 9.80665};
  accel.publish(a);
  dev_.clear_calls();
  ChipReading r;
  ASSERT_EQ(chip->read(transport_, r), I2cError::kOk);
  ASSERT_EQ(dev_.calls().size(), 1u);
  ASSERT_EQ(dev_.calls()[0].msgs.size(), 2u);
  EXPECT_EQ(dev_.calls()[0].msgs[1].len, 6);
  // Without the MSB the chip would send OUT_X_L six times over: the values prove the increment.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.accel_m_s2[i], a[i], 0.002 * kG);
  expect_only_rdwr();
}

TEST_F(Rdwr, TheMpu9250AndItsAk8963ReadThroughI2cRdwr) {
  SimMpu9250 mpu;
  SimAk8963 ak(mpu);
  bus_.attach(0x68, mpu);
  bus_.attach(0x0C, ak);
  auto imu = make_chip("mpu9250");
  auto compass = make_chip("ak8963");
  ASSERT_TRUE(imu->probe(transport_, 0x68));
  dev_.clear_calls();
  EXPECT_FALSE(compass->probe(transport_, 0x0C)) << "behind the MPU until its bypass is on";
  ASSERT_FALSE(dev_.calls().empty());
  for (const FakeIoctl& c : dev_.calls()) EXPECT_EQ(c.result, -1) << "the absent AK8963: ENXIO, a NACK";
  dev_.clear_calls();
  ASSERT_TRUE(imu->configure(transport_, ChipSettings{.address = 0x68, .rate_hz = 200.0}));
  ASSERT_TRUE(compass->probe(transport_, 0x0C)) << "the bypass set over I2C_RDWR makes the AK8963 answer";
  ASSERT_TRUE(compass->configure(transport_, ChipSettings{.address = 0x0C}));
  EXPECT_EQ(ak.regs[0x0A], 0x16);  // 16-bit, continuous mode 2, written after the fuse-ROM read
  mpu.publish({0.0, 0.0, 1.0}, {0.0, 0.0, -9.80665});
  const Vec3 field_ak{12.0, -30.0, 40.0};  // in the AK8963's own axes
  ak.publish(field_ak);
  ChipReading r;
  ASSERT_EQ(imu->read(transport_, r), I2cError::kOk);
  EXPECT_NEAR(r.gyro_rad_s[2], 1.0, 0.001);
  EXPECT_NEAR(r.accel_m_s2[2], -9.80665, 0.01);
  ChipReading m;
  ASSERT_EQ(compass->read(transport_, m), I2cError::kOk);
  // MPU frame: x = AK y, y = AK x, z = -AK z; the fuse-ROM adjustment read over I2C_RDWR too.
  EXPECT_NEAR(m.mag_uT[0], field_ak[1], 0.15 * ak.adjustment(1));
  EXPECT_NEAR(m.mag_uT[1], field_ak[0], 0.15 * ak.adjustment(0));
  EXPECT_NEAR(m.mag_uT[2], -field_ak[2], 0.15 * ak.adjustment(2));
  expect_only_rdwr();
}

TEST_F(Rdwr, AnAbsentDeviceIsANackAndAdapterErrorsKeepTheirKind) {
  SimItg3200 gyro;
  bus_.attach(0x68, gyro);
  std::uint8_t value = 0;
  EXPECT_EQ(transport_.read_byte(0x69, 0x00, value), I2cError::kNack) << "nothing at 0x69: ENXIO";
  gyro.io_error_next = 1;
  EXPECT_EQ(transport_.read_byte(0x68, 0x00, value), I2cError::kIo);
  dev_.fail_next_errno = ETIMEDOUT;
  EXPECT_EQ(transport_.read_byte(0x68, 0x00, value), I2cError::kTimeout);
  dev_.fail_next_errno = EREMOTEIO;  // how many adapters report a NACK
  EXPECT_EQ(transport_.write_byte(0x68, 0x15, 9), I2cError::kNack);
  ASSERT_EQ(transport_.read_byte(0x68, 0x00, value), I2cError::kOk);
  EXPECT_EQ(value, 0x68) << "WHO_AM_I";
  // More than one SMBus block is refused before the bus, as in the SMBus mode.
  std::uint8_t big[33] = {};
  const std::size_t before = dev_.calls().size();
  EXPECT_EQ(transport_.read_block(0x68, 0x1D, big), I2cError::kBadArgument);
  EXPECT_EQ(dev_.calls().size(), before);
}

}  // namespace
}  // namespace insd::test
