// What a sample looks like on the wire: the bytes Cyclone actually sends for the generated types
// (taken back as CDR from a local reader) against the XCDR1 layout of the ROS 2 message, built by
// hand here from the CDR rules (little endian, each primitive aligned to its size, offsets counted
// from the end of the 4-byte encapsulation header).
#include <unistd.h>

#include <cstring>
#include <vector>

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include "dds_test_support.hpp"
#include "insd/dds/topics.hpp"
#include "ros2_msgs.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

// The expected layout, written with the CDR rules and nothing from Cyclone.
class CdrLe {
 public:
  Bytes bytes{0x00, 0x01, 0x00, 0x00};  // encapsulation CDR_LE, options 0
  void align(std::size_t n) {
    while ((bytes.size() - 4) % n != 0) bytes.push_back(0);
  }
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // the test host is little endian, like the wire here
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
  }
  void put_string(const char* s) {
    const auto n = static_cast<std::uint32_t>(std::strlen(s) + 1);
    put(n);
    bytes.insert(bytes.end(), s, s + n);
  }
};

class WireFormat : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto domain = static_cast<dds_domainid_t>(insd::dds::test::test_domain());
    const std::string uri = "file://" + insd::dds::test::loopback_config();
    domain_ = dds_create_domain(domain, uri.c_str());  // loopback only: nothing leaves the machine
    ASSERT_GT(domain_, 0) << dds_strretcode(domain_);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    ASSERT_GT(participant_, 0);
  }
  void TearDown() override { dds_delete(domain_); }

  // Writes one sample and returns the serialised bytes a reader receives, header included.
  Bytes on_the_wire(const dds_topic_descriptor_t* desc, const void* sample) {
    insd::dds::QosSettings q;
    dds_qos_t* qos = insd::dds::make_qos(q);
    const std::string name = "rt/" + insd::dds::test::unique_namespace("wire") + "/" + desc->m_typename;
    std::string topic_name;
    for (const char c : name) topic_name += c == ':' ? '_' : c;
    const dds_entity_t topic = dds_create_topic(participant_, desc, topic_name.c_str(), qos, nullptr);
    const dds_entity_t reader = dds_create_reader(participant_, topic, qos, nullptr);
    const dds_entity_t writer = dds_create_writer(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(writer, 0);
    EXPECT_EQ(dds_write(writer, sample), DDS_RETCODE_OK);
    struct ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    for (int i = 0; i < 200 && dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) != 1; ++i) dds_sleepfor(DDS_MSECS(10));
    Bytes out;
    if (sd == nullptr) {
      ADD_FAILURE() << "no sample came back";
      return out;
    }
    out.resize(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
    ddsi_serdata_unref(sd);
    return out;
  }

  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
};

TEST_F(WireFormat, MagneticFieldIsXcdr1LittleEndianWithCdrAlignment) {
  char frame[] = "imu_link";  // 9 bytes with NUL: the doubles after it need padding to 8
  sensor_msgs_msg_dds__MagneticField_ m{};
  m.header.stamp.sec = 1700000000;
  m.header.stamp.nanosec = 123456789;
  m.header.frame_id = frame;
  m.magnetic_field = {2.0e-5, -1.0e-6, 4.5e-5};
  for (int i = 0; i < 9; ++i) m.magnetic_field_covariance[i] = 0.25 * i;

  CdrLe e;
  e.put(std::int32_t{1700000000});
  e.put(std::uint32_t{123456789});
  e.put_string("imu_link");
  e.put(2.0e-5);
  e.put(-1.0e-6);
  e.put(4.5e-5);
  for (int i = 0; i < 9; ++i) e.put(0.25 * i);
  ASSERT_EQ(e.bytes.size(), 4u + 120u);  // x at offset 24 after 3 bytes of padding

  EXPECT_EQ(on_the_wire(&sensor_msgs_msg_dds__MagneticField__desc, &m), e.bytes);
}

