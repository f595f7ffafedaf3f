// The [source.calibration] table insd-calibrate writes, in the keys the runtime reads
// (config/service_config.hpp Calibration): paste it under the source's [[source]] table.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace insd::calibrate {

struct CalibrationTable {
  std::optional<Eigen::Vector3d> mag_offset_uT;
  std::optional<Eigen::Matrix3d> mag_soft_iron;
  std::optional<Eigen::Vector3d> gyro_bias_rad_s;
  std::optional<Eigen::Vector3d> accel_offset_m_s2;
  std::optional<Eigen::Vector3d> accel_scale;
};

// `comment` lines (the quality summary) go first, each prefixed with "# ".
std::string to_toml(const CalibrationTable& table, const std::string& comment);

}  // namespace insd::calibrate
