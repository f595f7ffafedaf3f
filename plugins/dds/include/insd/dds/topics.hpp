// The catalogue of topics insd publishes: config key, type, and default QoS profile.
// Shared by the sink and insd-echo, so both spell topic and type names the same way.
//
// Names follow rmw_cyclonedds: a ROS 2 topic /<ns>/<name> is the DDS topic "rt/<ns>/<name>",
// its type "<pkg>::msg::dds_::<Name>_" (the type name comes from the IDL module path).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <dds/dds.h>

namespace insd::dds {

enum class TopicId : std::uint8_t { kImu = 0, kMag, kNavSat, kOdom, kDiagnostics, kNavState, kInsdDiagnostics };
inline constexpr std::size_t kTopicCount = 7;

// ROS 2's two stock profiles (rmw_qos_profile_default, rmw_qos_profile_sensor_data).
enum class QosProfile : std::uint8_t { kDefault, kSensorData };

struct TopicInfo {
  TopicId id;
  const char* key;  // config key and topic name below the namespace
  const dds_topic_descriptor_t* descriptor;
  QosProfile profile;
  const char* meaning;
};

const std::array<TopicInfo, kTopicCount>& topic_catalogue();
const TopicInfo& topic_info(TopicId id);
std::optional<TopicId> topic_by_key(std::string_view key);

// "rt/<ns>/<key>" ("rt/<key>" for an empty namespace); ns has no leading or trailing '/'.
std::string dds_topic_name(std::string_view ns, std::string_view key);

// A ROS 2 namespace reduced to insd's form ("/robot1/" -> "robot1"), or nullopt when it is not a
// valid ROS 2 name (letters, digits, '_' and '/', no empty or digit-led tokens).
std::optional<std::string> normalise_namespace(std::string_view ns);

struct QosSettings {
  bool reliable = true;
  // keep_all: a reliable writer keeps up to `depth` unacknowledged samples and then waits (up to
  // max_blocking_ns) for a reader to acknowledge, instead of overwriting: a stuck subscriber then
  // shows up as counted write failures rather than as samples silently lost at the reader.
  bool keep_all = false;
  std::int32_t depth = 10;
  std::int64_t max_blocking_ns = 10'000'000;  // only for reliable writers with a full history
};

QosSettings default_qos(QosProfile profile);

// A qos for topics, writers and readers: reliability, history, volatile, XCDR1.
// XCDR1 is forced because a ROS 2 reader only accepts it (XCDR2 would not match).
dds_qos_t* make_qos(const QosSettings& settings);

}  // namespace insd::dds
