// Is the device at rest? The calibration asks the one rest detector (insd/navmath/rest_detector.hpp)
// with per-axis sample standard deviations over a block, against thresholds a hand-held or
// vibrating device exceeds, but a MEMS IMU on a table does not (ITG-3200 noise ~0.007 rad/s RMS at
// 100 Hz, ADXL345 ~0.03 m/s^2). ImuStats are a recording's statistics (Welford), for the fits.
#pragma once

#include <span>

#include <Eigen/Core>

#include "insd/navmath/rest_detector.hpp"
#include "insd/records.hpp"

namespace insd::calibration {

// Blocks of window_s (static_detector.hpp), or a whole recording (gyro_bias.hpp).
inline constexpr navmath::RestConfig kCalibrationRest{.statistic = navmath::RestStatistic::kBlockSpread,
                                                      .window_s = 0.5,
                                                      .gyro_max_rad_s = 0.02,
                                                      .accel_max_m_s2 = 0.15};

struct ImuStats {
  std::size_t n = 0;
  Eigen::Vector3d gyro_mean_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_std_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_std_m_s2 = Eigen::Vector3d::Zero();

  bool at_rest(const navmath::RestConfig& c = kCalibrationRest) const {
    return navmath::spread_below(gyro_std_rad_s, accel_std_m_s2, c);
  }
};

ImuStats imu_stats(std::span<const ImuSample> samples);

}  // namespace insd::calibration
