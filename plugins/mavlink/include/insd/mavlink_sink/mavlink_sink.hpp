// The "mavlink" sink: insd's estimate to a flight controller as MAVLink 2 (ArduPilot's external
// navigation input, VISO_TYPE = MAVLink): ODOMETRY (#331) at `rate_hz` of the estimate's time
// and a HEARTBEAT (#0) once a second of wall time, from component MAV_COMP_ID_VISUAL_INERTIAL_
// ODOMETRY (197) as MAV_TYPE_ONBOARD_CONTROLLER, over UDP or a serial port (link.hpp).
//
// Runs on the sink thread: a slow or broken link costs that thread only, never the estimator's
// cycle (a full sink ring drops and counts). Nothing is read from the link: nothing a flight
// controller or anyone else sends can change what insd computes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include "insd/dds/rate_gate.hpp"
#include "insd/mavlink/frame.hpp"
#include "insd/mavlink_sink/link.hpp"
#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::mavlink_sink {

inline constexpr OptionSpec kMavlinkOptions[] = {
    {.key = "transport", .type = OptionType::kEnum, .default_toml = "\"udp\"",
     .meaning = "udp (to host:port) or serial (to device at baud)", .choices = "udp|serial"},
    {.key = "host", .type = OptionType::kString, .default_toml = "\"127.0.0.1\"",
     .meaning = "UDP destination: a ground station, mavproxy/mavlink-router or ArduPilot SITL"},
    {.key = "port", .type = OptionType::kInteger, .default_toml = "14550", .meaning = "UDP destination port",
     .min = 1.0, .max = 65535.0},
    {.key = "device", .type = OptionType::kString, .default_toml = "\"\"",
     .meaning = "serial port wired to the flight controller's TELEM port (transport = \"serial\")"},
    {.key = "baud", .type = OptionType::kInteger, .default_toml = "921600",
     .meaning = "serial baud rate; the flight controller's SERIALn_BAUD must match", .min = 4800.0,
     .max = 2000000.0},
    {.key = "rate_hz", .type = OptionType::kFloat, .default_toml = "30.0",
     .meaning = "ODOMETRY messages per second of the estimate's time", .min = 1.0, .max = 100.0},
    {.key = "system_id", .type = OptionType::kInteger, .default_toml = "1",
     .meaning = "MAVLink system id: the vehicle's (the flight controller's SYSID_THISMAV)", .min = 1.0,
     .max = 255.0},
    {.key = "component_id", .type = OptionType::kInteger, .default_toml = "197",
     .meaning = "MAVLink component id (197 = MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY)", .min = 1.0, .max = 255.0},
    {.key = "retry_min_s", .type = OptionType::kFloat, .default_toml = "0.5",
     .meaning = "first wait before reopening a failed link; doubles up to retry_max_s", .min = 0.01, .max = 60.0},
    {.key = "retry_max_s", .type = OptionType::kFloat, .default_toml = "8.0",
     .meaning = "longest wait between attempts to reopen a failed link", .min = 0.01, .max = 600.0},
    {.key = "gps_input", .type = OptionType::kBool, .default_toml = "false",
     .meaning = "also send GPS_INPUT (#232): insd's fix as a GPS for ArduPilot (GPS_TYPE = 14)"},
    {.key = "gps_input_rate_hz", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "GPS_INPUT messages per second of the estimate's time (gps_input = true)", .min = 1.0, .max = 50.0},
    {.key = "gps_id", .type = OptionType::kInteger, .default_toml = "0",
     .meaning = "GPS_INPUT's gps_id: which of the flight controller's GPS instances insd is", .min = 0.0, .max = 255.0},
};

class MavlinkSink final : public Sink {
 public:
  Status configure(const PluginConfig& config) override;
  // GNSS fixes only for GPS_INPUT's hdop, vdop and satellites.
  std::uint32_t wanted_kinds() const override {
    return kind_bit(RecordKind::kNav) | (gps_input_ ? kind_bit(RecordKind::kGnss) : 0u);
  }
  Status start() override;
  void consume(const OutputRecord& record) override;
  void flush() override;
  void stop() override;

  const LinkCounters& counters() const;
  std::uint64_t odometry_sent() const { return odometry_offered_; }
  std::uint64_t heartbeats_sent() const { return heartbeats_offered_; }
  std::uint64_t gps_inputs_sent() const { return gps_input_offered_; }

 private:
  void on_nav(const NavState& nav);
  void heartbeat_if_due(std::int64_t now_ns);
  void gps_input_if_due(const NavState& nav, std::int64_t now_ns);
  void send(std::span<const std::uint8_t> frame, std::int64_t now_ns);

  LinkSettings settings_;
  std::unique_ptr<Link> link_;
  mavlink::Address address_{1, 197};
  std::int64_t period_ns_ = 0;
  std::int64_t next_odometry_ns_ = 0;
  bool have_odometry_time_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  std::uint8_t mav_state_ = 3;  // MAV_STATE_STANDBY until an estimate says otherwise
  std::uint8_t sequence_ = 0;
  std::uint64_t odometry_offered_ = 0, heartbeats_offered_ = 0, gps_input_offered_ = 0;
  bool gps_input_ = false;
  std::uint8_t gps_id_ = 0;
  dds::RateGate gps_input_gate_;
  GnssFix last_fix_{};
  bool have_fix_ = false;
  std::array<std::uint8_t, mavlink::kMaxFrameLength> buffer_{};
};

}  // namespace insd::mavlink_sink
