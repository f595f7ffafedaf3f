// The "replay" source's options, declared once for validation, --describe and configure().
#pragma once

#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <toml++/toml.h>

#include "insd/options.hpp"
#include "insd/plugin.hpp"

namespace insd::replay {

inline constexpr OptionSpec kReplayOptions[] = {
    {.key = "path", .type = OptionType::kString, .default_toml = nullptr,
     .meaning = "data-set folder in the ASL layout (imu0/, mag0/, baro0/, gnss0/nmea.log, dataset.toml)"},
    {.key = "speed", .type = OptionType::kNumberOrKeyword, .default_toml = "\"max\"",
     .meaning = "factor of real time, or \"max\": as fast as the runtime takes it (lockstep, deterministic)",
     .min = 0.01, .max = 100.0, .choices = "max"},
    {.key = "start_s", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "skip data before this time (s from the first IMU sample)", .min = 0.0},
    {.key = "stop_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "end the replay at this time (s from the first IMU sample); default: the end", .min = 0.0},
    {.key = "gnss_outages", .type = OptionType::kPairArray, .default_toml = "[]",
     .meaning = "[[t0, t1], ...]: drop GNSS fixes in these windows (s from the first IMU sample)", .min = 0.0},
    {.key = "axis_remap", .type = OptionType::kFloatArray, .default_toml = "",
     .meaning = "roll, pitch, yaw (deg) of a body-frame rotation applied to every vector: v' = Rz Ry Rx v",
     .min = -360.0, .max = 360.0, .length = 3},
    {.key = "axis_remap_matrix", .type = OptionType::kMatrix, .default_toml = "",
     .meaning = "the same body-frame rotation as a 3x3 matrix R (v' = R v); excludes axis_remap",
     .min = -1.0, .max = 1.0, .length = 3},
    {.key = "body_frame", .type = OptionType::kEnum, .default_toml = "\"dataset\"",
     .meaning = "body frame announced to the estimators (after axis_remap): as dataset.toml says, or FRD/FLU/sensor",
     .choices = "dataset|FRD|FLU|sensor"},
    {.key = "truth", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "emit the data set's ground truth as Truth records (q body->NED, NED position)"},
    {.key = "gnss", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "replay gnss0/nmea.log when the data set has one"},
    {.key = "mag", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "replay mag0/ when the data set has one"},
    {.key = "baro", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "replay baro0/ (pressure, temperature) when the data set has one"},
};

struct ReplayOptions {
  std::filesystem::path path;
  double speed = 0.0;  // factor of real time; 0 = "max"
  double start_s = 0.0;
  double stop_s = kNaN;  // NaN = to the end
  std::vector<std::pair<double, double>> gnss_outages_s;
  Eigen::Matrix3d axis_remap = Eigen::Matrix3d::Identity();  // v' = R v
  bool remapped = false;
  std::optional<BodyFrame> body_frame;  // nullopt = as dataset.toml says
  bool truth = true;
  bool gnss = true;
  bool mag = true;
  bool baro = true;

  bool max_speed() const { return speed <= 0.0; }
};

// From a validated options table (defaults filled in). Returns an error for what validation cannot
// see: an axis_remap_matrix that is not a rotation, both remap keys at once, stop before start.
Status parse_replay_options(const toml::table& options, ReplayOptions& out);

}  // namespace insd::replay
