// The sinks' writers hold their keyless topic's one instance (create_keyless_writer): a write with
// no reader then finds the instance already in Cyclone's instance map instead of creating it and
// handing it to Cyclone's garbage collector afterwards, an allocation per sample queued to a thread
// that, starved, let the ASan soak's memory grow by megabytes.
#include <string>

#include <gtest/gtest.h>

#include "dds_test_support.hpp"
#include "insd/dds/domain_participant.hpp"
#include "insd/dds/topics.hpp"
#include "ros2_msgs.h"

namespace {

class KeylessWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto domain = static_cast<dds_domainid_t>(insd::dds::test::test_domain());
    const std::string uri = "file://" + insd::dds::test::loopback_config();
    domain_ = dds_create_domain(domain, uri.c_str());
    ASSERT_GT(domain_, 0) << dds_strretcode(domain_);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    ASSERT_GT(participant_, 0);
    qos_ = insd::dds::make_qos(insd::dds::QosSettings{});
  }
  void TearDown() override {
    dds_delete_qos(qos_);
    dds_delete(domain_);
  }
  std::string topic_name(const char* tag) const {
    return "rt/" + insd::dds::test::unique_namespace(tag) + "/vector";
  }
  // Writes `n` samples with no reader anywhere and returns the instance Cyclone knows afterwards
  // (DDS_HANDLE_NIL when it has none).
  static dds_instance_handle_t instance_after_writes(dds_entity_t writer, int n) {
    geometry_msgs_msg_dds__Vector3_ v{};
    for (int i = 0; i < n; ++i) {
      v.x = i;
      EXPECT_EQ(dds_write(writer, &v), DDS_RETCODE_OK);
    }
    return dds_lookup_instance(writer, &v);
  }
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_qos_t* qos_ = nullptr;
};

TEST_F(KeylessWriter, WithoutAReaderCycloneDropsTheInstanceAfterEachWrite) {
  // The control: a plain writer's instance lives only while a write holds it.
  const dds_entity_t topic =
      dds_create_topic(participant_, &geometry_msgs_msg_dds__Vector3__desc, topic_name("plain").c_str(), qos_, nullptr);
  ASSERT_GT(topic, 0);
  const dds_entity_t writer = dds_create_writer(participant_, topic, qos_, nullptr);
  ASSERT_GT(writer, 0);
  EXPECT_EQ(instance_after_writes(writer, 100), DDS_HANDLE_NIL);
}

TEST_F(KeylessWriter, TheSinksWriterKeepsOneInstanceThroughEveryWrite) {
  const dds_entity_t writer = insd::dds::create_keyless_writer(participant_, &geometry_msgs_msg_dds__Vector3__desc,
                                                               topic_name("held").c_str(), qos_);
  ASSERT_GT(writer, 0) << dds_strretcode(writer);
  const dds_instance_handle_t before = instance_after_writes(writer, 0);
  ASSERT_NE(before, DDS_HANDLE_NIL);
  EXPECT_EQ(instance_after_writes(writer, 100), before);
  EXPECT_EQ(instance_after_writes(writer, 1000), before);
}

TEST_F(KeylessWriter, ABadTopicNameIsCyclonesErrorNotAWriter) {
  EXPECT_LT(insd::dds::create_keyless_writer(participant_, &geometry_msgs_msg_dds__Vector3__desc, "", qos_), 0);
}

}  // namespace
