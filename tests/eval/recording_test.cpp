#include <gtest/gtest.h>

#include <cmath>

#include "insd/eval/recording.hpp"
#include "temp_dir.hpp"

namespace insd::eval {
namespace {

std::vector<ImuSample> some_imu(std::size_t n) {
  std::vector<ImuSample> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i].t_ns = static_cast<std::int64_t>(i) * 5'000'000;
    v[i].gyro_rad_s = {0.001 * static_cast<double>(i % 7), 0.0, -0.002 * static_cast<double>(i % 3)};
    v[i].accel_m_s2 = {0.01 * static_cast<double>(i % 11), 0.0, 9.81};
  }
  return v;
}

TEST(ImuTimeOffset, FindsTheShiftOfARealTimeRecordingThatStartedLate) {
  const std::vector<ImuSample> data = some_imu(200);
  // A real-time replay from start_s = 0.5 s (sample 100), stamped in CLOCK_MONOTONIC.
  std::vector<ImuSample> rec(data.begin() + 100, data.end());
  const std::int64_t offset = 123'456'789'000'000;
  for (ImuSample& s : rec) s.t_ns += offset;
  const auto found = imu_time_offset(rec, data);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, offset);
}

TEST(ImuTimeOffset, NoMatchingSampleGivesNothing) {
  const std::vector<ImuSample> data = some_imu(50);
  std::vector<ImuSample> rec = some_imu(5);
  for (ImuSample& s : rec) s.accel_m_s2[1] = 3.0;  // values the data set never had
  EXPECT_FALSE(imu_time_offset(rec, data).has_value());
}

TEST(ReadRecording, OnlyTheQuaternionIsRequiredAndRowsWithoutAttitudeAreLeftOut) {
  test::TempDir d;
  d.write("nav0/data.csv", "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],lat [deg]\n"
                           "1,,,,,\n2,1,0,0,0,45.5\n3,1,0,0,0,\n");
  const Recording r = read_recording(d.path());
  ASSERT_EQ(r.track.size(), 2u);
  EXPECT_EQ(r.track.samples()[0].t_ns, 2);
  EXPECT_DOUBLE_EQ(r.track.samples()[0].lla[0], 45.5);
  EXPECT_TRUE(std::isnan(r.track.samples()[1].lla[0]));
  EXPECT_FALSE(r.info.present);
  EXPECT_TRUE(r.imu.empty());
}

TEST(ReadRecording, WhatTheEstimatorDeclaresInvalidIsNotScored) {
  test::TempDir d;
  // Row 1: attitude not valid (levelling while accelerating); row 2: attitude valid, position not;
  // row 3: both valid.
  d.write("nav0/data.csv", "#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],lat [deg],validity [hex]\n"
                           "1,1,0,0,0,45.5,0x0\n2,1,0,0,0,45.5,0x1\n3,1,0,0,0,45.5,0xf\n");
  const Recording r = read_recording(d.path());
  ASSERT_EQ(r.track.size(), 2u);
  EXPECT_EQ(r.track.samples()[0].t_ns, 2);
  EXPECT_TRUE(std::isnan(r.track.samples()[0].lla[0]));
  EXPECT_DOUBLE_EQ(r.track.samples()[1].lla[0], 45.5);
}

TEST(ReadRecording, MissingQuaternionColumnOrNav0IsAnError) {
  test::TempDir d;
  d.write("a/nav0/data.csv", "#timestamp [ns],lat [deg]\n1,2\n");
  EXPECT_THROW((void)read_recording(d.path() / "a"), asl::DataError);
  EXPECT_THROW((void)read_recording(d.path() / "b"), asl::DataError);
}

}  // namespace
}  // namespace insd::eval
