// The acquisition core over several simulated chips: one sample from several devices in the
// common chip frame, data-ready waiting, NACK retries, stale devices and their recovery.
#include <gtest/gtest.h>

#include "insd/imu_io/i2c_acquisition.hpp"
#include "insd/imu_io/i2c_sampler.hpp"
#include "fake_source_context.hpp"
#include "sim_baro_chips.hpp"
#include "sim_chips.hpp"

#include <thread>

namespace insd::test {
namespace {

using imu_io::DeviceSpec;
using imu_io::I2cImuSampler;
using imu_io::kRoleAccel;
using imu_io::kRoleGyro;
using imu_io::kRoleMag;
using imu_io::monotonic_now_ns;
using imu_io::SamplerTiming;

// The seed's board: SparkFun 6DOF Digital (ITG-3200 + ADXL345) and an LSM303DLM compass.
struct SeedBoard {
  SimI2cBus bus;
  SimItg3200 gyro;
  SimAdxl345 accel;
  SimLsm303Mag mag;
  I2cImuSampler sampler;
  SeedBoard() {
    bus.attach(0x68, gyro);
    bus.attach(0x53, accel);
    bus.attach(0x1E, mag);
  }
  static std::vector<DeviceSpec> devices() {
    std::vector<DeviceSpec> d(3);
    d[0] = {.chip = "itg3200", .roles = kRoleGyro, .settings = {.address = 0x68, .rate_hz = 100.0}, .axes = {}};
    d[1] = {.chip = "adxl345", .roles = kRoleAccel, .settings = {.address = 0x53, .rate_hz = 100.0}, .axes = {}};
    d[2] = {.chip = "lsm303dlm_mag", .roles = kRoleMag, .settings = {.address = 0x1E}, .axes = {}};
    return d;
  }
  Status open(std::vector<DeviceSpec> d = devices(), SamplerTiming t = timing()) { return sampler.open(bus, std::move(d), t); }
  static SamplerTiming timing() {
    return SamplerTiming{.rate_hz = 1000.0, .max_retries = 2, .retry_backoff_ns = 1000, .stale_after_ticks = 3, .reprobe_ticks = 5};
  }
  void publish_all() {
    gyro.publish({0.1, 0.2, 0.3});
    accel.publish({0.0, 0.0, -9.80665});
    mag.publish({20.0, 0.0, 40.0});
  }
  // A deadline already passed: tick() checks data-ready once and does not wait.
  I2cImuSampler::Output tick_now() { return sampler.tick(monotonic_now_ns()); }
};

TEST(I2cSampler, CombinesGyroAccelAndMagChipsIntoOneSampleInTheChipFrame) {
  SeedBoard b;
  auto devices = SeedBoard::devices();
  std::string error;
  ASSERT_TRUE(imu_io::AxisMap::parse({"y", "x", "-z"}, devices[1].axes, error)) << error;
  ASSERT_TRUE(b.open(devices));
  b.publish_all();
  const std::int64_t before = monotonic_now_ns();
  const auto out = b.tick_now();
  ASSERT_TRUE(out.has_imu);
  EXPECT_GE(out.imu.t_ns, before);
  EXPECT_LE(out.imu.t_ns, monotonic_now_ns());
  EXPECT_NEAR(out.imu.gyro_rad_s[2], 0.3, 0.002);
  EXPECT_NEAR(out.imu.accel_m_s2[2], 9.80665, 0.04) << "axes [y, x, -z] flip the accelerometer's z";
  EXPECT_EQ(out.imu.flags, kImuGyroValid | kImuAccelValid);
  ASSERT_TRUE(out.has_mag);
  EXPECT_GE(out.mag.t_ns, out.imu.t_ns);
  EXPECT_NEAR(out.mag.mag_uT[0], 20.0, 0.1);
}

TEST(I2cSampler, MakesNoSampleUntilEveryChipIsReadyAndCountsIt) {
  SeedBoard b;
  ASSERT_TRUE(b.open());
  b.gyro.publish({0.0, 0.0, 0.0});  // the accelerometer has nothing new
  const auto out = b.tick_now();
  EXPECT_FALSE(out.has_imu);
  EXPECT_EQ(b.sampler.stats().not_ready, 1u);
  EXPECT_EQ(b.sampler.stats().missed, 1u);
  b.accel.publish({0.0, 0.0, -9.8});
  EXPECT_TRUE(b.tick_now().has_imu) << "the gyro's data-ready is remembered across ticks";
}

TEST(I2cSampler, CounterAdvancesEveryTickSoMissedSamplesShowAsGaps) {
  SeedBoard b;
  ASSERT_TRUE(b.open());
  b.publish_all();
  const auto first = b.tick_now();
  (void)b.tick_now();  // nothing published: missed
  b.publish_all();
  const auto third = b.tick_now();
  ASSERT_TRUE(first.has_imu && third.has_imu);
  EXPECT_EQ(third.imu.counter - first.imu.counter, 2u);
}

TEST(I2cSampler, RetriesANackedTransferAndCountsTheRetry) {
  SeedBoard b;
  ASSERT_TRUE(b.open());
  b.publish_all();
  b.gyro.nack_next = 1;
  const auto out = b.tick_now();
  EXPECT_TRUE(out.has_imu);
  EXPECT_EQ(b.sampler.stats().retries, 1u);
  EXPECT_EQ(b.sampler.stats().failures, 0u);
}

TEST(I2cSampler, GivesUpAfterTheRetriesAndCountsAFailedTransfer) {
  SeedBoard b;
  ASSERT_TRUE(b.open());
  b.publish_all();
  b.accel.io_error_next = 3;  // first attempt + 2 retries all fail with EIO
  EXPECT_FALSE(b.tick_now().has_imu);
  EXPECT_EQ(b.sampler.stats().retries, 2u);
  EXPECT_EQ(b.sampler.stats().failures, 1u);
  EXPECT_FALSE(b.sampler.stale(1)) << "one failed tick is not yet stale";
  EXPECT_TRUE(b.tick_now().has_imu) << "the sample waiting in the chip is read on the next tick";
}

TEST(I2cSampler, DeclaresASilentDeviceStaleAndRecoversItByReprobing) {
  SeedBoard b;
  ASSERT_TRUE(b.open());
  b.accel.dead = true;
  for (int i = 0; i < 3; ++i) {
    b.publish_all();
    EXPECT_FALSE(b.tick_now().has_imu);
  }
  EXPECT_TRUE(b.sampler.stale(1));
  EXPECT_EQ(b.sampler.stats().stale_events, 1u);
  const std::uint64_t transfers_when_stale = b.bus.transfers;
  b.tick_now();
  EXPECT_LT(b.bus.transfers - transfers_when_stale, 6u) << "a stale device is not hammered every tick";

  b.accel.dead = false;
  b.accel.regs[0x2D] = 0;  // it browned out: power-on defaults, not measuring
  for (int i = 0; i < 5 && b.sampler.stale(1); ++i) b.tick_now();
  EXPECT_FALSE(b.sampler.stale(1));
  EXPECT_EQ(b.sampler.stats().recoveries, 1u);
  EXPECT_EQ(b.accel.regs[0x2D], 0x08) << "the re-probe configures the chip again";
  b.publish_all();
  EXPECT_TRUE(b.tick_now().has_imu);
}

TEST(I2cSampler, OpenFailsNamingTheDeviceThatDoesNotAnswer) {
  SeedBoard b;
  auto devices = SeedBoard::devices();
  devices[1].settings.address = 0x1D;  // wired for the other ADXL345 address
  const Status s = b.open(devices);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("0x1d"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("adxl345"), std::string::npos) << s.message();
}

TEST(I2cSampler, MpuWithAk8963SuppliesAllThreeRoles) {
  SimI2cBus bus;
  SimMpu9250 mpu;
  SimAk8963 ak(mpu);
  bus.attach(0x68, mpu);
  bus.attach(0x0C, ak);
  std::vector<DeviceSpec> d(2);
  d[0] = {.chip = "mpu9250", .roles = kRoleGyro | kRoleAccel, .settings = {.address = 0x68, .rate_hz = 200.0}, .axes = {}};
  d[1] = {.chip = "ak8963", .roles = kRoleMag, .settings = {.address = 0x0C}, .axes = {}};
  I2cImuSampler sampler;
  ASSERT_TRUE(sampler.open(bus, d, SeedBoard::timing()));
  mpu.publish({0.0, 0.0, 1.0}, {0.0, 0.0, -9.80665});
  ak.publish({10.0, 20.0, 30.0});
  const auto out = sampler.tick(monotonic_now_ns());
  ASSERT_TRUE(out.has_imu);
  ASSERT_TRUE(out.has_mag);
  EXPECT_NEAR(out.imu.gyro_rad_s[2], 1.0, 0.001);
  EXPECT_NEAR(out.mag.mag_uT[0], 20.0, 0.2);
}

// The seed board with a BMP280 breakout on the same bus.
struct BaroBoard : SeedBoard {
  SimBmp280 baro;
  BaroBoard() { bus.attach(0x76, baro); }
  Status open_all() {
    if (Status s = open(); !s) return s;
    return sampler.open_baro({.chip = "bmp280", .settings = {.address = 0x76, .rate_hz = 25.0}});
  }
};

TEST(I2cSampler, ReadsTheBarometerAtItsOwnRateBesideTheImu) {
  BaroBoard b;
  ASSERT_TRUE(b.open_all());
  EXPECT_TRUE(b.sampler.has_baro());
  EXPECT_DOUBLE_EQ(b.sampler.baro_applied().rate_hz, 25.0);
  b.baro.publish(519888, 415148);
  b.publish_all();
  const auto first = b.tick_now();
  ASSERT_TRUE(first.has_imu);
  ASSERT_TRUE(first.has_baro);
  EXPECT_NEAR(first.baro.pressure_pa, 100653.27, 0.02);
  EXPECT_NEAR(first.baro.temperature_degc, 25.08, 1e-9);
  EXPECT_GE(first.baro.t_ns, first.imu.t_ns);
  EXPECT_EQ(first.baro.flags, kBaroValid);
  b.publish_all();
  const auto second = b.tick_now();
  EXPECT_TRUE(second.has_imu);
  EXPECT_FALSE(second.has_baro) << "25 Hz: the next reading is 40 ms away";
  EXPECT_EQ(b.sampler.stats().baro_samples, 1u);
}

TEST(I2cSampler, ASilentBarometerGoesStaleWithoutStoppingTheImuAndRecovers) {
  BaroBoard b;
  ASSERT_TRUE(b.open_all());
  b.baro.dead = true;
  for (int i = 0; i < 3; ++i) {
    b.publish_all();
    EXPECT_TRUE(b.tick_now().has_imu);
  }
  EXPECT_TRUE(b.sampler.baro_stale());
  EXPECT_EQ(b.sampler.stats().stale_events, 1u);
  b.baro.dead = false;
  const int resets = b.baro.resets;
  for (int i = 0; i < 6 && b.sampler.baro_stale(); ++i) b.tick_now();
  EXPECT_FALSE(b.sampler.baro_stale());
  EXPECT_EQ(b.baro.resets, resets + 1) << "the re-probe configures it again";
  b.baro.publish(519888, 415148);
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    got = b.tick_now().has_baro;
  }
  EXPECT_TRUE(got);
}

TEST(I2cSampler, OpenBaroFailsNamingTheChipThatIsNotThere) {
  BaroBoard b;
  ASSERT_TRUE(b.open());
  const Status s = b.sampler.open_baro({.chip = "bmp388", .settings = {.address = 0x76, .rate_hz = 25.0}});
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("bmp388"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0x76"), std::string::npos) << s.message();
}

TEST(I2cAcquisition, PushesBarometerRecordsWithTheSourceId) {
  BaroBoard b;
  imu_io::I2cSourceConfig config;
  config.timing = SeedBoard::timing();
  config.timing.rate_hz = 200.0;
  config.stats_interval_s = 0.0;
  ASSERT_TRUE(b.open(SeedBoard::devices(), config.timing));
  ASSERT_TRUE(b.sampler.open_baro({.chip = "bmp280", .settings = {.address = 0x76, .rate_hz = 50.0}}));
  b.baro.publish(519888, 415148);
  b.gyro.before_transfer = [&] { if (!(b.gyro.regs[0x1A] & 1)) b.gyro.publish({0.0, 0.0, 0.5}); };
  b.accel.before_transfer = [&] { if (!(b.accel.regs[0x30] & 0x80)) b.accel.publish({0.0, 0.0, -9.8}); };
  FakeSourceContext ctx(40);  // 0.2 s at 200 Hz: about 10 readings at 50 Hz
  ASSERT_TRUE(imu_io::run_i2c_acquisition(ctx, b.sampler, config));
  std::vector<BaroSample> baro;
  for (const SensorRecord& r : ctx.records)
    if (r.kind == RecordKind::kBaro) baro.push_back(r.baro);
  ASSERT_GE(baro.size(), 3u);
  for (std::size_t i = 0; i < baro.size(); ++i) {
    EXPECT_EQ(baro[i].source_id, ctx.source_id());
    EXPECT_NEAR(baro[i].pressure_pa, 100653.27, 0.02);
    if (i > 0) {
      EXPECT_EQ(baro[i].counter, baro[i - 1].counter + 1);
    }
  }
  // Reads keep a 20 ms grid, polled on the 5 ms IMU ticks. A read the scheduler made late (this
  // machine is loaded) is followed by one on the grid, so two reads can be close; but there is
  // never more than one read per 20 ms slot: j - i reads apart span at least j - i - 1 periods.
  for (std::size_t i = 0; i < baro.size(); ++i) {
    for (std::size_t j = i + 2; j < baro.size(); ++j) {
      EXPECT_GE(baro[j].t_ns - baro[i].t_ns, static_cast<std::int64_t>(j - i - 1) * 20'000'000) << i << ".." << j;
    }
  }
  // (No separate mean-rate check: i = 0, j = last above already says the whole run is never faster
  // than 50 Hz, allowing for one late first read, which a mean over the readings does not.)
}

TEST(I2cAcquisition, PacesSamplesAtTheConfiguredRateWithIncreasingTimestamps) {
  SeedBoard b;
  imu_io::I2cSourceConfig config;
  config.timing = SeedBoard::timing();
  config.timing.rate_hz = 200.0;
  config.stats_interval_s = 0.0;
  ASSERT_TRUE(b.open(SeedBoard::devices(), config.timing));
  // Free-running chips: a new conversion is always waiting when the loop polls.
  b.gyro.before_transfer = [&] { if (!(b.gyro.regs[0x1A] & 1)) b.gyro.publish({0.0, 0.0, 0.5}); };
  b.accel.before_transfer = [&] { if (!(b.accel.regs[0x30] & 0x80)) b.accel.publish({0.0, 0.0, -9.8}); };
  constexpr std::size_t kSamples = 40;
  FakeSourceContext ctx(kSamples);
  const std::int64_t start_ns = monotonic_now_ns();
  ASSERT_TRUE(imu_io::run_i2c_acquisition(ctx, b.sampler, config));
  ASSERT_EQ(ctx.imu.size(), kSamples);
  for (std::size_t i = 1; i < ctx.imu.size(); ++i) {
    EXPECT_GT(ctx.imu[i].t_ns, ctx.imu[i - 1].t_ns);
    EXPECT_GT(ctx.imu[i].counter, ctx.imu[i - 1].counter);
    EXPECT_EQ(ctx.imu[i].source_id, ctx.source_id());
  }
  // Absolute wake-ups never run ahead of the schedule (a slow machine may only fall behind): the
  // tick with counter c wakes at the loop's start + (c + 1) periods or later, and skipped periods
  // advance the counter with the schedule. Comparing two samples' stamps instead is load-sensitive:
  // a late first sample shortens the span without a skipped period to show for it.
  for (const ImuSample& s : ctx.imu) {
    EXPECT_GE(s.t_ns, start_ns + (static_cast<std::int64_t>(s.counter) + 1) * 5'000'000) << "sample " << s.counter << " ran ahead";
  }
  const std::uint32_t steps = ctx.imu.back().counter - ctx.imu.front().counter;
  // Every period is a sample or a counted miss. A loaded machine may also miss periods before the
  // first or after the last kept sample, so the counter span is bounded by the total, not equal.
  const auto& stats = b.sampler.stats();
  EXPECT_EQ(stats.ticks, stats.imu_samples + stats.missed);
  EXPECT_LE(steps + 1, kSamples + stats.missed) << "a counter step that is neither a sample nor a counted miss";
}

}  // namespace
}  // namespace insd::test
