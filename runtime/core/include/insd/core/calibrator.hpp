// Applies a source's calibration table and mounting rotation to its records, before any
// estimator sees them (docs/design.md: every estimator gets calibrated data).
//
// In the chip's own axes first (that is where hard/soft iron and biases were measured), then the
// mounting rotation into the body frame:
//   mag_b   = R_bc * (S * (m_raw - o))          S = soft-iron matrix, o = hard-iron offset (uT)
//   gyro_b  = R_bc * (w_raw - b_g)
//   accel_b = R_bc * (k .* (a_raw - o_a))       k = per-axis scale
// R_bc = Rz(yaw) Ry(pitch) Rx(roll) from `mounting = [roll, pitch, yaw]` (deg): the rotation
// that takes chip axes to body axes.
#pragma once

#include <Eigen/Core>

#include "insd/records.hpp"

namespace insd::core {

struct SourceCalibration {
  Eigen::Vector3d mag_offset_uT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mag_soft_iron = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_offset_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d mounting_rpy_rad = Eigen::Vector3d::Zero();
};

class Calibrator {
 public:
  Calibrator() = default;
  explicit Calibrator(const SourceCalibration& c);
  // In place; records of other kinds pass unchanged. Real-time safe.
  void apply(SensorRecord& r) const;

 private:
  SourceCalibration cal_{};
  Eigen::Matrix3d body_from_chip_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d mag_matrix_ = Eigen::Matrix3d::Identity();  // R_bc * S, precomputed
};

}  // namespace insd::core
