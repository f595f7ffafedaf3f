#include "insd/imu_io/can_config.hpp"

#include <cmath>

#include "insd/option_view.hpp"

namespace insd::imu_io {

Status parse_can_source_config(const toml::table& options, CanSourceConfig& out) {
  // Every value the given one or the declared default; the runtime validated types, ranges and
  // choices. What remains is what one key's declaration cannot say.
  const Options o(options, kCanSourceOptions);
  out = {};
  out.replay = o.text("transport") == "candump";
  out.interface = o.text("interface");
  out.log_file = o.text("log_file");
  if (out.replay && out.log_file.empty()) return Status::error("imu_can: transport = \"candump\" needs `log_file`");
  out.replay_speed = o.keyword("replay_speed") ? 0.0 : o.number("replay_speed");  // "max": as fast as possible
  out.reopen_interval_ms = static_cast<int>(std::lround(o.number("reopen_interval_s") * 1e3));
  out.heartbeat_timeout_ns = std::llround(o.number("heartbeat_timeout_s") * 1e9);
  out.stats_interval_s = o.number("stats_interval_s");
  out.imu_model = o.maybe_text("imu_model").value_or("");
  return Status::ok();
}

}  // namespace insd::imu_io
