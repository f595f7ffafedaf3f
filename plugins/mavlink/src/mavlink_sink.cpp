#include "insd/mavlink_sink/mavlink_sink.hpp"

#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "insd/mavlink_sink/gps_input.hpp"
#include "insd/mavlink_sink/odometry.hpp"
#include "insd/time.hpp"
#include "serial_port.hpp"

namespace insd::mavlink_sink {
namespace {

constexpr std::int64_t kHeartbeatPeriodNs = 1'000'000'000;  // MAVLink's 1 Hz heartbeat
constexpr std::int64_t kFixCurrentNs = 2'000'000'000;       // a GNSS fix's geometry is news for 2 s

}  // namespace

Status MavlinkSink::configure(const PluginConfig& config) {
  const toml::table& o = config.options;
  settings_.transport = o["transport"].value_or(std::string("udp")) == "serial" ? Transport::kSerial : Transport::kUdp;
  settings_.host = o["host"].value_or(std::string("127.0.0.1"));
  settings_.port = static_cast<std::uint16_t>(o["port"].value_or(std::int64_t{14550}));
  settings_.serial_device = o["device"].value_or(std::string());
  settings_.baud = static_cast<std::uint32_t>(o["baud"].value_or(std::int64_t{921600}));
  settings_.retry_min_s = o["retry_min_s"].value_or(0.5);
  settings_.retry_max_s = o["retry_max_s"].value_or(8.0);
  address_.system_id = static_cast<std::uint8_t>(o["system_id"].value_or(std::int64_t{1}));
  address_.component_id = static_cast<std::uint8_t>(o["component_id"].value_or(std::int64_t{197}));
  period_ns_ = static_cast<std::int64_t>(1e9 / o["rate_hz"].value_or(30.0));
  gps_input_ = o["gps_input"].value_or(false);
  gps_input_gate_.set_rate(o["gps_input_rate_hz"].value_or(5.0));
  gps_id_ = static_cast<std::uint8_t>(o["gps_id"].value_or(std::int64_t{0}));
  if (settings_.transport == Transport::kSerial && settings_.serial_device.empty())
    return Status::error("transport = \"serial\" needs `device` (e.g. \"/dev/ttyAMA0\")");
  if (settings_.transport == Transport::kSerial && !gps_nmea::baud_constant(static_cast<int>(settings_.baud)))
    return Status::error("baud " + std::to_string(settings_.baud) +
                         " is not one of 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600");
  if (settings_.retry_max_s < settings_.retry_min_s)
    return Status::error("retry_max_s must not be below retry_min_s");
  return Status::ok();
}

Status MavlinkSink::start() {
  // Opening happens on the first frame, through the same path as every retry: a flight controller
  // not yet plugged in is an outage to wait out, not a reason to stop insd.
  link_ = std::make_unique<Link>(settings_);
  spdlog::info("mavlink: ODOMETRY at {:.0f} Hz{} and HEARTBEAT at 1 Hz to {} as system {} component {}",
               1e9 / static_cast<double>(period_ns_), gps_input_ ? ", GPS_INPUT" : "", link_->describe(),
               address_.system_id, address_.component_id);
  return Status::ok();
}

const LinkCounters& MavlinkSink::counters() const {
  static const LinkCounters kNone{};
  return link_ ? link_->counters() : kNone;
}

void MavlinkSink::send(std::span<const std::uint8_t> frame, std::int64_t now_ns) {
  if (link_) link_->send(frame, now_ns);
  ++sequence_;  // wraps at 256, as the field does
}

void MavlinkSink::heartbeat_if_due(std::int64_t now_ns) {
  if (now_ns < next_heartbeat_ns_) return;
  next_heartbeat_ns_ = now_ns + kHeartbeatPeriodNs;
  const std::size_t n = mavlink::encode(heartbeat_payload(mav_state_), address_, sequence_, buffer_);
  ++heartbeats_offered_;
  send(std::span<const std::uint8_t>(buffer_.data(), n), now_ns);
}

void MavlinkSink::on_nav(const NavState& nav) {
  mav_state_ = system_status(nav);
  const std::int64_t now_ns = insd::monotonic_ns();
  heartbeat_if_due(now_ns);
  if (!publishable(nav)) return;
  gps_input_if_due(nav, now_ns);
  // Decimate on the estimate's own clock, keeping the phase (30 Hz of a 100 Hz estimator is
  // 33/33/34 ms apart on average); after a gap, start again instead of catching up.
  if (have_odometry_time_ && nav.t_ns < next_odometry_ns_) return;
  next_odometry_ns_ = have_odometry_time_ && nav.t_ns - next_odometry_ns_ < period_ns_ ? next_odometry_ns_ + period_ns_
                                                                                       : nav.t_ns + period_ns_;
  have_odometry_time_ = true;
  const std::size_t n = mavlink::encode(odometry_payload(nav), address_, sequence_, buffer_);
  ++odometry_offered_;
  send(std::span<const std::uint8_t>(buffer_.data(), n), now_ns);
}

void MavlinkSink::gps_input_if_due(const NavState& nav, std::int64_t now_ns) {
  if (!gps_input_ || !gps_input_gate_.admit(nav.t_ns)) return;
  // The receiver's geometry only while it is current: in an outage insd dead reckons, and an old
  // HDOP would tell ArduPilot's GPS checks otherwise.
  const bool fix_current = have_fix_ && nav.t_ns - last_fix_.t_ns <= kFixCurrentNs;
  const std::size_t n =
      mavlink::encode(gps_input_payload(nav, fix_current ? &last_fix_ : nullptr, gps_id_), address_, sequence_, buffer_);
  ++gps_input_offered_;
  send(std::span<const std::uint8_t>(buffer_.data(), n), now_ns);
}

void MavlinkSink::consume(const OutputRecord& record) {
  if (record.kind == RecordKind::kNav) {
    on_nav(record.nav);
  } else if (record.kind == RecordKind::kGnss) {
    last_fix_ = record.gnss;
    have_fix_ = true;
  }
}

void MavlinkSink::flush() { heartbeat_if_due(insd::monotonic_ns()); }

void MavlinkSink::stop() {
  if (!link_) return;
  const LinkCounters& c = link_->counters();
  spdlog::info("mavlink: {} ODOMETRY, {} HEARTBEAT and {} GPS_INPUT offered, {} frames sent, {} dropped while the link was "
               "down, {} dropped on a full buffer, {} outage(s)",
               odometry_offered_, heartbeats_offered_, gps_input_offered_, c.frames_sent, c.frames_dropped_down, c.frames_dropped_busy,
               c.outages);
  link_.reset();
}

}  // namespace insd::mavlink_sink
