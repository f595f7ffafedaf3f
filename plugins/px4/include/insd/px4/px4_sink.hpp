// The "px4_dds" sink: insd's estimate as PX4's external-vision odometry and auxiliary global
// position, on Cyclone DDS, for PX4's uXRCE-DDS agent to carry to the flight controller's EKF2.
//
// A sink of its own rather than a topic set of the "dds" sink: it publishes PX4's types in PX4's
// frames at its own rate and QoS on its own participant (domain and discovery as the agent's
// UXRCE_DDS_PTCFG profile needs, usually not what the ROS 2 topics use), and it can run beside
// the dds sink or alone: choosing it is one [[sink]] table in the TOML. It reuses the dds sink's
// library for the QoS, the realtime clock offset, namespace checks and domain set-up.
//
// Threads: everything runs on the sink's own thread; writes are best effort and never wait.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <dds/dds.h>

#include "insd/dds/domain_participant.hpp"
#include "insd/dds/utc_clock.hpp"
#include "insd/plugin.hpp"
#include "insd/dds/rate_gate.hpp"
#include "insd/px4/px4_topics.hpp"
#include "px4_msgs.h"

namespace insd::px4 {

struct Px4Settings {
  int domain = 0;
  std::string ns;  // PX4 client namespace ("" = none)
  std::array<bool, kPx4TopicCount> enabled{};
  double rate_hz = 50.0;
  std::uint8_t agp_id = 1;
  std::string cyclone_config;  // absolute path, or "" for Cyclone's default / CYCLONEDDS_URI
};

struct Px4Counts {
  std::uint64_t written = 0;
  std::uint64_t write_failures = 0;
  std::uint64_t skipped_by_rate = 0;  // estimates between two publication slots
  std::uint64_t no_position = 0;      // aux_global_position not sent: no valid position
};

class Px4Sink final : public Sink {
 public:
  Px4Sink() = default;
  ~Px4Sink() override;
  Px4Sink(const Px4Sink&) = delete;
  Px4Sink& operator=(const Px4Sink&) = delete;

  Status configure(const PluginConfig& config) override;
  std::uint32_t wanted_kinds() const override { return kind_bit(RecordKind::kNav); }
  Status start() override;
  void consume(const OutputRecord& record) override;
  void stop() override;

  const Px4Settings& settings() const { return settings_; }
  const Px4Counts& counts() const { return counts_; }
  std::string topic_name(Px4TopicId id) const;
  std::uint32_t matched_subscriptions(Px4TopicId id) const;

 private:
  void publish(Px4TopicId id, const void* sample);
  void on_nav(const NavState& nav);

  Px4Settings settings_;
  Px4Counts counts_;
  dds::RateGate gate_;
  dds::UtcClock clock_;  // CLOCK_REALTIME offset only: PX4's timesync is against the agent's clock
  dds::DomainParticipant dds_;
  std::array<dds_entity_t, kPx4TopicCount> writers_{};
  px4_msgs_msg_dds__VehicleOdometry_ odom_msg_{};
  px4_msgs_msg_dds__AuxGlobalPosition_ agp_msg_{};
};

// Microseconds of CLOCK_REALTIME at monotonic time t_ns, through `clock` (its realtime offset).
std::uint64_t agent_time_us(const dds::UtcClock& clock, std::int64_t t_ns);

}  // namespace insd::px4
