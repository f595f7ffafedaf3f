// Is the device at rest? Per-axis sample standard deviations of gyro and accelerometer against
// thresholds a hand-held or vibrating device exceeds, but a MEMS IMU on a table does not
// (ITG-3200 noise ~0.007 rad/s RMS at 100 Hz, ADXL345 ~0.03 m/s^2).
#pragma once

#include <span>

#include <Eigen/Core>

#include "insd/records.hpp"

namespace insd::calibration {

struct RestLimits {
  double gyro_std_rad_s = 0.02;
  double accel_std_m_s2 = 0.15;
};

struct ImuStats {
  std::size_t n = 0;
  Eigen::Vector3d gyro_mean_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_std_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_std_m_s2 = Eigen::Vector3d::Zero();

  bool at_rest(const RestLimits& l) const {
    return gyro_std_rad_s.maxCoeff() <= l.gyro_std_rad_s && accel_std_m_s2.maxCoeff() <= l.accel_std_m_s2;
  }
};

ImuStats imu_stats(std::span<const ImuSample> samples);

}  // namespace insd::calibration
