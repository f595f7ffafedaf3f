// Records -> ROS 2 / insd::msg messages: units, "unknown" markers, stamps and their source.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/dds/insd_messages.hpp"
#include "insd/dds/ros_messages.hpp"

namespace {

using namespace insd;
using namespace insd::dds;

const std::string kFrame = "base_link";

TEST(RosMessages, ImuWithoutEstimateSaysOrientationUnknown) {
  ImuSample s;
  s.gyro_rad_s = {0.1, 0.2, 0.3};
  s.accel_m_s2 = {0.0, 0.0, -9.8};
  sensor_msgs_msg_dds__Imu_ m{};
  ASSERT_TRUE(fill_imu(s, nullptr, {1'500'000'000, UtcSource::kRealtime}, kFrame, m));
  EXPECT_EQ(m.orientation_covariance[0], -1.0);
  EXPECT_EQ(m.angular_velocity.y, -0.2);
  EXPECT_EQ(m.linear_acceleration.z, 9.8);
  EXPECT_EQ(m.header.stamp.sec, 1);
  EXPECT_EQ(m.header.stamp.nanosec, 500'000'000u);
  EXPECT_STREQ(m.header.frame_id, "base_link");
}

TEST(RosMessages, ImuMarksAnInvalidGyroAndKeepsTheAccelerometer) {
  ImuSample s;
  s.flags = kImuAccelValid;
  s.accel_m_s2 = {1.0, 2.0, 3.0};
  sensor_msgs_msg_dds__Imu_ m{};
  ASSERT_TRUE(fill_imu(s, nullptr, {}, kFrame, m));
  EXPECT_EQ(m.angular_velocity_covariance[0], -1.0);
  EXPECT_EQ(m.linear_acceleration_covariance[0], 0.0);
  EXPECT_EQ(m.linear_acceleration.y, -2.0);
}

TEST(RosMessages, ImuWithNothingValidIsRejected) {
  ImuSample s;
  s.gyro_rad_s = {kNaN, 0.0, 0.0};
  s.flags = kImuGyroValid;
  sensor_msgs_msg_dds__Imu_ m{};
  EXPECT_FALSE(fill_imu(s, nullptr, {}, kFrame, m));
}

TEST(RosMessages, ImuOrientationVarianceIsInEnuAxes) {
  NavState nav;
  nav.validity = kNavAttitudeValid;
  nav.att_var_rad2 = {1e-4, 4e-4, 9e-4};  // about N, E, D
  ImuSample s;
  sensor_msgs_msg_dds__Imu_ m{};
  ASSERT_TRUE(fill_imu(s, &nav, {}, kFrame, m));
  EXPECT_DOUBLE_EQ(m.orientation_covariance[0], 4e-4);  // about E
  EXPECT_DOUBLE_EQ(m.orientation_covariance[4], 1e-4);  // about N
  EXPECT_DOUBLE_EQ(m.orientation_covariance[8], 9e-4);  // about U
}

TEST(RosMessages, MagneticFieldIsInTeslaFlu) {
  MagSample s;
  s.mag_uT = {20.0, 5.0, 40.0};
  sensor_msgs_msg_dds__MagneticField_ m{};
  ASSERT_TRUE(fill_mag(s, {}, kFrame, m));
  EXPECT_NEAR(m.magnetic_field.x, 20e-6, 1e-18);
  EXPECT_NEAR(m.magnetic_field.y, -5e-6, 1e-18);
  EXPECT_NEAR(m.magnetic_field.z, -40e-6, 1e-18);
}

TEST(RosMessages, NavSatWithoutFixSaysNoFixAndUnknownCovariance) {
  GnssFix fix;  // fix_type none, NaN position
  sensor_msgs_msg_dds__NavSatFix_ m{};
  ASSERT_TRUE(fill_navsat(fix, {}, kFrame, 4.0, m));
  EXPECT_EQ(m.status.status, -1);
  EXPECT_EQ(m.position_covariance_type, 0);
}

TEST(RosMessages, NavSatRtkIsGbasWithApproximatedCovariance) {
  GnssFix fix;
  fix.fix_type = FixType::k3D;
  fix.lat_deg = 1.0;
  fix.lon_deg = 2.0;
  fix.gga_quality = 4;
  fix.hdop = 0.5f;
  fix.vdop = 1.0f;
  sensor_msgs_msg_dds__NavSatFix_ m{};
  ASSERT_TRUE(fill_navsat(fix, {}, kFrame, 2.0, m));
  EXPECT_EQ(m.status.status, 2);
  EXPECT_EQ(m.position_covariance_type, 1);
  EXPECT_DOUBLE_EQ(m.position_covariance[0], 1.0);  // (0.5 * 2 m)^2
  EXPECT_DOUBLE_EQ(m.position_covariance[8], 4.0);  // (1.0 * 2 m)^2
}

TEST(RosMessages, OdometryTwistIsInTheBodyFrame) {
  NavState nav;
  // Facing east (yaw 90 deg), moving east at 2 m/s: forward speed 2 m/s in FLU.
  nav.q_nb = {std::cos(M_PI / 4), 0.0, 0.0, std::sin(M_PI / 4)};
  nav.v_ned_m_s = {0.0, 2.0, 0.0};
  nav.p_ned_m = {1.0, 2.0, 3.0};
  nav.validity = kNavAttitudeValid | kNavVelocityValid | kNavPositionValid;
  nav_msgs_msg_dds__Odometry_ m{};
  ASSERT_TRUE(fill_odom(nav, {}, "odom", kFrame, m));
  EXPECT_NEAR(m.twist.twist.linear.x, 2.0, 1e-12);
  EXPECT_NEAR(m.twist.twist.linear.y, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.x, 2.0);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.z, -3.0);
  EXPECT_NEAR(m.pose.pose.orientation.w, 1.0, 1e-12);  // facing east = ROS identity
}

TEST(RosMessages, OdometryWithoutPositionCarriesAHugeVariance) {
  NavState nav;
  nav.validity = kNavAttitudeValid;
  nav_msgs_msg_dds__Odometry_ m{};
  ASSERT_TRUE(fill_odom(nav, {}, "odom", kFrame, m));
  EXPECT_EQ(m.pose.covariance[0], kUnknownVariance);
  EXPECT_EQ(m.pose.pose.position.x, 0.0);
}

TEST(RosMessages, TimeBeforeTheEpochKeepsNanosecPositive) {
  builtin_interfaces_msg_dds__Time_ t{};
  fill_time({-1, UtcSource::kRealtime}, t);
  EXPECT_EQ(t.sec, -1);
  EXPECT_EQ(t.nanosec, 999'999'999u);
}

TEST(UtcClock, SwitchesToGnssOffsetOnceTheEstimateCarriesGnssTime) {
  UtcClock c;
  c.refresh_realtime();
  const Utc before = c.at(monotonic_now_ns());
  EXPECT_EQ(before.source, UtcSource::kRealtime);
  EXPECT_LT(std::llabs(before.utc_ns - realtime_now_ns()), 1'000'000'000LL);
  NavState nav;
  nav.t_ns = 1'000;
  nav.utc_ns = 5'000;
  nav.validity = kNavUtcFromGnss;
  c.observe(nav);
  const Utc after = c.at(2'000);
  EXPECT_EQ(after.source, UtcSource::kGnss);
  EXPECT_EQ(after.utc_ns, 6'000);
}

// The runtime owns UTC (core/utc_mapping.hpp): an estimate stamped from the wall clock (no GNSS
// time yet) gives the raw samples its offset too, not one the sink reads again.
TEST(UtcClock, TakesTheEstimatesWallClockOffsetAsWell) {
  UtcClock c;
  c.refresh_realtime();
  NavState nav;
  nav.t_ns = 1'000;
  nav.utc_ns = 9'000;
  c.observe(nav);
  const Utc at = c.at(1'500);
  EXPECT_EQ(at.source, UtcSource::kRealtime);
  EXPECT_EQ(at.utc_ns, 9'500);
  EXPECT_FALSE(c.gnss_known());
}

TEST(InsdMessages, NavStateKeepsValidityTimeUtcAndItsSource) {
  NavState nav;
  nav.t_ns = 42;
  nav.utc_ns = 1'700'000'000'000'000'000;
  nav.validity = kNavUtcFromGnss;
  std::snprintf(nav.estimator, sizeof nav.estimator, "ekf");
  insd_msg_NavState m{};
  fill_nav_state(nav, {}, m);
  EXPECT_EQ(m.stamp.t_mono_ns, 42);
  EXPECT_EQ(m.stamp.utc_ns, nav.utc_ns);
  EXPECT_EQ(m.stamp.utc_source, insd_msg_UTC_GNSS);
  EXPECT_STREQ(m.estimator, "ekf");
}

TEST(InsdMessages, DiagnosticsCarryStreamsAndPublisherCounts) {
  Diagnostics d;
  d.n_sources = 2;
  std::snprintf(d.sources[1].name, sizeof d.sources[1].name, "gps");
  d.sources[1].dropped = 3;
  PublisherCounts pub;
  pub.write_failures = 7;
  DiagnosticsStorage storage;
  insd_msg_Diagnostics m{};
  fill_insd_diagnostics(d, {}, pub, storage, m);
  ASSERT_EQ(m.sources._length, 2u);
  EXPECT_STREQ(m.sources._buffer[1].name, "gps");
  EXPECT_EQ(m.sources._buffer[1].dropped, 3u);
  EXPECT_EQ(m.publisher.write_failures, 7u);
  const auto statuses = diagnostic_statuses(d, pub);
  ASSERT_GE(statuses.size(), 4u);
  EXPECT_EQ(statuses[3].name, "insd: source gps");
  EXPECT_EQ(statuses[3].level, DiagLevel::kWarn);  // it dropped records
  EXPECT_EQ(statuses.back().level, DiagLevel::kWarn);  // the publisher dropped samples
}

}  // namespace
