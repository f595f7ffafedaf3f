// ardupilot_dds: what ArduPilot makes of insd's transform. ArduPilot's own conversion
// (AP_DDS_External_Odom::convert_transform: translation (x, -y, -z), rotation (w, x, -y, -z), to
// NED/FRD) is applied to what insd sends and must give back insd's NED position and attitude, for
// a 90 deg yaw, a 30 deg roll and a climb; then a reader with ArduPilot's QoS on rt/ap/tf gets
// every sample over loopback.
#include <cmath>

#include <gtest/gtest.h>

#include "../dds/dds_test_support.hpp"
#include "../px4/px4_test_support.hpp"
#include "insd/ardupilot/ardupilot_sink.hpp"
#include "insd/ardupilot/ardupilot_tf.hpp"

namespace insd::ardupilot {
namespace {

using px4::test::nav_at;

struct ApPose {
  Eigen::Vector3d p_ned;
  Eigen::Quaterniond q_nb;
};
// ArduPilot's side, as its source does it.
ApPose as_ardupilot_reads(const geometry_msgs_msg_dds__Transform_& t) {
  return {{t.translation.x, -t.translation.y, -t.translation.z},
          Eigen::Quaterniond(t.rotation.w, t.rotation.x, -t.rotation.y, -t.rotation.z)};
}

void expect_round_trip(const NavState& n) {
  geometry_msgs_msg_dds__TransformStamped_ ts{};
  tf2_msgs_msg_dds__TFMessage_ msg{};
  ASSERT_TRUE(fill_odom_transform(n, 1'700'000'000'123'456'789, ts, msg));
  ASSERT_EQ(msg.transforms._length, 1u);
  EXPECT_STREQ(ts.header.frame_id, "odom");
  EXPECT_STREQ(ts.child_frame_id, "base_link");
  EXPECT_EQ(ts.header.stamp.sec, 1'700'000'000);
  EXPECT_EQ(ts.header.stamp.nanosec, 123'456'789u);
  const ApPose ap = as_ardupilot_reads(ts.transform);
  EXPECT_NEAR((ap.p_ned - navmath::to_eigen(n.p_ned_m)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ap.q_nb.angularDistance(navmath::to_eigen(n.q_nb)), 0.0, 1e-9);
}

TEST(ArduPilotTf, ArduPilotsConversionGivesBackInsdsPose) {
  expect_round_trip(nav_at(1, 90.0, 0.0, 0.0));
  expect_round_trip(nav_at(1, 0.0, 0.0, 30.0));
  NavState climb = nav_at(1, 45.0, 5.0, 0.0, 3.0);
  climb.p_ned_m = {3.0, 4.0, -25.0};
  expect_round_trip(climb);
}

TEST(ArduPilotTf, TheRosSideIsFluInANorthWestUpOdomFrame) {
  // Facing east (yaw 90 deg): the FLU nose (x) points to ROS odom's -y (east = -west), 25 m up is +z.
  NavState n = nav_at(1, 90.0, 0.0, 0.0);
  n.p_ned_m = {10.0, 20.0, -25.0};
  geometry_msgs_msg_dds__TransformStamped_ ts{};
  tf2_msgs_msg_dds__TFMessage_ msg{};
  ASSERT_TRUE(fill_odom_transform(n, 0, ts, msg));
  EXPECT_DOUBLE_EQ(ts.transform.translation.x, 10.0);   // north
  EXPECT_DOUBLE_EQ(ts.transform.translation.y, -20.0);  // west
  EXPECT_DOUBLE_EQ(ts.transform.translation.z, 25.0);   // up
  const Eigen::Quaterniond q(ts.transform.rotation.w, ts.transform.rotation.x, ts.transform.rotation.y,
                             ts.transform.rotation.z);
  const Eigen::Vector3d nose = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose.y(), -1.0, 1e-9);
}

TEST(ArduPilotTf, NoTransformWithoutAttitudeAndPosition) {
  geometry_msgs_msg_dds__TransformStamped_ ts{};
  tf2_msgs_msg_dds__TFMessage_ msg{};
  NavState n = nav_at(1, 0.0, 0.0, 0.0);
  n.validity &= ~kNavPositionValid;
  EXPECT_FALSE(fill_odom_transform(n, 0, ts, msg));
  n = nav_at(1, 0.0, 0.0, 0.0);
  n.validity &= ~kNavAttitudeValid;
  EXPECT_FALSE(fill_odom_transform(n, 0, ts, msg));
}

TEST(ArduPilotTf, AReaderWithArduPilotsQosGetsEverySample) {
  toml::table o;
  o.insert("domain", dds::test::test_domain());
  o.insert("rate_hz", 1000.0);
  o.insert("cyclone_config", dds::test::loopback_config());
  ArduPilotSink sink;
  ASSERT_TRUE(sink.configure(PluginConfig{o, "ardupilot_dds", "", {}}));
  ASSERT_TRUE(sink.start());
  // ArduPilot's side: another participant, its reader QoS (best effort, volatile, keep last 5).
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(dds::test::test_domain()), nullptr, nullptr);
  ASSERT_GT(participant, 0);
  dds_qos_t* qos = dds::make_qos(dds::QosSettings{.reliable = false, .keep_all = false, .depth = 100});
  const dds_entity_t topic = dds_create_topic(participant, &tf2_msgs_msg_dds__TFMessage__desc, "rt/ap/tf", qos, nullptr);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  dds_subscription_matched_status_t rm{};
  while ((sink.matched_subscriptions() == 0 || rm.current_count == 0) && std::chrono::steady_clock::now() < until) {
    dds_get_subscription_matched_status(reader, &rm);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(sink.matched_subscriptions(), 1u);
  constexpr int kSent = 60;
  for (int i = 0; i < kSent; ++i) {
    NavState n = nav_at(std::int64_t{i + 1} * 20'000'000, 3.0 * i, 0.0, 0.5 * i, 1.0);
    n.p_ned_m = {1.0 * i, -0.5 * i, -0.1 * i};
    sink.consume(px4::test::record_of(n));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int got = 0;
  const auto read_until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (got < kSent && std::chrono::steady_clock::now() < read_until) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const auto* m = static_cast<const tf2_msgs_msg_dds__TFMessage_*>(samples[0]);
    if (info[0].valid_data) {
      ASSERT_EQ(m->transforms._length, 1u);
      const ApPose ap = as_ardupilot_reads(m->transforms._buffer[0].transform);
      EXPECT_NEAR(ap.p_ned.x(), 1.0 * got, 1e-12) << got;  // in order, none lost
      EXPECT_NEAR(ap.p_ned.z(), -0.1 * got, 1e-12);
      const NavState want = nav_at(0, 3.0 * got, 0.0, 0.5 * got);
      EXPECT_NEAR(ap.q_nb.angularDistance(navmath::to_eigen(want.q_nb)), 0.0, 1e-9);
      EXPECT_STREQ(m->transforms._buffer[0].header.frame_id, "odom");
      ++got;
    }
    dds_return_loan(reader, samples, n);
  }
  EXPECT_EQ(got, kSent);
  EXPECT_EQ(sink.counts().written, static_cast<std::uint64_t>(kSent));
  dds_delete(participant);
  sink.stop();
}

}  // namespace
}  // namespace insd::ardupilot
