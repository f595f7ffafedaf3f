#include "insd/px4/px4_topics.hpp"

#include "insd/dds/topics.hpp"
#include "px4_msgs.h"

namespace insd::px4 {

const std::array<Px4TopicInfo, kPx4TopicCount>& px4_topic_catalogue() {
  static const std::array<Px4TopicInfo, kPx4TopicCount> catalogue{{
      {Px4TopicId::kVisualOdometry, "vehicle_visual_odometry", &px4_msgs_msg_dds__VehicleOdometry__desc, 0},
      {Px4TopicId::kAuxGlobalPosition, "aux_global_position", &px4_msgs_msg_dds__AuxGlobalPosition__desc, 0},
  }};
  return catalogue;
}

std::optional<Px4TopicId> px4_topic_by_key(std::string_view key) {
  for (const Px4TopicInfo& t : px4_topic_catalogue()) {
    if (key == t.key) return t.id;
  }
  return std::nullopt;
}

std::string px4_topic_name(std::string_view ns, std::string_view key, std::uint32_t message_version) {
  std::string name = dds::dds_topic_name(ns, "fmu/in/" + std::string(key));
  if (message_version > 0) name += "_v" + std::to_string(message_version);
  return name;
}

dds_qos_t* make_px4_qos() {
  dds::QosSettings q;
  q.reliable = false;
  q.keep_all = false;
  q.depth = 1;
  return dds::make_qos(q);  // volatile, XCDR1
}

}  // namespace insd::px4
