// Gyro bias at rest: the mean rate over a still recording, after checking it really was still
// (rest_check.hpp). A device that moved would put its motion into the bias, so it is refused.
#pragma once

#include <span>

#include "insd/calibration/outcome.hpp"
#include "insd/calibration/rest_check.hpp"

namespace insd::calibration {

struct GyroBias {
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
  ImuStats stats;
  // 1-sigma uncertainty of the mean (white noise only): std / sqrt(n).
  Eigen::Vector3d bias_sigma_rad_s = Eigen::Vector3d::Zero();
};

inline constexpr std::size_t kMinGyroSamples = 50;

Outcome<GyroBias> estimate_gyro_bias(std::span<const ImuSample> samples,
                                     const navmath::RestConfig& rest = kCalibrationRest);

}  // namespace insd::calibration
