// The "dds" sink: publishes insd's records on Cyclone DDS as ROS 2 messages and insd::msg types.
//
// Threads: everything here runs on the sink's own thread (start, consume, flush, stop). A
// subscriber can slow a write only up to max_blocking_ms (reliable topics, keep-last history) and
// best-effort writes never wait; a sample that does not go out is dropped and counted. The
// estimator is never affected either way: a sink that falls behind fills its ring, and the
// runtime drops and counts there.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <dds/dds.h>

#include "insd/dds/insd_messages.hpp"
#include "insd/dds/publisher_counts.hpp"
#include "insd/dds/ros_messages.hpp"
#include "insd/dds/security.hpp"
#include "insd/dds/topics.hpp"
#include "insd/dds/utc_clock.hpp"
#include "insd/plugin.hpp"

namespace insd::dds {

struct SinkSettings {
  int domain = 0;
  std::string ns = "insd";
  std::array<bool, kTopicCount> enabled{};
  std::array<QosSettings, kTopicCount> qos{};
  std::string cyclone_config;  // absolute path, or "" for Cyclone's default
  std::optional<SecurityFiles> security;  // resolved and checked; nullopt = no DDS Security
  std::string frame_id = "base_link";
  std::string world_frame_id = "odom";
  double gnss_uere_m = 4.0;
};

class DdsSink final : public Sink {
 public:
  DdsSink() = default;
  ~DdsSink() override;
  DdsSink(const DdsSink&) = delete;
  DdsSink& operator=(const DdsSink&) = delete;

  Status configure(const PluginConfig& config) override;
  std::uint32_t wanted_kinds() const override;
  Status start() override;
  void consume(const OutputRecord& record) override;
  void stop() override;

  const SinkSettings& settings() const { return settings_; }
  const PublisherCounts& counts() const { return counts_; }
  // Readers the writer of a topic is matched with now (0 when it is off). With DDS Security only
  // authenticated readers whose permissions allow the topic are ever matched.
  std::uint32_t matched_subscriptions(TopicId id) const;
  // The DDS topic name of a topic under this sink's namespace.
  std::string topic_name(TopicId id) const;

 private:
  void publish(TopicId id, const void* sample);
  void on_imu(const ImuSample& s);
  void on_mag(const MagSample& s);
  void on_gnss(const GnssFix& fix);
  void on_nav(const NavState& nav);
  void on_diagnostics(const Diagnostics& d);
  bool enabled(TopicId id) const { return writers_[static_cast<std::size_t>(id)] > 0; }

  SinkSettings settings_;
  PublisherCounts counts_;
  UtcClock clock_;
  NavState latest_nav_{};
  bool have_nav_ = false;

  dds_entity_t domain_ = 0;  // only when this sink created the domain (from cyclone_config)
  dds_entity_t participant_ = 0;
  std::array<dds_entity_t, kTopicCount> writers_{};

  // Reused message buffers: the sink thread builds each sample here, then dds_write copies it.
  sensor_msgs_msg_dds__Imu_ imu_msg_{};
  sensor_msgs_msg_dds__MagneticField_ mag_msg_{};
  sensor_msgs_msg_dds__NavSatFix_ navsat_msg_{};
  nav_msgs_msg_dds__Odometry_ odom_msg_{};
  insd_msg_NavState nav_msg_{};
  insd_msg_Diagnostics diag_msg_{};
  DiagnosticsStorage diag_storage_;
  DiagnosticArrayBuilder diag_array_;
  std::uint64_t failures_logged_ = 0;
};

}  // namespace insd::dds
