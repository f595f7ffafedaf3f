#include "insd/px4/px4_sink.hpp"

#include <spdlog/spdlog.h>

#include "insd/dds/topics.hpp"
#include "insd/px4/px4_messages.hpp"

namespace insd::px4 {

std::uint64_t agent_time_us(const dds::UtcClock& clock, std::int64_t t_ns) {
  const std::int64_t realtime_ns = clock.at(t_ns).utc_ns;
  return realtime_ns > 0 ? static_cast<std::uint64_t>(realtime_ns / 1000) : 0;
}

Px4Sink::~Px4Sink() { stop(); }

Status Px4Sink::configure(const PluginConfig& config) {
  const toml::table& o = config.options;
  Px4Settings s;
  const std::int64_t domain = o["domain"].value_or<std::int64_t>(0);
  if (domain < 0 || domain > 232) return Status::error("px4_dds: domain must be 0..232");
  s.domain = static_cast<int>(domain);
  const auto ns = dds::normalise_namespace(o["namespace"].value_or<std::string>(""));
  if (!ns) return Status::error("px4_dds: namespace is not a valid ROS 2 name (letters, digits, '_', '/')");
  s.ns = *ns;
  if (const toml::array* topics = o["topics"].as_array()) {
    for (const auto& t : *topics) {
      const auto key = t.value<std::string>();
      const auto id = key ? px4_topic_by_key(*key) : std::nullopt;
      if (!id) {
        return Status::error("px4_dds: unknown topic '" + key.value_or("?") +
                             "' (known: vehicle_visual_odometry, aux_global_position)");
      }
      s.enabled[static_cast<std::size_t>(*id)] = true;
    }
  } else {
    s.enabled.fill(true);
  }
  s.rate_hz = o["rate_hz"].value_or(50.0);
  if (!(s.rate_hz >= 1.0 && s.rate_hz <= 1000.0)) return Status::error("px4_dds: rate_hz must be 1..1000");
  const std::int64_t agp_id = o["agp_id"].value_or<std::int64_t>(1);
  if (agp_id < 1 || agp_id > 255) return Status::error("px4_dds: agp_id must be 1..255");
  s.agp_id = static_cast<std::uint8_t>(agp_id);

  if (Status st = dds::resolve_cyclone_config(o["cyclone_config"].value_or<std::string>(""), config.config_path,
                                              "px4_dds", s.cyclone_config);
      !st) {
    return st;
  }
  settings_ = std::move(s);
  gate_.set_rate(settings_.rate_hz);
  return Status::ok();
}

std::string Px4Sink::topic_name(Px4TopicId id) const {
  const Px4TopicInfo& info = px4_topic_catalogue()[static_cast<std::size_t>(id)];
  return px4_topic_name(settings_.ns, info.key, info.message_version);
}

Status Px4Sink::start() {
  // On the sink thread (SCHED_OTHER): Cyclone's threads inherit its policy, never the estimator's.
  if (dds_.participant > 0) return Status::ok();
  clock_.refresh_realtime();
  if (Status st = dds::open_participant(settings_.domain, settings_.cyclone_config, nullptr, "px4_dds", dds_); !st) {
    return st;
  }
  dds_qos_t* qos = make_px4_qos();
  for (const Px4TopicInfo& info : px4_topic_catalogue()) {
    const auto i = static_cast<std::size_t>(info.id);
    if (!settings_.enabled[i]) continue;
    const std::string name = topic_name(info.id);
    const dds_entity_t writer = dds::create_keyless_writer(dds_.participant, info.descriptor, name.c_str(), qos);
    if (writer < 0) {
      dds_delete_qos(qos);
      stop();
      return Status::error("px4_dds: cannot create writer for " + name + ": " + dds_strretcode(writer));
    }
    writers_[i] = writer;
  }
  dds_delete_qos(qos);
  spdlog::info("px4_dds: publishing on domain {} under rt/{}fmu/in at {} Hz", settings_.domain,
               settings_.ns.empty() ? "" : settings_.ns + "/", settings_.rate_hz);
  return Status::ok();
}

void Px4Sink::stop() {
  dds::close_participant(dds_);
  writers_.fill(0);
}

std::uint32_t Px4Sink::matched_subscriptions(Px4TopicId id) const {
  return dds::matched_readers(writers_[static_cast<std::size_t>(id)]);
}

void Px4Sink::publish(Px4TopicId id, const void* sample) {
  if (dds_write(writers_[static_cast<std::size_t>(id)], sample) == DDS_RETCODE_OK) {
    ++counts_.written;
  } else {
    ++counts_.write_failures;  // best effort: nothing waits, a refused sample is only counted
  }
}

void Px4Sink::consume(const OutputRecord& record) {
  if (dds_.participant <= 0 || record.kind != RecordKind::kNav) return;
  on_nav(record.nav);
}

void Px4Sink::on_nav(const NavState& nav) {
  if (!gate_.admit(nav.t_ns)) {
    ++counts_.skipped_by_rate;
    return;
  }
  // The realtime offset moves only when NTP steps or slews the clock: re-read once per sample.
  clock_.refresh_realtime();
  const std::uint64_t now_us = agent_time_us(clock_, dds::monotonic_now_ns());
  const std::uint64_t sample_us = agent_time_us(clock_, nav.t_ns);
  if (writers_[static_cast<std::size_t>(Px4TopicId::kVisualOdometry)] > 0) {
    fill_vehicle_odometry(nav, now_us, sample_us, odom_msg_);
    publish(Px4TopicId::kVisualOdometry, &odom_msg_);
  }
  if (writers_[static_cast<std::size_t>(Px4TopicId::kAuxGlobalPosition)] > 0) {
    if (fill_aux_global_position(nav, now_us, sample_us, settings_.agp_id, agp_msg_)) {
      publish(Px4TopicId::kAuxGlobalPosition, &agp_msg_);
    } else {
      ++counts_.no_position;
    }
  }
}

}  // namespace insd::px4
