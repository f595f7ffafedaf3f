#include "insd/dds/dds_sink.hpp"
#include "insd/dds/domain_participant.hpp"

#include <filesystem>
#include <system_error>

#include <spdlog/spdlog.h>

namespace insd::dds {
namespace {

std::string format_error(std::string_view what, dds_return_t rc) {
  return std::string(what) + ": " + dds_strretcode(rc);
}

Status read_qos(const toml::table& qos_table, SinkSettings& s) {
  for (const auto& [key, node] : qos_table) {
    const auto id = topic_by_key(key.str());
    if (!id) return Status::error("dds: qos." + std::string(key.str()) + ": no such topic");
    const toml::table* t = node.as_table();
    if (t == nullptr) return Status::error("dds: qos." + std::string(key.str()) + " must be a table");
    QosSettings& q = s.qos[static_cast<std::size_t>(*id)];
    if (const auto rel = (*t)["reliability"].value<std::string>()) {
      if (*rel == "reliable") {
        q.reliable = true;
      } else if (*rel == "best_effort") {
        q.reliable = false;
      } else {
        return Status::error("dds: qos." + std::string(key.str()) + ".reliability must be reliable or best_effort, not " + *rel);
      }
    }
    if (const auto history = (*t)["history"].value<std::string>()) {
      if (*history != "keep_last" && *history != "keep_all") {
        return Status::error("dds: qos." + std::string(key.str()) + ".history must be keep_last or keep_all, not " + *history);
      }
      q.keep_all = *history == "keep_all";
    }
    if (const auto depth = (*t)["depth"].value<std::int64_t>()) {
      if (*depth < 1 || *depth > 10000) return Status::error("dds: qos." + std::string(key.str()) + ".depth must be 1..10000");
      q.depth = static_cast<std::int32_t>(*depth);
    }
  }
  return Status::ok();
}

// [sink.security]: the files of this node's identity, resolved and checked now, so a missing or
// unreadable one is a configuration error naming it rather than a failure at start.
Status read_security(const toml::table& t, const std::filesystem::path& config_dir, SinkSettings& s) {
  if (!t["enabled"].value_or(true)) return Status::ok();
  std::filesystem::path dir(t["dir"].value_or<std::string>(""));
  if (dir.is_relative()) dir = config_dir / dir;
  SecurityFiles f = security_files_in(dir.string(), t["identity"].value_or<std::string>("insd"));
  const std::pair<std::string*, const char*> keys[] = {
      {&f.identity_ca, "identity_ca"},    {&f.identity_certificate, "certificate"}, {&f.private_key, "private_key"},
      {&f.permissions_ca, "permissions_ca"}, {&f.governance, "governance"},        {&f.permissions, "permissions"},
      {&f.plugin_dir, "plugin_dir"},
  };
  for (const auto& [path, key] : keys) {
    if (const auto v = t[key].value<std::string>()) *path = *v;
  }
  if (Status st = resolve_security_files(f, dir.string()); !st) return st;
  s.security = std::move(f);
  return Status::ok();
}

}  // namespace

DdsSink::~DdsSink() { stop(); }

Status DdsSink::configure(const PluginConfig& config) {
  const toml::table& o = config.options;
  SinkSettings s;
  const std::int64_t domain = o["domain"].value_or<std::int64_t>(0);
  if (domain < 0 || domain > 232) return Status::error("dds: domain must be 0..232");
  s.domain = static_cast<int>(domain);

  const auto ns = normalise_namespace(o["namespace"].value_or<std::string>("insd"));
  if (!ns) return Status::error("dds: namespace is not a valid ROS 2 name (letters, digits, '_', '/')");
  s.ns = *ns;

  if (const toml::array* topics = o["topics"].as_array()) {
    for (const auto& t : *topics) {
      const auto key = t.value<std::string>();
      const auto id = key ? topic_by_key(*key) : std::nullopt;
      if (!id) {
        std::string known;
        for (const TopicInfo& info : topic_catalogue()) known += std::string(known.empty() ? "" : ", ") + info.key;
        return Status::error("dds: unknown topic '" + key.value_or("?") + "' (known: " + known + ")");
      }
      s.enabled[static_cast<std::size_t>(*id)] = true;
    }
  } else {
    s.enabled.fill(true);
  }

  const double max_blocking_ms = o["max_blocking_ms"].value_or(5.0);
  for (const TopicInfo& info : topic_catalogue()) {
    QosSettings q = default_qos(info.profile);
    q.max_blocking_ns = static_cast<std::int64_t>(max_blocking_ms * 1e6);
    s.qos[static_cast<std::size_t>(info.id)] = q;
  }
  if (const toml::table* qos = o["qos"].as_table()) {
    if (Status st = read_qos(*qos, s); !st) return st;
  }

  // Relative paths in this table are relative to the config file.
  std::error_code ec;
  const std::filesystem::path config_dir =
      config.config_path.empty() ? std::filesystem::current_path(ec)
                                 : std::filesystem::absolute(std::filesystem::path(config.config_path), ec).parent_path();
  const std::string cyclone = o["cyclone_config"].value_or<std::string>("");
  if (!cyclone.empty()) {
    std::filesystem::path p(cyclone);
    if (p.is_relative()) p = config_dir / p;
    if (!std::filesystem::is_regular_file(p, ec)) {
      return Status::error("dds: cyclone_config " + p.string() + " is not a readable file");
    }
    s.cyclone_config = std::filesystem::absolute(p, ec).string();
  }
  if (const toml::table* security = o["security"].as_table()) {
    if (Status st = read_security(*security, config_dir, s); !st) return st;
  }
  s.frame_id = o["frame_id"].value_or<std::string>("base_link");
  s.world_frame_id = o["world_frame_id"].value_or<std::string>("odom");
  if (s.frame_id.empty() || s.world_frame_id.empty()) return Status::error("dds: frame ids must not be empty");
  s.gnss_uere_m = o["gnss_uere_m"].value_or(4.0);
  if (!(s.gnss_uere_m > 0.0)) return Status::error("dds: gnss_uere_m must be positive");
  settings_ = std::move(s);
  return Status::ok();
}

std::uint32_t DdsSink::wanted_kinds() const {
  auto on = [this](TopicId id) { return settings_.enabled[static_cast<std::size_t>(id)]; };
  std::uint32_t kinds = 0;
  if (on(TopicId::kImu)) kinds |= kind_bit(RecordKind::kImu) | kind_bit(RecordKind::kNav);  // orientation
  if (on(TopicId::kMag)) kinds |= kind_bit(RecordKind::kMag);
  if (on(TopicId::kNavSat)) kinds |= kind_bit(RecordKind::kGnss);
  if (on(TopicId::kOdom) || on(TopicId::kNavState)) kinds |= kind_bit(RecordKind::kNav);
  if (on(TopicId::kDiagnostics) || on(TopicId::kInsdDiagnostics)) kinds |= kind_bit(RecordKind::kDiagnostics);
  return kinds;
}

std::string DdsSink::topic_name(TopicId id) const { return dds_topic_name(settings_.ns, topic_info(id).key); }

Status DdsSink::start() {
  // Cyclone's own threads (receive, delivery, lease renewal, ...) are created here and inherit the
  // scheduling policy of the calling thread (Cyclone's default Threads/Scheduling is "default",
  // i.e. inherit). start() runs on the sink thread, which is SCHED_OTHER, so no Cyclone thread
  // competes with the SCHED_FIFO estimator. Never create the participant on the estimator thread.
  if (participant_ > 0) return Status::ok();
  clock_.refresh_realtime();
  dds_qos_t* participant_qos = dds_create_qos();
  if (settings_.security) add_security_properties(participant_qos, *settings_.security);
  // With security the usual cause of a failure is a file that does not verify (wrong CA, expired,
  // a permissions subject that is not the certificate's); Cyclone's log line above says which.
  DomainParticipant opened;
  const Status st = open_participant(settings_.domain, settings_.cyclone_config, participant_qos, "dds", opened,
                                     settings_.security ? " (secure: see the security error above)" : "");
  dds_delete_qos(participant_qos);
  if (!st) return st;
  domain_ = opened.domain;
  participant_ = opened.participant;
  for (const TopicInfo& info : topic_catalogue()) {
    const auto i = static_cast<std::size_t>(info.id);
    if (!settings_.enabled[i]) continue;
    dds_qos_t* qos = make_qos(settings_.qos[i]);
    const std::string name = topic_name(info.id);
    const dds_entity_t topic = dds_create_topic(participant_, info.descriptor, name.c_str(), qos, nullptr);
    const dds_entity_t writer = topic > 0 ? dds_create_writer(participant_, topic, qos, nullptr) : topic;
    dds_delete_qos(qos);
    if (writer < 0) {
      stop();
      return Status::error(format_error("dds: cannot create writer for " + name, writer));
    }
    writers_[i] = writer;
  }
  if (settings_.security) {
    spdlog::info("dds: publishing on domain {} under rt/{} with DDS Security (identity {}, permissions {})",
                 settings_.domain, settings_.ns, settings_.security->identity_certificate,
                 settings_.security->permissions);
  } else {
    spdlog::info("dds: publishing on domain {} under rt/{}", settings_.domain, settings_.ns);
  }
  return Status::ok();
}

void DdsSink::stop() {
  // Deleting the domain (when it is ours) or the participant deletes every writer below it.
  DomainParticipant opened{domain_, participant_};
  close_participant(opened);
  domain_ = 0;
  participant_ = 0;
  writers_.fill(0);
}

std::uint32_t DdsSink::matched_subscriptions(TopicId id) const {
  return matched_readers(writers_[static_cast<std::size_t>(id)]);
}

void DdsSink::publish(TopicId id, const void* sample) {
  const auto i = static_cast<std::size_t>(id);
  const std::int64_t t0 = monotonic_now_ns();
  const dds_return_t rc = dds_write(writers_[i], sample);
  const std::int64_t took = monotonic_now_ns() - t0;
  if (took > counts_.longest_write_ns) counts_.longest_write_ns = took;
  if (rc == DDS_RETCODE_OK) {
    ++counts_.written;
    ++counts_.written_by_topic[i];
    return;
  }
  ++counts_.write_failures;
  ++counts_.failures_by_topic[i];
  // The sink thread may log, but a stuck subscriber must not turn into a log flood.
  if (failures_logged_ < 5 || counts_.write_failures % 10000 == 0) {
    ++failures_logged_;
    spdlog::warn("dds: write on {} failed ({}); {} samples dropped so far", topic_name(id), dds_strretcode(rc),
                 counts_.write_failures);
  }
}

void DdsSink::consume(const OutputRecord& record) {
  if (participant_ <= 0) return;
  clock_.refresh_realtime();
  switch (record.kind) {
    case RecordKind::kImu: on_imu(record.imu); break;
    case RecordKind::kMag: on_mag(record.mag); break;
    case RecordKind::kGnss: on_gnss(record.gnss); break;
    case RecordKind::kNav: on_nav(record.nav); break;
    case RecordKind::kDiagnostics: on_diagnostics(record.diag); break;
    default: break;
  }
}

void DdsSink::on_imu(const ImuSample& s) {
  if (!enabled(TopicId::kImu)) return;
  // The estimate trails the raw samples by a cycle or two; an older one (estimator stalled or
  // failed) would attach a stale orientation, so the message then says "no orientation".
  constexpr std::int64_t kOrientationMaxAge_ns = 500'000'000;
  const bool fresh = have_nav_ && s.t_ns - latest_nav_.t_ns < kOrientationMaxAge_ns;
  if (!fill_imu(s, fresh ? &latest_nav_ : nullptr, clock_.at(s.t_ns), settings_.frame_id, imu_msg_)) {
    ++counts_.unconverted;
    return;
  }
  publish(TopicId::kImu, &imu_msg_);
}

void DdsSink::on_mag(const MagSample& s) {
  if (!enabled(TopicId::kMag)) return;
  if (!fill_mag(s, clock_.at(s.t_ns), settings_.frame_id, mag_msg_)) {
    ++counts_.unconverted;
    return;
  }
  publish(TopicId::kMag, &mag_msg_);
}

void DdsSink::on_gnss(const GnssFix& fix) {
  if (!enabled(TopicId::kNavSat)) return;
  // The fix's own UTC, when the receiver gave a full date, is the best stamp it can have.
  const bool own_utc = fix.utc_ns != 0 && (fix.flags & kGnssHasUtcDate) != 0;
  const Utc stamp = own_utc ? Utc{fix.utc_ns, UtcSource::kGnss} : clock_.at(fix.t_ns);
  if (!fill_navsat(fix, stamp, settings_.frame_id, settings_.gnss_uere_m, navsat_msg_)) {
    ++counts_.unconverted;
    return;
  }
  publish(TopicId::kNavSat, &navsat_msg_);
}

void DdsSink::on_nav(const NavState& nav) {
  latest_nav_ = nav;
  have_nav_ = true;
  clock_.observe(nav);
  const Utc stamp = nav.utc_ns != 0 ? Utc{nav.utc_ns, (nav.validity & kNavUtcFromGnss) != 0 ? UtcSource::kGnss
                                                                                             : UtcSource::kRealtime}
                                    : clock_.at(nav.t_ns);
  if (enabled(TopicId::kOdom)) {
    if (fill_odom(nav, stamp, settings_.world_frame_id, settings_.frame_id, odom_msg_)) {
      publish(TopicId::kOdom, &odom_msg_);
    } else {
      ++counts_.unconverted;
    }
  }
  if (enabled(TopicId::kNavState)) {
    fill_nav_state(nav, stamp, nav_msg_);
    publish(TopicId::kNavState, &nav_msg_);
  }
}

void DdsSink::on_diagnostics(const Diagnostics& d) {
  const Utc stamp = clock_.at(d.t_ns);
  if (enabled(TopicId::kDiagnostics)) {
    const auto& msg = diag_array_.build(diagnostic_statuses(d, counts_), stamp, settings_.frame_id);
    publish(TopicId::kDiagnostics, &msg);
  }
  if (enabled(TopicId::kInsdDiagnostics)) {
    fill_insd_diagnostics(d, stamp, counts_, diag_storage_, diag_msg_);
    publish(TopicId::kInsdDiagnostics, &diag_msg_);
  }
}

}  // namespace insd::dds
