// The imu_can source's declared options and their translation (in the library so the tests check
// the shipped config against the same table the runtime validates with).
#pragma once

#include <string>

#include <toml++/toml.h>

#include "insd/imu_noise_presets.hpp"
#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::imu_io {

// What the options say (no defaults of its own: they are kCanSourceOptions' below).
struct CanSourceConfig {
  bool replay = false;              // candump log instead of a live interface
  std::string interface;
  std::string log_file;
  double replay_speed = 0.0;        // <= 0: as fast as possible
  int reopen_interval_ms = 0;
  std::int64_t heartbeat_timeout_ns = 0;
  double stats_interval_s = 0.0;
  std::string imu_model;            // the mbed board's IMU chip, "" = unknown (SiteInfo::imu_model)
};

// Reads a validated options table through the options view (defaults from the declaration below;
// types, ranges and choices are not checked again); checks what one key cannot: a replay needs
// its log file.
Status parse_can_source_config(const toml::table& options, CanSourceConfig& out);

inline constexpr OptionSpec kCanSourceOptions[] = {
    {.key = "transport", .type = OptionType::kEnum, .default_toml = "\"socketcan\"", .meaning = "socketcan (live interface) or candump (replay a `candump -l` log)", .choices = "socketcan|candump"},
    {.key = "interface", .type = OptionType::kString, .default_toml = "\"can0\"", .meaning = "SocketCAN interface the mbed is on"},
    {.key = "log_file", .type = OptionType::kString, .default_toml = "\"\"", .meaning = "candump log to replay (transport = \"candump\"), relative to the config file"},
    {.key = "replay_speed", .type = OptionType::kNumberOrKeyword, .default_toml = "\"max\"", .meaning = "replay pace: factor of real time, or \"max\" (deterministic, on the log's clock)", .min = 0.01, .max = 100.0, .choices = "max"},
    {.key = "reopen_interval_s", .type = OptionType::kFloat, .default_toml = "1.0", .meaning = "how often a downed interface is re-opened", .min = 0.01, .max = 60.0},
    {.key = "heartbeat_timeout_s", .type = OptionType::kFloat, .default_toml = "2.0", .meaning = "warn when no MBED_STATUS frame came for this long", .min = 0.1, .max = 60.0},
    {.key = "stats_interval_s", .type = OptionType::kFloat, .default_toml = "10.0", .meaning = "how often frame, loss and bus-error counters are logged (0 = never)", .min = 0.0, .max = 3600.0},
    {.key = "imu_model", .type = OptionType::kEnum, .default_toml = "", .meaning = "the IMU chip on the mbed's sensor board, whose datasheet noise the estimators take (SiteInfo::imu_model; default: unknown, the estimators' declared noise)", .choices = kImuModelChoices},
};

}  // namespace insd::imu_io
