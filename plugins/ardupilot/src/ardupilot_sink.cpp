#include "insd/ardupilot/ardupilot_sink.hpp"

#include <spdlog/spdlog.h>

#include "insd/ardupilot/ardupilot_tf.hpp"
#include "insd/dds/topics.hpp"

namespace insd::ardupilot {

Status ArduPilotSink::configure(const PluginConfig& config) {
  const toml::table& o = config.options;
  ArduPilotSettings s;
  s.domain = static_cast<int>(o["domain"].value_or<std::int64_t>(0));
  if (s.domain < 0 || s.domain > 232) return Status::error("ardupilot_dds: domain must be 0..232");
  s.rate_hz = o["rate_hz"].value_or(30.0);
  if (!(s.rate_hz >= 1.0 && s.rate_hz <= 1000.0)) return Status::error("ardupilot_dds: rate_hz must be 1..1000");
  if (Status st = dds::resolve_cyclone_config(o["cyclone_config"].value_or<std::string>(""), config.config_path,
                                              "ardupilot_dds", s.cyclone_config);
      !st) {
    return st;
  }
  settings_ = std::move(s);
  gate_.set_rate(settings_.rate_hz);
  return Status::ok();
}

Status ArduPilotSink::start() {
  if (dds_.participant > 0) return Status::ok();
  clock_.refresh_realtime();
  if (Status st = dds::open_participant(settings_.domain, settings_.cyclone_config, nullptr, "ardupilot_dds", dds_); !st) {
    return st;
  }
  // ArduPilot's reader (AP_DDS_Topic_Table.h): best effort, volatile, keep last 5.
  dds_qos_t* qos = dds::make_qos(dds::QosSettings{.reliable = false, .keep_all = false, .depth = 5});
  writer_ = dds::create_keyless_writer(dds_.participant, &tf2_msgs_msg_dds__TFMessage__desc, kApTfTopic, qos);
  dds_delete_qos(qos);
  if (writer_ < 0) {
    const dds_return_t rc = writer_;
    stop();
    return Status::error(std::string("ardupilot_dds: cannot create writer for rt/ap/tf: ") + dds_strretcode(rc));
  }
  spdlog::info("ardupilot_dds: publishing odom -> base_link on domain {} as rt/ap/tf at {} Hz", settings_.domain,
               settings_.rate_hz);
  return Status::ok();
}

void ArduPilotSink::stop() {
  dds::close_participant(dds_);
  writer_ = 0;
}

void ArduPilotSink::consume(const OutputRecord& record) {
  if (writer_ <= 0 || record.kind != RecordKind::kNav) return;
  if (!gate_.admit(record.nav.t_ns)) {
    ++counts_.skipped_by_rate;
    return;
  }
  clock_.refresh_realtime();
  if (!fill_odom_transform(record.nav, clock_.at(record.nav.t_ns).utc_ns, transform_, msg_)) {
    ++counts_.not_expressible;
    return;
  }
  if (dds_write(writer_, &msg_) == DDS_RETCODE_OK) {
    ++counts_.written;
  } else {
    ++counts_.write_failures;
  }
}

}  // namespace insd::ardupilot
