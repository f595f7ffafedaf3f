// candump -l logs: line parsing (standard, extended, remote, error, CAN FD, garbage) and replay of
// a recorded log with lost, reordered and error frames through the source loop.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "../imu_i2c/fake_source_context.hpp"
#include "insd/imu_io/can_acquisition.hpp"
#include "insd/imu_io/candump.hpp"
#include "insd/imu_io/monotonic_clock.hpp"
#include "mbed_traffic.hpp"

namespace insd::test {
namespace {

using imu_io::CandumpLine;
using imu_io::parse_candump_line;

TEST(CandumpLineParser, ReadsAStandardFrame) {
  CandumpLine l;
  std::string why;
  ASSERT_TRUE(parse_candump_line("(1700000000.123456) can0 123#DEADBEEF", l, why)) << why;
  EXPECT_EQ(l.t_ns, 1'700'000'000'123'456'000);
  EXPECT_EQ(l.frame.can_id, 0x123u);
  EXPECT_EQ(l.frame.len, 4);
  EXPECT_EQ(l.frame.data[0], 0xDE);
  EXPECT_EQ(l.frame.data[3], 0xEF);
}

TEST(CandumpLineParser, ReadsExtendedRemoteAndEmptyFrames) {
  CandumpLine l;
  std::string why;
  ASSERT_TRUE(parse_candump_line("(1.5) vcan0 1ABCDEF0#00", l, why)) << why;
  EXPECT_EQ(l.frame.can_id, 0x1ABCDEF0u | CAN_EFF_FLAG);
  EXPECT_EQ(l.t_ns, 1'500'000'000);
  ASSERT_TRUE(parse_candump_line("(2.000001) can0 101#R", l, why)) << why;
  EXPECT_EQ(l.frame.can_id, 0x101u | CAN_RTR_FLAG);
  ASSERT_TRUE(parse_candump_line("(2.000001) can0 110#", l, why)) << why;
  EXPECT_EQ(l.frame.len, 0);
}

TEST(CandumpLineParser, KeepsTheErrorFlagOfAnErrorFrame) {
  CandumpLine l;
  std::string why;
  ASSERT_TRUE(parse_candump_line("(1700000001.000000) can0 20000040#0000000000000000", l, why)) << why;
  EXPECT_TRUE(l.frame.can_id & CAN_ERR_FLAG);
  EXPECT_TRUE(l.frame.can_id & CAN_ERR_BUSOFF);
  EXPECT_EQ(l.frame.len, 8);
}

TEST(CandumpLineParser, RejectsGarbageWithAReason) {
  CandumpLine l;
  for (const char* bad : {"", "garbage", "(12) can0 123#00", "(1.0) can0 12#00", "(1.0) can0 123#0", "(1.0) can0 123#GG",
                          "(1.0) can0 123#001122334455667788", "(1.0) can0 123##1DEADBEEF", "(1.0) can0", "(x.1) can0 123#00",
                          "(1.0) can0 800#00"}) {
    std::string why;
    EXPECT_FALSE(parse_candump_line(bad, l, why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

std::string hex(const can_frame& f) {
  char buf[64];
  std::string out;
  if (f.can_id & CAN_ERR_FLAG) std::snprintf(buf, sizeof buf, "%08X#", f.can_id);
  else std::snprintf(buf, sizeof buf, "%03X#", f.can_id);
  out = buf;
  for (int i = 0; i < f.len; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    out += buf;
  }
  return out;
}

std::string log_line(std::int64_t t_us, const can_frame& f) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%lld.%06lld) can0 ", static_cast<long long>(t_us / 1'000'000), static_cast<long long>(t_us % 1'000'000));
  return buf + hex(f) + "\n";
}

class CandumpReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/insd_candump_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/robot.log";
  }
  void TearDown() override {
    std::remove(path_.c_str());
    rmdir(dir_.c_str());
  }
  // The imu_can source's settings for replaying the log at `speed` times real time (0: as fast as
  // possible), no periodic statistics.
  imu_io::CanSourceConfig replay_config(double speed = 0.0) const {
    imu_io::CanSourceConfig config;
    config.replay = true;
    config.replay_speed = speed;
    config.log_file = path_;
    config.stats_interval_s = 0.0;
    return config;
  }
  std::string dir_, path_;
};

TEST_F(CandumpReplay, ReplaysARecordedLogThroughTheDecoder) {
  std::ofstream log(path_);
  const std::int64_t t0_us = 1'700'000'000'000'000;
  for (std::uint16_t n = 0; n < 50; ++n) {
    MbedSample s = mbed_sample(n, 20'000'000u + n * 10'000u);
    s.gyro_rad_s = {0.0, 0.0, 0.01 * n};
    if (n % 5 == 0) s.mag_uT = Vec3{18.0, 1.0, 44.0};
    auto frames = frames_of(s);
    if (n == 12) frames.erase(frames.begin() + 1);       // lost gyro frame
    if (n == 20) std::swap(frames[0], frames[2]);        // reordered within the sample
    const std::int64_t t_us = t0_us + n * 10'000 + 250;
    for (std::size_t k = 0; k < frames.size(); ++k) log << log_line(t_us + static_cast<std::int64_t>(k) * 130, frames[k]);
    if (n == 30) {
      log << "this line is not a frame\n";
      log << "(1700000000.5) can0 101##1DEADBEEF\n";
      log << log_line(t_us + 900, error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
    }
    if (n % 10 == 0) log << log_line(t_us + 1000, status_frame(n * 10u));
  }
  log.close();

  imu_io::CandumpSource source(path_, 0.0);
  ASSERT_TRUE(source.open()) << source.error();
  EXPECT_TRUE(source.as_fast_as_possible());
  imu_io::MbedFrameAssembler assembler;
  const imu_io::CanSourceConfig config = replay_config();
  FakeSourceContext ctx(0, /*lockstep=*/true);
  ASSERT_TRUE(imu_io::run_can_acquisition(ctx, source, assembler, config));

  ASSERT_EQ(ctx.imu.size(), 49u);
  EXPECT_EQ(ctx.mag.size(), 10u);
  EXPECT_EQ(assembler.stream().lost_samples, 1u);
  EXPECT_EQ(ctx.malformed, 2u) << "the garbage line and the CAN FD line";
  EXPECT_EQ(assembler.bus().error_warning, 1u);
  EXPECT_EQ(assembler.stream().status_frames, 5u);
  // On the log's own clock: the sample times sit just before the logged receive times.
  EXPECT_GT(ctx.imu.front().t_ns, t0_us * 1000 - 1'000'000);
  EXPECT_LE(ctx.imu.front().t_ns, t0_us * 1000 + 250'000);
  const auto& sample20 = *std::find_if(ctx.imu.begin(), ctx.imu.end(), [](const ImuSample& s) { return s.counter == 20; });
  EXPECT_NEAR(sample20.gyro_rad_s[2], 0.2, 0.0005) << "reordered frames still assemble";
  for (std::size_t i = 1; i < ctx.records.size(); ++i) EXPECT_GE(ctx.records[i].t_ns(), ctx.records[i - 1].t_ns());
}

TEST_F(CandumpReplay, ALogSplicedFromTwoRunsStartsTheClockMappingAgainAndSaysSo) {
  // Four seconds of samples, then the receive times jump 1000 s ahead while the mbed's clock runs
  // on (two recordings pasted together, or a host clock set by hand): the mapping restarts on
  // the new receive times instead of extrapolating a 25 % drift, and the statistics line says so.
  std::ofstream log(path_);
  const std::int64_t t0_us = 1'700'000'000'000'000;
  constexpr std::int64_t kStep_us = 1'000'000'000;
  for (std::uint16_t n = 0; n < 800; ++n) {
    const std::int64_t t_us = t0_us + n * 10'000 + 300 + (n >= 400 ? kStep_us : 0);
    for (const auto& f : frames_of(mbed_sample(n, 5'000'000u + n * 10'000u))) log << log_line(t_us, f);
  }
  log.close();
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));
  imu_io::CandumpSource source(path_, 0.0);
  ASSERT_TRUE(source.open());
  imu_io::MbedFrameAssembler assembler;
  const imu_io::CanSourceConfig config = replay_config();
  FakeSourceContext ctx(0, true);
  const bool ok = static_cast<bool>(imu_io::run_can_acquisition(ctx, source, assembler, config));
  const auto logged = sink->last_formatted();
  spdlog::set_default_logger(previous);
  ASSERT_TRUE(ok);
  ASSERT_EQ(ctx.imu.size(), 800u);
  EXPECT_EQ(assembler.clock().resets(), 1u);
  EXPECT_LT(std::abs(assembler.clock().drift_ppm()), 100.0);
  // Two seconds after the step every sample maps within a millisecond before its receive time.
  for (std::size_t i = 600; i < ctx.imu.size(); ++i) {
    const std::int64_t rx_ns = (t0_us + static_cast<std::int64_t>(i) * 10'000 + 300 + kStep_us) * 1000;
    EXPECT_LE(ctx.imu[i].t_ns, rx_ns);
    EXPECT_GT(ctx.imu[i].t_ns, rx_ns - 1'000'000) << i;
  }
  for (std::size_t i = 1; i < ctx.records.size(); ++i) EXPECT_GE(ctx.records[i].t_ns(), ctx.records[i - 1].t_ns());
  bool said = false;
  for (const auto& l : logged) said = said || l.find("1 clock restart(s)") != std::string::npos;
  EXPECT_TRUE(said) << "the statistics line counts the restart";
}

TEST_F(CandumpReplay, RunsTwiceToIdenticalRecordsAtFullSpeed) {
  std::ofstream log(path_);
  for (std::uint16_t n = 0; n < 20; ++n)
    for (const auto& f : frames_of(mbed_sample(n, n * 10'000u)))
      log << log_line(1'000'000'000'000 + n * 10'000 + 300, f);
  log.close();
  std::vector<ImuSample> runs[2];
  for (auto& run : runs) {
    imu_io::CandumpSource source(path_, 0.0);
    ASSERT_TRUE(source.open());
    imu_io::MbedFrameAssembler assembler;
    const imu_io::CanSourceConfig config = replay_config();
    FakeSourceContext ctx(0, true);
    ASSERT_TRUE(imu_io::run_can_acquisition(ctx, source, assembler, config));
    run = ctx.imu;
  }
  ASSERT_EQ(runs[0].size(), 20u);
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i].t_ns, runs[1][i].t_ns);
    EXPECT_EQ(runs[0][i].gyro_rad_s, runs[1][i].gyro_rad_s);
  }
}

TEST_F(CandumpReplay, PacedReplayKeepsTheLogsSpacingScaledBySpeed) {
  std::ofstream log(path_);
  for (std::uint16_t n = 0; n < 5; ++n)
    for (const auto& f : frames_of(mbed_sample(n, n * 20'000u)))
      log << log_line(1'000'000'000'000 + n * 20'000 + 300, f);  // 20 ms apart
  log.close();
  imu_io::CandumpSource source(path_, 2.0);
  ASSERT_TRUE(source.open());
  EXPECT_FALSE(source.as_fast_as_possible());
  imu_io::MbedFrameAssembler assembler;
  const imu_io::CanSourceConfig config = replay_config(2.0);
  FakeSourceContext ctx;
  const std::int64_t start = imu_io::monotonic_now_ns();
  ASSERT_TRUE(imu_io::run_can_acquisition(ctx, source, assembler, config));
  ASSERT_EQ(ctx.imu.size(), 5u);
  EXPECT_GE(imu_io::monotonic_now_ns() - start, 4 * 10'000'000 * 9 / 10) << "twice as fast: 10 ms apart";
  EXPECT_GE(ctx.imu.front().t_ns, start) << "paced replay is rebased onto CLOCK_MONOTONIC";
  for (std::size_t i = 1; i < ctx.imu.size(); ++i) EXPECT_GT(ctx.imu[i].t_ns, ctx.imu[i - 1].t_ns);
}

TEST_F(CandumpReplay, PacedReplayStopsDuringALongPauseInTheLog) {
  std::ofstream log(path_);
  for (const auto& f : frames_of(mbed_sample(0, 0))) log << log_line(1'000'000'000'000, f);
  for (const auto& f : frames_of(mbed_sample(1, 10'000))) log << log_line(1'000'100'000'000, f);  // 100 s later
  log.close();
  imu_io::CandumpSource source(path_, 1.0);
  ASSERT_TRUE(source.open());
  imu_io::MbedFrameAssembler assembler;
  const imu_io::CanSourceConfig config = replay_config(1.0);
  FakeSourceContext ctx;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    ctx.stop = true;
  });
  const std::int64_t start = imu_io::monotonic_now_ns();
  ASSERT_TRUE(imu_io::run_can_acquisition(ctx, source, assembler, config));
  stopper.join();
  EXPECT_LT(imu_io::monotonic_now_ns() - start, 5'000'000'000);
  EXPECT_EQ(ctx.imu.size(), 1u);
}

TEST_F(CandumpReplay, OpenFailsNamingAMissingFile) {
  imu_io::CandumpSource source(dir_ + "/absent.log", 0.0);
  EXPECT_FALSE(source.open());
  EXPECT_NE(source.error().find("absent.log"), std::string::npos);
}

}  // namespace
}  // namespace insd::test
