// The imu_can source's declared options and their translation (in the library so the tests check
// the shipped config against the same table the runtime validates with).
#pragma once

#include <string>

#include <toml++/toml.h>

#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {

struct CanSourceConfig {
  bool replay = false;              // candump log instead of a live interface
  std::string interface = "can0";
  std::string log_file;
  double replay_speed = 0.0;        // <= 0: as fast as possible
  int reopen_interval_ms = 1000;
  std::int64_t heartbeat_timeout_ns = 2'000'000'000;
  double stats_interval_s = 10.0;
};

Status parse_can_source_config(const toml::table& options, CanSourceConfig& out);

inline constexpr OptionSpec kCanSourceOptions[] = {
    {.key = "transport", .type = OptionType::kEnum, .default_toml = "\"socketcan\"", .meaning = "socketcan (live interface) or candump (replay a `candump -l` log)", .choices = "socketcan|candump"},
    {.key = "interface", .type = OptionType::kString, .default_toml = "\"can0\"", .meaning = "SocketCAN interface the mbed is on"},
    {.key = "log_file", .type = OptionType::kString, .default_toml = "\"\"", .meaning = "candump log to replay (transport = \"candump\"), relative to the config file"},
    {.key = "replay_speed", .type = OptionType::kNumberOrKeyword, .default_toml = "\"max\"", .meaning = "replay pace: factor of real time, or \"max\" (deterministic, on the log's clock)", .min = 0.01, .max = 100.0, .choices = "max"},
    {.key = "reopen_interval_s", .type = OptionType::kFloat, .default_toml = "1.0", .meaning = "how often a downed interface is re-opened", .min = 0.01, .max = 60.0},
    {.key = "heartbeat_timeout_s", .type = OptionType::kFloat, .default_toml = "2.0", .meaning = "warn when no MBED_STATUS frame came for this long", .min = 0.1, .max = 60.0},
    {.key = "stats_interval_s", .type = OptionType::kFloat, .default_toml = "10.0", .meaning = "how often frame, loss and bus-error counters are logged (0 = never)", .min = 0.0, .max = 3600.0},
};

}  // namespace insd::imu_io