TEST_F(WireFormat, NavSatFixPacksSmallIntegersAndPadsBeforeDoubles) {
  char frame[] = "gnss";
  sensor_msgs_msg_dds__NavSatFix_ m{};
  m.header.stamp.sec = -2;
  m.header.stamp.nanosec = 7;
  m.header.frame_id = frame;
  m.status.status = -1;
  m.status.service = 9;
  m.latitude = 48.1;
  m.longitude = 11.5;
  m.altitude = 560.25;
  for (int i = 0; i < 9; ++i) m.position_covariance[i] = i == 0 ? 4.0 : 0.0;
  m.position_covariance_type = 1;

  CdrLe e;
  e.put(std::int32_t{-2});
  e.put(std::uint32_t{7});
  e.put_string("gnss");
  e.put(std::int8_t{-1});
  e.put(std::uint16_t{9});
  e.put(48.1);
  e.put(11.5);
  e.put(560.25);
  for (int i = 0; i < 9; ++i) e.put(i == 0 ? 4.0 : 0.0);
  e.put(std::uint8_t{1});

  Bytes wire = on_the_wire(&sensor_msgs_msg_dds__NavSatFix__desc, &m);
  ASSERT_GE(wire.size(), e.bytes.size());
  // XCDR1 may pad the payload to a multiple of 4 and say so in the options' low bits.
  EXPECT_EQ(wire.size() % 4, 0u);
  EXPECT_EQ(static_cast<std::size_t>(wire[3] & 3u), wire.size() - e.bytes.size());
  wire[3] = 0;
  wire.resize(e.bytes.size());
  EXPECT_EQ(wire, e.bytes);
}

TEST_F(WireFormat, ImuFieldOffsetsMatchRos2Layout) {
  char frame[] = "b";  // 2 bytes: orientation starts at offset 16
  sensor_msgs_msg_dds__Imu_ m{};
  m.header.frame_id = frame;
  m.orientation = {0.1, 0.2, 0.3, 0.9};
  m.orientation_covariance[0] = -1.0;
  m.angular_velocity = {1.0, 2.0, 3.0};
  m.linear_acceleration = {0.0, 0.0, 9.81};
  const Bytes wire = on_the_wire(&sensor_msgs_msg_dds__Imu__desc, &m);
  auto f64_at = [&wire](std::size_t offset) {
    double v = 0;
    std::memcpy(&v, wire.data() + 4 + offset, sizeof v);
    return v;
  };
  // header 0..10 -> pad -> orientation x,y,z,w 16..48 -> cov[9] 48..120 -> angular 120..144
  // -> cov 144..216 -> linear 216..240 -> cov 240..312
  ASSERT_EQ(wire.size(), 4u + 312u);
  EXPECT_EQ(wire[0], 0x00);
  EXPECT_EQ(wire[1], 0x01);
  EXPECT_EQ(f64_at(16), 0.1);
  EXPECT_EQ(f64_at(40), 0.9);
  EXPECT_EQ(f64_at(48), -1.0);
  EXPECT_EQ(f64_at(120), 1.0);
  EXPECT_EQ(f64_at(232), 9.81);
}

TEST(TopicNames, FollowRmwCycloneddsMangling) {
  EXPECT_EQ(insd::dds::dds_topic_name("robot1", "imu"), "rt/robot1/imu");
  EXPECT_EQ(insd::dds::dds_topic_name("", "odom"), "rt/odom");
  EXPECT_EQ(insd::dds::normalise_namespace("/robot1/arm/"), "robot1/arm");
  EXPECT_FALSE(insd::dds::normalise_namespace("a//b").has_value());
  EXPECT_FALSE(insd::dds::normalise_namespace("1robot").has_value());
  EXPECT_FALSE(insd::dds::normalise_namespace("ro-bot").has_value());
  EXPECT_STREQ(sensor_msgs_msg_dds__Imu__desc.m_typename, "sensor_msgs::msg::dds_::Imu_");
  EXPECT_EQ(sensor_msgs_msg_dds__Imu__desc.m_nkeys, 0u);  // keyless, like every ROS 2 topic
}

}  // namespace
