#include "insd/dds/topics.hpp"

#include <cctype>

#include "insd_msgs.h"
#include "ros2_msgs.h"

namespace insd::dds {

const std::array<TopicInfo, kTopicCount>& topic_catalogue() {
  static const std::array<TopicInfo, kTopicCount> catalogue{{
      {TopicId::kImu, "imu", &sensor_msgs_msg_dds__Imu__desc, QosProfile::kSensorData,
       "sensor_msgs/Imu: raw rates and specific force (FLU), orientation from the latest estimate"},
      {TopicId::kMag, "mag", &sensor_msgs_msg_dds__MagneticField__desc, QosProfile::kSensorData,
       "sensor_msgs/MagneticField: raw magnetometer (FLU, tesla)"},
      {TopicId::kNavSat, "navsat", &sensor_msgs_msg_dds__NavSatFix__desc, QosProfile::kSensorData,
       "sensor_msgs/NavSatFix: raw GNSS fixes"},
      {TopicId::kOdom, "odom", &nav_msgs_msg_dds__Odometry__desc, QosProfile::kDefault,
       "nav_msgs/Odometry: the estimate (pose in the ENU world, twist in the FLU body)"},
      {TopicId::kDiagnostics, "diagnostics", &diagnostic_msgs_msg_dds__DiagnosticArray__desc,
       QosProfile::kDefault, "diagnostic_msgs/DiagnosticArray: service health, once a second"},
      {TopicId::kNavState, "nav_state", &insd_msg_NavState_desc, QosProfile::kDefault,
       "insd::msg::NavState: the full estimate in insd's frames"},
      {TopicId::kInsdDiagnostics, "insd_diagnostics", &insd_msg_Diagnostics_desc, QosProfile::kDefault,
       "insd::msg::Diagnostics: deadline statistics, stream counters, failover state"},
  }};
  return catalogue;
}

const TopicInfo& topic_info(TopicId id) { return topic_catalogue()[static_cast<std::size_t>(id)]; }

std::optional<TopicId> topic_by_key(std::string_view key) {
  for (const TopicInfo& t : topic_catalogue()) {
    if (key == t.key) return t.id;
  }
  return std::nullopt;
}

std::string dds_topic_name(std::string_view ns, std::string_view key) {
  std::string name = "rt/";
  if (!ns.empty()) {
    name += ns;
    name += '/';
  }
  name += key;
  return name;
}

std::optional<std::string> normalise_namespace(std::string_view ns) {
  while (!ns.empty() && ns.front() == '/') ns.remove_prefix(1);
  while (!ns.empty() && ns.back() == '/') ns.remove_suffix(1);
  bool token_start = true;
  for (const char c : ns) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/') {
      if (token_start) return std::nullopt;  // "a//b"
      token_start = true;
      continue;
    }
    if (!(std::isalnum(u) != 0 || c == '_')) return std::nullopt;
    if (token_start && std::isdigit(u) != 0) return std::nullopt;
    token_start = false;
  }
  return std::string(ns);
}

QosSettings default_qos(QosProfile profile) {
  QosSettings q;
  if (profile == QosProfile::kSensorData) {
    q.reliable = false;  // rmw_qos_profile_sensor_data: best effort, keep last 5
    q.depth = 5;
  } else {
    q.reliable = true;  // rmw_qos_profile_default: reliable, keep last 10
    q.depth = 10;
  }
  return q;
}

dds_qos_t* make_qos(const QosSettings& settings) {
  dds_qos_t* qos = dds_create_qos();
  if (settings.reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, settings.max_blocking_ns);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  if (settings.keep_all) {
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_resource_limits(qos, settings.depth, DDS_LENGTH_UNLIMITED, settings.depth);
  } else {
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, settings.depth);
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

}  // namespace insd::dds
