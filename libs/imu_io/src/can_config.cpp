#include "insd/imu_io/can_config.hpp"

#include <cmath>

namespace insd::imu_io {

Status parse_can_source_config(const toml::table& options, CanSourceConfig& out) {
  out = {};
  const std::string transport = options["transport"].value_or(std::string("socketcan"));
  if (transport != "socketcan" && transport != "candump")
    return Status::error("imu_can: transport must be \"socketcan\" or \"candump\", not \"" + transport + "\"");
  out.replay = transport == "candump";
  out.interface = options["interface"].value_or(std::string("can0"));
  out.log_file = options["log_file"].value_or(std::string());
  if (out.replay && out.log_file.empty()) return Status::error("imu_can: transport = \"candump\" needs `log_file`");
  if (const auto speed = options["replay_speed"].value<double>()) {
    if (!(*speed > 0.0)) return Status::error("imu_can: replay_speed must be positive or \"max\"");
    out.replay_speed = *speed;
  } else if (const auto keyword = options["replay_speed"].value<std::string>(); keyword && *keyword != "max") {
    return Status::error("imu_can: replay_speed must be a number or \"max\", not \"" + *keyword + "\"");
  }
  out.reopen_interval_ms = static_cast<int>(std::lround(options["reopen_interval_s"].value_or(1.0) * 1e3));
  out.heartbeat_timeout_ns = std::llround(options["heartbeat_timeout_s"].value_or(2.0) * 1e9);
  out.stats_interval_s = options["stats_interval_s"].value_or(10.0);
  return Status::ok();
}

}  // namespace insd::imu_io
