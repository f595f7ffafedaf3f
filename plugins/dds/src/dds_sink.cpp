#include "insd/dds/dds_sink.hpp"
#include "insd/dds/domain_participant.hpp"

#include <filesystem>
#include <system_error>

#include <spdlog/spdlog.h>

#include "insd/dds/sink_options.hpp"
#include "insd/option_view.hpp"

namespace insd::dds {
namespace {

std::string format_error(std::string_view what, dds_return_t rc) {
  return std::string(what) + ": " + dds_strretcode(rc);
}

// [sink.qos.<topic>]: what is given overrides ROS 2's profile for the topic (each key is
// declared with no default: absent = the profile's). The runtime validated the topics and values.
void read_qos(const Options& qos, SinkSettings& s) {
  for (const TopicInfo& info : topic_catalogue()) {
    const toml::node* node = qos.node(info.key);
    if (node == nullptr || node->as_table() == nullptr) continue;
    const Options t(*node->as_table(), kQosTopicOptions);
    QosSettings& q = s.qos[static_cast<std::size_t>(info.id)];
    if (const auto rel = t.maybe_text("reliability")) q.reliable = *rel == "reliable";
    if (const auto history = t.maybe_text("history")) q.keep_all = *history == "keep_all";
    if (const auto depth = t.maybe_integer("depth")) q.depth = static_cast<std::int32_t>(*depth);
  }
}

// [sink.security]: the files of this node's identity, resolved and checked now, so a missing or
// unreadable one is a configuration error naming it rather than a failure at start.
Status read_security(const Options& t, const std::filesystem::path& config_dir, SinkSettings& s) {
  if (!t.flag("enabled")) return Status::ok();
  std::filesystem::path dir(t.text("dir"));
  if (dir.is_relative()) dir = config_dir / dir;
  // The identity's own files default to <identity>_cert.pem, ...; the shared ones are declared.
  SecurityFiles f = security_files_in(dir.string(), t.text("identity"));
  f.identity_ca = t.text("identity_ca");  // relative to dir (resolve_security_files)
  f.permissions_ca = t.text("permissions_ca");
  f.governance = t.text("governance");
  f.plugin_dir = t.text("plugin_dir");
  if (const auto v = t.maybe_text("certificate")) f.identity_certificate = *v;
  if (const auto v = t.maybe_text("private_key")) f.private_key = *v;
  if (const auto v = t.maybe_text("permissions")) f.permissions = *v;
  if (Status st = resolve_security_files(f, dir.string()); !st) return st;
  s.security = std::move(f);
  return Status::ok();
}

}  // namespace

DdsSink::~DdsSink() { stop(); }

Status DdsSink::configure(const PluginConfig& config) {
  // Every value the given one or the declared default (sink_options.hpp); the runtime validated
  // types, ranges and the QoS topics. What remains is what a declaration cannot say.
  const Options o(config.options, kSinkOptions);
  SinkSettings s;
  s.domain = static_cast<int>(o.integer("domain"));

  const auto ns = normalise_namespace(o.text("namespace"));
  if (!ns) return Status::error("dds: namespace is not a valid ROS 2 name (letters, digits, '_', '/')");
  s.ns = *ns;

  for (const std::string& key : o.texts("topics")) {
    const auto id = topic_by_key(key);
    if (!id) {
      std::string known;
      for (const TopicInfo& info : topic_catalogue()) known += std::string(known.empty() ? "" : ", ") + info.key;
      return Status::error("dds: unknown topic '" + key + "' (known: " + known + ")");
    }
    s.enabled[static_cast<std::size_t>(*id)] = true;
  }

  const double max_blocking_ms = o.number("max_blocking_ms");
  for (const TopicInfo& info : topic_catalogue()) {
    QosSettings q = default_qos(info.profile);
    q.max_blocking_ns = static_cast<std::int64_t>(max_blocking_ms * 1e6);
    s.qos[static_cast<std::size_t>(info.id)] = q;
  }
  if (const toml::node* qos = o.node("qos"); qos != nullptr && qos->as_table() != nullptr) {
    read_qos(Options(*qos->as_table(), kQosOptions), s);
  }

  // Relative paths in this table are relative to the config file.
  std::error_code ec;
  const std::filesystem::path config_dir =
      config.config_path.empty() ? std::filesystem::current_path(ec)
                                 : std::filesystem::absolute(std::filesystem::path(config.config_path), ec).parent_path();
  const std::string cyclone = o.text("cyclone_config");
  if (!cyclone.empty()) {
    std::filesystem::path p(cyclone);
    if (p.is_relative()) p = config_dir / p;
    if (!std::filesystem::is_regular_file(p, ec)) {
      return Status::error("dds: cyclone_config " + p.string() + " is not a readable file");
    }
    s.cyclone_config = std::filesystem::absolute(p, ec).string();
  }
  if (const toml::node* security = o.node("security"); security != nullptr && security->as_table() != nullptr) {
    if (Status st = read_security(Options(*security->as_table(), kSecurityOptions), config_dir, s); !st) return st;
  }
  s.frame_id = o.text("frame_id");
  s.world_frame_id = o.text("world_frame_id");
  if (s.frame_id.empty() || s.world_frame_id.empty()) return Status::error("dds: frame ids must not be empty");
  s.gnss_uere_m = o.number("gnss_uere_m");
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
    const dds_entity_t writer = create_keyless_writer(participant_, info.descriptor, name.c_str(), qos);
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
