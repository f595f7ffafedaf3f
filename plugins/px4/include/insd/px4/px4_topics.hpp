// PX4's topics insd publishes: names as PX4's uxrce_dds_client builds them, and their QoS.
//
// utilities.hpp generate_topic_name(): "rt/fmu/in/<name>", or "rt/<ns>/fmu/in/<name>" with the
// client's namespace (UXRCE_DDS_NS_IDX / -n); dds_topics.h.em: a message whose MESSAGE_VERSION is
// above 0 gets "_v<version>" after the name (VehicleOdometry and AuxGlobalPosition are 0 today).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <dds/dds.h>

namespace insd::px4 {

enum class Px4TopicId : std::uint8_t { kVisualOdometry = 0, kAuxGlobalPosition };
inline constexpr std::size_t kPx4TopicCount = 2;

struct Px4TopicInfo {
  Px4TopicId id;
  const char* key;  // config key and PX4's topic name below fmu/in/
  const dds_topic_descriptor_t* descriptor;
  std::uint32_t message_version;  // MESSAGE_VERSION of the .msg insd's IDL follows
};

const std::array<Px4TopicInfo, kPx4TopicCount>& px4_topic_catalogue();
std::optional<Px4TopicId> px4_topic_by_key(std::string_view key);

// "rt/[<ns>/]fmu/in/<key>[_v<version>]"; ns without leading or trailing '/'.
std::string px4_topic_name(std::string_view ns, std::string_view key, std::uint32_t message_version);

// PX4's data readers (utilities.hpp create_data_reader): best effort, volatile, keep last. A
// best-effort writer never waits for the agent; XCDR1 because PX4's client reads plain CDR.
dds_qos_t* make_px4_qos();

}  // namespace insd::px4
