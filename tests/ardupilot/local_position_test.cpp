// The rule every odometry output applies to its position (insd/local_position.hpp): odom_ned_m,
// the continuous local position, when it is finite; p_ned_m when not; nothing when neither is
// there. Checked on what each output actually sends: PX4's VehicleOdometry, ArduPilot's ap/tf,
// MAVLink's ODOMETRY payload and the dds sink's nav_msgs/Odometry.
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "insd/ardupilot/ardupilot_tf.hpp"
#include "insd/dds/ros_messages.hpp"
#include "insd/local_position.hpp"
#include "insd/mavlink_sink/odometry.hpp"
#include "insd/px4/px4_messages.hpp"

namespace insd {
namespace {

// A healthy estimate whose GNSS-tied position and local position differ, as after a GNSS
// correction has moved p_ned_m but not the continuous track.
NavState estimate() {
  NavState n;
  n.t_ns = 1'000'000'000;
  n.q_nb = {1.0, 0.0, 0.0, 0.0};
  n.v_ned_m_s = {1.0, 0.0, 0.0};
  n.p_ned_m = {10.0, 20.0, -5.0};
  n.pos_var_m2 = {4.0, 4.0, 9.0};
  n.odom_ned_m = {9.5, 21.0, -4.0};
  n.odom_var_m2 = {0.25, 0.5, 1.0};
  n.att_var_rad2 = {1e-4, 1e-4, 1e-4};
  n.vel_var_m2_s2 = {0.01, 0.01, 0.01};
  n.gyro_bias_var = {1e-6, 1e-6, 1e-6};
  n.validity = kNavAttitudeValid | kNavHeadingValid | kNavVelocityValid | kNavPositionValid;
  n.health = 0;
  return n;
}

// What each output sends as position N, E, D and its variance (NaN where it sends none).
struct Sent {
  Vec3 p_ned_m = kNaN3;
  Vec3 var_m2 = kNaN3;
};

Sent px4_sends(const NavState& n) {
  px4_msgs_msg_dds__VehicleOdometry_ m{};
  px4::fill_vehicle_odometry(n, 1, 1, m);
  return {{m.position[0], m.position[1], m.position[2]},
          {m.position_variance[0], m.position_variance[1], m.position_variance[2]}};
}

Sent ardupilot_sends(const NavState& n) {
  geometry_msgs_msg_dds__TransformStamped_ t{};
  tf2_msgs_msg_dds__TFMessage_ m{};
  if (!ardupilot::fill_odom_transform(n, 1, t, m)) return {};
  // (N, -E, -D) on the wire (ardupilot_tf.hpp); TF carries no variance.
  return {{t.transform.translation.x, -t.transform.translation.y, -t.transform.translation.z}, kNaN3};
}

float payload_float(const mavlink_sink::OdometryPayload& p, std::size_t offset) {
  float f;
  std::memcpy(&f, p.bytes().data() + offset, sizeof f);
  return f;
}

Sent mavlink_sends(const NavState& n) {
  using mavlink::kOdometry;
  const auto p = mavlink_sink::odometry_payload(n);
  constexpr std::size_t kCov = kOdometry.offset_of("pose_covariance");
  return {{payload_float(p, kOdometry.offset_of("x")), payload_float(p, kOdometry.offset_of("y")),
           payload_float(p, kOdometry.offset_of("z"))},
          {payload_float(p, kCov), payload_float(p, kCov + 4 * 6), payload_float(p, kCov + 4 * 11)}};
}

Sent dds_sends(const NavState& n) {
  nav_msgs_msg_dds__Odometry_ m{};
  EXPECT_TRUE(dds::fill_odom(n, dds::Utc{1, dds::UtcSource::kRealtime}, "odom", "base_link", m));
  const auto& c = m.pose.covariance;  // ENU: x east, y north, z up
  if (c[0] >= dds::kUnknownVariance) return {};
  return {{m.pose.pose.position.y, m.pose.pose.position.x, -m.pose.pose.position.z}, {c[7], c[0], c[14]}};
}

void expect_all_send(const NavState& n, const Vec3& p_ned_m, const Vec3& var_m2, const char* why) {
  SCOPED_TRACE(why);
  const struct {
    const char* name;
    Sent sent;
    bool has_variance;
  } outputs[] = {{"px4_dds", px4_sends(n), true},
                 {"ardupilot_dds", ardupilot_sends(n), false},
                 {"mavlink", mavlink_sends(n), true},
                 {"dds", dds_sends(n), true}};
  for (const auto& o : outputs) {
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(o.sent.p_ned_m[i], p_ned_m[i], 1e-5) << o.name << " position " << i;
      if (o.has_variance) {
        EXPECT_NEAR(o.sent.var_m2[i], var_m2[i], 1e-6) << o.name << " variance " << i;
      }
    }
  }
}

void expect_none_sends(const NavState& n) {
  for (const Sent& s : {px4_sends(n), ardupilot_sends(n), mavlink_sends(n), dds_sends(n)})
    for (double v : s.p_ned_m) EXPECT_TRUE(std::isnan(v));
  EXPECT_EQ(mavlink_sink::quality_percent(n), -1) << "a NaN pose must say failed";
}

TEST(OdometryPosition, EveryOutputSendsTheLocalPositionWhenItIsFinite) {
  const NavState n = estimate();
  expect_all_send(n, n.odom_ned_m, n.odom_var_m2, "odom_ned_m finite");
  EXPECT_TRUE(local_position(n).continuous);
}

TEST(OdometryPosition, ANonFiniteLocalPositionFallsBackToTheGnssTiedOne) {
  NavState n = estimate();
  n.odom_ned_m[2] = kNaN;  // one NaN component: the whole local position is absent
  expect_all_send(n, n.p_ned_m, n.pos_var_m2, "odom_ned_m has a NaN");
  EXPECT_FALSE(local_position(n).continuous);
  n.odom_ned_m = kNaN3;  // an estimator that keeps none
  expect_all_send(n, n.p_ned_m, n.pos_var_m2, "odom_ned_m NaN");
}

TEST(OdometryPosition, TheLocalPositionIsSentWithoutAValidGnssTiedPosition) {
  // The local track goes on when p_ned_m is not valid (before the first fix is fused, say).
  NavState n = estimate();
  n.validity &= ~static_cast<std::uint32_t>(kNavPositionValid);
  n.p_ned_m = kNaN3;
  expect_all_send(n, n.odom_ned_m, n.odom_var_m2, "p_ned_m invalid");
  EXPECT_GT(mavlink_sink::quality_percent(n), 0);
}

TEST(OdometryPosition, NeitherPositionMeansNoneIsSent) {
  NavState n = estimate();
  n.odom_ned_m = kNaN3;
  n.validity &= ~static_cast<std::uint32_t>(kNavPositionValid);
  expect_none_sends(n);
  n.validity |= kNavPositionValid;  // valid but not finite
  n.p_ned_m[0] = kNaN;
  expect_none_sends(n);
}

}  // namespace
}  // namespace insd
