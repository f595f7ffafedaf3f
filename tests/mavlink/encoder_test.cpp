// The MAVLink 2 encoder against the specification (CRC, CRC_EXTRA, field order, truncation) and
// against an independent implementation: every frame is decoded by node-mavlink (npm).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "insd/mavlink/frame.hpp"
#include "insd/mavlink/messages.hpp"
#include "insd/mavlink_sink/odometry.hpp"
#include "nav_fixture.hpp"
#include "node_decoder.hpp"

namespace insd::mavlink_test {
namespace {

using namespace insd::mavlink;
using mavlink_sink::odometry_payload;


TEST(X25Crc, CheckValueOfMcrf4xx) {
  X25Crc crc;
  crc.add(std::string_view("123456789"));
  EXPECT_EQ(crc.value(), 0x6F91);  // CRC-16/MCRF4XX's published check value
}

TEST(MessageDef, CrcExtraComputedFromTheXmlFieldLists) {
  EXPECT_EQ(kHeartbeat.crc_extra(), 50);
  EXPECT_EQ(kOdometry.crc_extra(), 91);  // reset_counter, estimator_type, quality (extensions) left out
  EXPECT_EQ(kGpsInput.crc_extra(), 151);  // yaw (extension) left out
}

TEST(MessageDef, BaseFieldsBySizeThenExtensionsInXmlOrder) {
  EXPECT_EQ(kHeartbeat.offset_of("custom_mode"), 0u);
  EXPECT_EQ(kHeartbeat.offset_of("type"), 4u);
  EXPECT_EQ(kHeartbeat.offset_of("mavlink_version"), 8u);
  EXPECT_EQ(kHeartbeat.max_payload_length(), 9u);
  EXPECT_EQ(kOdometry.offset_of("time_usec"), 0u);
  EXPECT_EQ(kOdometry.offset_of("x"), 8u);
  EXPECT_EQ(kOdometry.offset_of("q"), 20u);
  EXPECT_EQ(kOdometry.offset_of("pose_covariance"), 60u);
  EXPECT_EQ(kOdometry.offset_of("velocity_covariance"), 144u);
  EXPECT_EQ(kOdometry.offset_of("frame_id"), 228u);  // uint8 base fields after every float
  EXPECT_EQ(kOdometry.offset_of("child_frame_id"), 229u);
  EXPECT_EQ(kOdometry.offset_of("reset_counter"), 230u);
  EXPECT_EQ(kOdometry.offset_of("quality"), 232u);
  EXPECT_EQ(kOdometry.max_payload_length(), 233u);
  EXPECT_EQ(kGpsInput.offset_of("time_week_ms"), 8u);
  EXPECT_EQ(kGpsInput.offset_of("vert_accuracy"), 52u);
  EXPECT_EQ(kGpsInput.offset_of("ignore_flags"), 56u);  // uint16 in XML order: before time_week
  EXPECT_EQ(kGpsInput.offset_of("time_week"), 58u);
  EXPECT_EQ(kGpsInput.offset_of("gps_id"), 60u);
  EXPECT_EQ(kGpsInput.offset_of("satellites_visible"), 62u);
  EXPECT_EQ(kGpsInput.offset_of("yaw"), 63u);
  EXPECT_EQ(kGpsInput.max_payload_length(), 65u);
}

TEST(Frame, HeaderLayout) {
  const auto f = encoded(mavlink_sink::heartbeat_payload(kMavStateActive), 42);
  ASSERT_EQ(f.size(), 10u + 9u + 2u);
  EXPECT_EQ(f[0], 0xFD);
  EXPECT_EQ(f[1], 9);
  EXPECT_EQ(f[2], 0);
  EXPECT_EQ(f[3], 0);
  EXPECT_EQ(f[4], 42);
  EXPECT_EQ(f[5], 1);
  EXPECT_EQ(f[6], 197);
  EXPECT_EQ(f[7] | f[8] | f[9], 0);
  const auto o = encoded(odometry_payload(valid_nav(1'000'000, 0, 0, 0, {1, 2, 3}, {4, 5, 6})));
  EXPECT_EQ(o[7] | (o[8] << 8) | (o[9] << 16), 331);
}

TEST(Frame, TrailingZerosTruncatedFirstByteKept) {
  Payload<kOdometry> zero;
  EXPECT_EQ(encoded(zero)[1], 1);  // all zeros: one byte still goes out
  Payload<kOdometry> p;
  p.put(kOdometry.offset_of("time_usec"), std::uint64_t{0x0102});
  p.put(kOdometry.offset_of("x"), 1.5f);
  const auto f = encoded(p);
  EXPECT_EQ(f[1], 12);  // up to the last non-zero byte of x
  const DecodeResult r = decode_with_node(f);
  const std::vector<Decoded> found = r.named("ODOMETRY");
  ASSERT_EQ(found.size(), 1u);
  const Decoded& d = found[0];
  EXPECT_EQ(d.number("len"), 12);
  EXPECT_EQ(d.number("time_usec"), 258);
  EXPECT_EQ(d.number("x"), 1.5);
  EXPECT_EQ(d.number("frame_id"), 0);  // filled back with zeros by the receiver
  EXPECT_EQ(d.number("quality"), 0);
  EXPECT_EQ(r.summary.number("crc_errors"), 0);
}

TEST(NodeMavlink, HeartbeatNamesInsdsComponent) {
  const DecodeResult r = decode_with_node(encoded(mavlink_sink::heartbeat_payload(kMavStateActive), 3));
  const std::vector<Decoded> found = r.named("HEARTBEAT");
  ASSERT_EQ(found.size(), 1u);
  const Decoded& d = found[0];
  EXPECT_EQ(d.number("magic"), 0xFD);
  EXPECT_EQ(d.number("seq"), 3);
  EXPECT_EQ(d.number("sysid"), 1);
  EXPECT_EQ(d.number("compid"), 197);  // MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
  EXPECT_EQ(d.number("type"), 18);     // MAV_TYPE_ONBOARD_CONTROLLER
  EXPECT_EQ(d.number("autopilot"), 8); // MAV_AUTOPILOT_INVALID
  EXPECT_EQ(d.number("system_status"), 4);
  EXPECT_EQ(d.number("mavlink_version"), 3);
  EXPECT_EQ(r.summary.number("valid"), 1);
  EXPECT_EQ(r.summary.number("crc_errors"), 0);
}

// A 90 deg yaw, a 30 deg roll and a climb while flying east: the frames ArduPilot's
// handle_odometry accepts (LOCAL_FRD / BODY_FRD), and its own step back to the earth frame
// (q * v_body) gives insd's NED velocity.
TEST(NodeMavlink, OdometryFramesAndValues) {
  const NavState nav = valid_nav(123'456'789'000, 30.0, 0.0, 90.0, {0.0, 4.0, -2.0}, {10.0, 20.0, -15.0});
  const DecodeResult r = decode_with_node(encoded(odometry_payload(nav)));
  const std::vector<Decoded> found = r.named("ODOMETRY");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(r.summary.number("crc_errors"), 0);
  const Decoded& d = found[0];
  EXPECT_EQ(d.number("time_usec"), 123'456'789);
  EXPECT_EQ(d.number("frame_id"), 20);        // MAV_FRAME_LOCAL_FRD
  EXPECT_EQ(d.number("child_frame_id"), 12);  // MAV_FRAME_BODY_FRD
  EXPECT_EQ(d.number("x"), 10.0);
  EXPECT_EQ(d.number("y"), 20.0);
  EXPECT_EQ(d.number("z"), -15.0);
  const Eigen::Quaterniond q(d.number("q[0]"), d.number("q[1]"), d.number("q[2]"), d.number("q[3]"));
  const Eigen::Vector3d rpy = navmath::euler_from_quat(q);
  EXPECT_NEAR(navmath::rad_to_deg(rpy.x()), 30.0, 1e-4);
  EXPECT_NEAR(navmath::rad_to_deg(rpy.y()), 0.0, 1e-4);
  EXPECT_NEAR(navmath::rad_to_deg(rpy.z()), 90.0, 1e-4);
  const Eigen::Vector3d v_body(d.number("vx"), d.number("vy"), d.number("vz"));
  // Yawed to east and rolled right: the eastward 4 m/s is all forward; the climb (-2 m/s down)
  // splits between body right and down by the roll.
  EXPECT_NEAR(v_body.x(), 4.0, 1e-5);
  EXPECT_NEAR(v_body.y(), -2.0 * std::sin(navmath::deg_to_rad(30.0)), 1e-5);
  EXPECT_NEAR(v_body.z(), -2.0 * std::cos(navmath::deg_to_rad(30.0)), 1e-5);
  const Eigen::Vector3d v_earth = q * v_body;  // what ArduPilot does with it
  EXPECT_NEAR(v_earth.x(), 0.0, 1e-5);
  EXPECT_NEAR(v_earth.y(), 4.0, 1e-5);
  EXPECT_NEAR(v_earth.z(), -2.0, 1e-5);
  EXPECT_NEAR(d.number("rollspeed"), 0.1, 1e-7);
  EXPECT_NEAR(d.number("pitchspeed"), -0.2, 1e-7);
  EXPECT_NEAR(d.number("yawspeed"), 0.3, 1e-7);
  // Pose: N, E, D then roll, pitch, yaw on the diagonal; nothing off it.
  const double pose_diag[6] = {1.0, 2.0, 3.0, 1e-4, 2e-4, 3e-4};
  for (int i = 0; i < 21; ++i) {
    const double v = d.number("pose_covariance[" + std::to_string(i) + "]");
    double want = 0.0;
    for (int k = 0; k < 6; ++k)
      if (mavlink_sink::kCovDiagonal[k] == i) want = pose_diag[k];
    EXPECT_NEAR(v, want, want * 1e-6) << "pose_covariance[" << i << "]";
  }
  // ArduPilot's error figures: sqrt of the summed variances.
  EXPECT_NEAR(std::sqrt(d.number("pose_covariance[0]") + d.number("pose_covariance[6]") + d.number("pose_covariance[11]")),
              std::sqrt(6.0), 1e-6);
  // Velocity variances in the body frame: with yaw 90 the north variance (0.01) is body right's
  // before the roll; the trace is the frame's invariant.
  const double trace = d.number("velocity_covariance[0]") + d.number("velocity_covariance[6]") +
                       d.number("velocity_covariance[11]");
  EXPECT_NEAR(trace, 0.06, 1e-7);
  EXPECT_NEAR(d.number("velocity_covariance[0]"), 0.02, 1e-7);  // body forward = east
  EXPECT_NEAR(d.number("velocity_covariance[15]"), 1e-6, 1e-12);
  EXPECT_EQ(d.number("reset_counter"), 7);
  EXPECT_EQ(d.number("estimator_type"), 5);  // MAV_ESTIMATOR_TYPE_GPS_INS
  EXPECT_EQ(d.number("quality"), 100);
}

TEST(NodeMavlink, UnknownPartsAreNaNFirstAndMarkedFailed) {
  NavState nav = valid_nav(2'000'000, 0.0, 0.0, 0.0, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  nav.validity = kNavAttitudeValid | kNavHeadingValid;  // no GNSS yet: no position, no velocity
  nav.p_ned_m = kNaN3;
  nav.v_ned_m_s = kNaN3;
  const DecodeResult r = decode_with_node(encoded(odometry_payload(nav)));
  const std::vector<Decoded> found = r.named("ODOMETRY");
  ASSERT_EQ(found.size(), 1u);
  const Decoded& d = found[0];
  EXPECT_TRUE(std::isnan(d.number("x")));
  EXPECT_TRUE(std::isnan(d.number("vx")));
  EXPECT_TRUE(std::isnan(d.number("pose_covariance[0]")));
  EXPECT_TRUE(std::isnan(d.number("velocity_covariance[0]")));
  EXPECT_EQ(d.number("q[0]"), 1.0);  // the attitude is still sent
  EXPECT_EQ(d.number("quality"), -1);  // "failed": ArduPilot (VISO_QUAL_MIN >= 0) does not fuse it
}

TEST(Quality, FromHealthAndValidity) {
  NavState nav = valid_nav(0, 0, 0, 0, {0, 0, 0}, {0, 0, 0});
  EXPECT_EQ(mavlink_sink::quality_percent(nav), 100);
  nav.health = kHealthDeadReckoning;
  EXPECT_EQ(mavlink_sink::quality_percent(nav), 30);
  nav.health = 0;
  nav.active = 1;
  EXPECT_EQ(mavlink_sink::quality_percent(nav), 50);
  nav.active = 0;
  nav.validity = kNavAttitudeValid | kNavVelocityValid | kNavPositionValid;  // heading free-running
  EXPECT_EQ(mavlink_sink::quality_percent(nav), 20);
  nav.validity |= kNavHeadingValid;
  nav.health = kHealthGnssRejected | kHealthMagDisturbed;
  EXPECT_EQ(mavlink_sink::quality_percent(nav), 70);
  nav.health = kHealthNumericalFault;
  EXPECT_EQ(mavlink_sink::quality_percent(nav), -1);
  EXPECT_EQ(mavlink_sink::system_status(nav), kMavStateCritical);
  nav.health = kHealthInitialising;
  EXPECT_EQ(mavlink_sink::quality_percent(nav), -1);
  EXPECT_FALSE(mavlink_sink::publishable(nav));
  EXPECT_EQ(mavlink_sink::system_status(nav), kMavStateStandby);
}

}  // namespace
}  // namespace insd::mavlink_test
