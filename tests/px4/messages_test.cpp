// NavState -> PX4's VehicleOdometry / AuxGlobalPosition: frames, NaN for invalid parts,
// variances, quality, reset counter; topic names, the rate gate and the clock.
#include <cmath>

#include <gtest/gtest.h>

#include "insd/px4/px4_messages.hpp"
#include "insd/dds/rate_gate.hpp"
#include "px4_test_support.hpp"

namespace insd::px4 {
namespace {

using test::kDeg;
using test::nav_at;

px4_msgs_msg_dds__VehicleOdometry_ odom_of(const NavState& n) {
  px4_msgs_msg_dds__VehicleOdometry_ m{};
  fill_vehicle_odometry(n, 111, 222, m);
  return m;
}

// A body vector rotated into the pose frame by the message's quaternion (w, x, y, z).
Eigen::Vector3d to_world(const px4_msgs_msg_dds__VehicleOdometry_& m, const Eigen::Vector3d& body) {
  const Eigen::Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
  return q * body;
}

TEST(Px4Odometry, YawOf90DegreesPointsTheNoseEast) {
  const auto m = odom_of(nav_at(1, 90.0, 0.0, 0.0));
  EXPECT_EQ(m.pose_frame, kPoseFrameNed);
  const Eigen::Vector3d nose = to_world(m, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(nose.x(), 0.0, 1e-6);
  EXPECT_NEAR(nose.y(), 1.0, 1e-6);  // east
  EXPECT_NEAR(nose.z(), 0.0, 1e-6);
  EXPECT_NEAR(m.q[0], std::cos(45.0 * kDeg), 1e-7);
  EXPECT_NEAR(m.q[3], std::sin(45.0 * kDeg), 1e-7);
  // About a vertical body axis the NED variances swap N and E into the body's x and y.
  EXPECT_NEAR(m.orientation_variance[0], 4e-4, 1e-9);
  EXPECT_NEAR(m.orientation_variance[1], 1e-4, 1e-9);
  EXPECT_NEAR(m.orientation_variance[2], 9e-4, 1e-9);
}

TEST(Px4Odometry, RollOf30DegreesDropsTheRightWing) {
  const auto m = odom_of(nav_at(1, 0.0, 0.0, 30.0));
  const Eigen::Vector3d right = to_world(m, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(right.x(), 0.0, 1e-6);
  EXPECT_NEAR(right.y(), std::cos(30.0 * kDeg), 1e-6);
  EXPECT_NEAR(right.z(), std::sin(30.0 * kDeg), 1e-6);  // down: positive D
  const double c2 = std::pow(std::cos(30.0 * kDeg), 2), s2 = std::pow(std::sin(30.0 * kDeg), 2);
  EXPECT_NEAR(m.orientation_variance[0], 1e-4, 1e-9);
  EXPECT_NEAR(m.orientation_variance[1], c2 * 4e-4 + s2 * 9e-4, 1e-9);
  EXPECT_NEAR(m.orientation_variance[2], s2 * 4e-4 + c2 * 9e-4, 1e-9);
}

TEST(Px4Odometry, AClimbIsNegativeDownVelocityAndPositionIsInsdsLocalNed) {
  const auto m = odom_of(nav_at(1, 0.0, 0.0, 0.0, 3.0));
  EXPECT_EQ(m.velocity_frame, kVelocityFrameNed);
  EXPECT_FLOAT_EQ(m.velocity[0], 2.0f);
  EXPECT_FLOAT_EQ(m.velocity[1], 1.0f);
  EXPECT_FLOAT_EQ(m.velocity[2], -3.0f);
  EXPECT_FLOAT_EQ(m.position[0], 12.5f);
  EXPECT_FLOAT_EQ(m.position[1], -3.25f);
  EXPECT_FLOAT_EQ(m.position[2], -10.0f);
  EXPECT_FLOAT_EQ(m.angular_velocity[2], 0.3f);  // body rate, FRD as insd's
  EXPECT_EQ(m.timestamp, 111u);
  EXPECT_EQ(m.timestamp_sample, 222u);
}

TEST(Px4Odometry, VariancesComeFromTheCovariance) {
  NavState n = nav_at(1, 0.0, 0.0, 0.0);
  n.pos_var_m2 = {7.0, 8.0, 9.0};
  n.vel_var_m2_s2 = {0.5, 0.25, 0.125};
  const auto m = odom_of(n);
  EXPECT_FLOAT_EQ(m.position_variance[0], 7.0f);
  EXPECT_FLOAT_EQ(m.position_variance[1], 8.0f);
  EXPECT_FLOAT_EQ(m.position_variance[2], 9.0f);
  EXPECT_FLOAT_EQ(m.velocity_variance[0], 0.5f);
  EXPECT_FLOAT_EQ(m.velocity_variance[2], 0.125f);
  EXPECT_FLOAT_EQ(m.orientation_variance[0], 1e-4f);  // level, north: body axes = NED axes
}

TEST(Px4Odometry, AFreeRunningHeadingIsFrdNeverUnknown) {
  NavState n = nav_at(1, 30.0, 0.0, 0.0);
  n.validity &= ~kNavHeadingValid;
  EXPECT_EQ(odom_of(n).pose_frame, kPoseFrameFrd);
  n.validity = 0;  // nothing valid at all: still a frame PX4 knows
  EXPECT_EQ(odom_of(n).pose_frame, kPoseFrameFrd);
}

TEST(Px4Odometry, InvalidPartsAreNaNAsTheMessageSays) {
  NavState n = nav_at(1, 0.0, 0.0, 0.0);
  n.validity = kNavAttitudeValid | kNavHeadingValid;  // no velocity, no position
  auto m = odom_of(n);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(m.position[i]));
    EXPECT_TRUE(std::isnan(m.position_variance[i]));
    EXPECT_TRUE(std::isnan(m.velocity[i]));
    EXPECT_TRUE(std::isnan(m.velocity_variance[i]));
    EXPECT_FALSE(std::isnan(m.angular_velocity[i]));
    EXPECT_FALSE(std::isnan(m.orientation_variance[i]));
  }
  EXPECT_FALSE(std::isnan(m.q[0]));
  n.validity = 0;  // no attitude either
  m = odom_of(n);
  EXPECT_TRUE(std::isnan(m.q[0]));
  EXPECT_TRUE(std::isnan(m.angular_velocity[0]));
  EXPECT_TRUE(std::isnan(m.orientation_variance[0]));
  EXPECT_EQ(m.quality, 0);
  // A part flagged valid whose numbers are not finite goes out as NaN too, whole.
  n = nav_at(1, 0.0, 0.0, 0.0);
  n.v_ned_m_s[1] = std::nan("");
  m = odom_of(n);
  EXPECT_TRUE(std::isnan(m.velocity[0]) && std::isnan(m.velocity[2]));
}

TEST(Px4Odometry, ResetCounterIsNavStates) {
  NavState n = nav_at(1, 0.0, 0.0, 0.0);
  n.reset_counter = 41;
  EXPECT_EQ(odom_of(n).reset_counter, 41);
  n.reset_counter = 255;
  EXPECT_EQ(odom_of(n).reset_counter, 255);
  ++n.reset_counter;  // wraps as PX4's uint8 does
  EXPECT_EQ(odom_of(n).reset_counter, 0);
}

TEST(Px4Odometry, QualityFollowsTheHealth) {
  NavState n = nav_at(1, 0.0, 0.0, 0.0);
  EXPECT_EQ(px4_quality(n), 100);
  n.active = 1;
  EXPECT_EQ(px4_quality(n), 75);
  n.health = kHealthMagDisturbed;
  EXPECT_EQ(px4_quality(n), 50);
  n.health = kHealthGnssRejected;
  EXPECT_EQ(px4_quality(n), 50);
  n.health = kHealthDeadReckoning | kHealthGnssRejected;
  EXPECT_EQ(px4_quality(n), 25);
  n.health = kHealthInitialising | kHealthDeadReckoning;
  EXPECT_EQ(px4_quality(n), 10);
  n.health = kHealthNumericalFault | kHealthInitialising;
  EXPECT_EQ(px4_quality(n), 1);
  n.validity &= ~kNavAttitudeValid;
  EXPECT_EQ(px4_quality(n), 0);
}

TEST(Px4AuxGlobalPosition, LatLonAmslAndSigmasFromTheCovariance) {
  NavState n = nav_at(1, 0.0, 0.0, 0.0);
  n.reset_counter = 7;
  px4_msgs_msg_dds__AuxGlobalPosition_ m{};
  ASSERT_TRUE(fill_aux_global_position(n, 5, 6, 3, m));
  EXPECT_EQ(m.timestamp, 5u);
  EXPECT_EQ(m.timestamp_sample, 6u);
  EXPECT_EQ(m.id, 3);
  EXPECT_EQ(m.source, kAgpSourceEstimator);
  EXPECT_EQ(m.lat, 47.408123456789);  // double on the wire: no rounding
  EXPECT_EQ(m.lon, 8.507712345678);
  EXPECT_FLOAT_EQ(m.alt, 510.0f);     // AMSL, not the ellipsoidal 558
  EXPECT_FLOAT_EQ(m.eph, 1.5f);       // sqrt(max(1, 2.25))
  EXPECT_FLOAT_EQ(m.epv, 2.0f);
  EXPECT_EQ(m.lat_lon_reset_counter, 7);
  n.alt_msl_m = std::nan("");  // no geoid separation known yet: no altitude, no epv
  ASSERT_TRUE(fill_aux_global_position(n, 5, 6, 3, m));
  EXPECT_TRUE(std::isnan(m.alt));
  EXPECT_TRUE(std::isnan(m.epv));
  EXPECT_FALSE(std::isnan(m.eph));
  n.validity &= ~kNavPositionValid;
  EXPECT_FALSE(fill_aux_global_position(n, 5, 6, 3, m));
}

TEST(Px4Topics, NamesAsPx4sClientBuildsThem) {
  EXPECT_EQ(px4_topic_name("", "vehicle_visual_odometry", 0), "rt/fmu/in/vehicle_visual_odometry");
  EXPECT_EQ(px4_topic_name("uav_1", "aux_global_position", 0), "rt/uav_1/fmu/in/aux_global_position");
  EXPECT_EQ(px4_topic_name("", "vehicle_visual_odometry", 2), "rt/fmu/in/vehicle_visual_odometry_v2");
  Px4Sink sink;
  toml::table o;
  o.insert("namespace", "/uav_2/");
  ASSERT_TRUE(sink.configure(PluginConfig{o, "px4_dds", "", {}}));
  EXPECT_EQ(sink.topic_name(Px4TopicId::kVisualOdometry), "rt/uav_2/fmu/in/vehicle_visual_odometry");
  EXPECT_STREQ(px4_topic_catalogue()[0].descriptor->m_typename, "px4_msgs::msg::dds_::VehicleOdometry_");
  EXPECT_STREQ(px4_topic_catalogue()[1].descriptor->m_typename, "px4_msgs::msg::dds_::AuxGlobalPosition_");
}

TEST(Px4Topics, UnknownTopicIsRefused) {
  Px4Sink sink;
  toml::table o;
  o.insert("topics", toml::array{"vehicle_odometry"});
  const Status st = sink.configure(PluginConfig{o, "px4_dds", "", {}});
  EXPECT_FALSE(st);
  EXPECT_NE(st.message().find("vehicle_visual_odometry"), std::string::npos);
}

TEST(Px4RateGate, FiftyHertzOutOfAJitteryHundred) {
  dds::RateGate gate;
  gate.set_rate(50.0);
  int admitted = 0;
  for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz, the newest IMU sample's time +-1 ms
    const std::int64_t jitter_ns = (i % 3 - 1) * 1'000'000;
    admitted += gate.admit(std::int64_t{i} * 10'000'000 + jitter_ns) ? 1 : 0;
  }
  EXPECT_EQ(admitted, 500);
}

TEST(Px4RateGate, AGapRestartsTheGridWithoutABurst) {
  dds::RateGate gate;
  gate.set_rate(50.0);
  EXPECT_TRUE(gate.admit(0));
  EXPECT_TRUE(gate.admit(20'000'000));
  EXPECT_TRUE(gate.admit(1'000'000'000));   // after a 1 s stall
  EXPECT_FALSE(gate.admit(1'010'000'000));  // not the missed slots
  EXPECT_TRUE(gate.admit(1'020'000'000));
}

TEST(Px4Clock, TimestampsAreRealtimeMicroseconds) {
  // PX4's timesync runs against the agent host's CLOCK_REALTIME (see px4_sink.hpp): a sample at
  // monotonic "now" must come out as realtime "now" in microseconds.
  dds::UtcClock clock;
  clock.refresh_realtime();
  const std::uint64_t us = agent_time_us(clock, dds::monotonic_now_ns());
  const auto real_us = static_cast<std::uint64_t>(dds::realtime_now_ns() / 1000);
  EXPECT_LE(us, real_us);
  EXPECT_LT(real_us - us, 10'000u);
}

TEST(Px4Sink, PublishesAtTheConfiguredRateOnTheEstimatesClock) {
  auto sink = test::started_px4_sink(test::px4_options(dds::test::unique_namespace("rate"), 50.0));
  for (int i = 0; i < 200; ++i) sink->consume(test::record_of(nav_at(std::int64_t{i} * 10'000'000, 0, 0, 0)));
  EXPECT_EQ(sink->counts().written, 200u);  // 100 odometry + 100 aux global position
  EXPECT_EQ(sink->counts().skipped_by_rate, 100u);
  EXPECT_EQ(sink->counts().write_failures, 0u);
}

}  // namespace
}  // namespace insd::px4
