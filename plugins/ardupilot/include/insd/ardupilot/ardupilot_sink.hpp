// The "ardupilot_dds" sink: insd's estimate as the odom -> base_link transform on ArduPilot's
// "rt/ap/tf" (tf2_msgs/TFMessage), which AP_DDS_External_Odom hands to AP_VisualOdom and EKF3
// (VISO_TYPE = 1, EK3_SRCn_* = ExternalNav). ArduPilot's DDS client and its micro-ROS agent sit
// on the same domain as ROS 2 (its namespace "ap" is fixed). Best effort, never waits; rate
// gated on the estimate's clock. Stamps are UTC (CLOCK_REALTIME): AP_DDS_External_Odom takes the
// stamp as is (its TODO: no jitter correction), as a ROS 2 tf publisher's would be.
#pragma once

#include <cstdint>
#include <string>

#include <dds/dds.h>

#include "insd/dds/domain_participant.hpp"
#include "insd/dds/rate_gate.hpp"
#include "insd/dds/utc_clock.hpp"
#include "insd/plugin.hpp"
#include "tf2_msgs.h"

namespace insd::ardupilot {

inline constexpr const char* kApTfTopic = "rt/ap/tf";

struct ArduPilotSettings {
  int domain = 0;
  double rate_hz = 30.0;
  std::string cyclone_config;
};

struct ArduPilotCounts {
  std::uint64_t written = 0;
  std::uint64_t write_failures = 0;
  std::uint64_t skipped_by_rate = 0;
  std::uint64_t not_expressible = 0;  // no valid attitude and position: no transform
};

class ArduPilotSink final : public Sink {
 public:
  ArduPilotSink() = default;
  ~ArduPilotSink() override { stop(); }
  ArduPilotSink(const ArduPilotSink&) = delete;
  ArduPilotSink& operator=(const ArduPilotSink&) = delete;

  Status configure(const PluginConfig& config) override;
  std::uint32_t wanted_kinds() const override { return kind_bit(RecordKind::kNav); }
  Status start() override;
  void consume(const OutputRecord& record) override;
  void stop() override;

  const ArduPilotCounts& counts() const { return counts_; }
  std::uint32_t matched_subscriptions() const { return dds::matched_readers(writer_); }

 private:
  ArduPilotSettings settings_;
  ArduPilotCounts counts_;
  dds::RateGate gate_;
  dds::UtcClock clock_;
  dds::DomainParticipant dds_;
  dds_entity_t writer_ = 0;
  geometry_msgs_msg_dds__TransformStamped_ transform_{};
  tf2_msgs_msg_dds__TFMessage_ msg_{};
};

}  // namespace insd::ardupilot
