// The magnetometer calibration insd's runtime applies, in the chip's axes:
//   calibrated_uT = soft_iron * (raw_uT - offset_uT)
// (runtime/core calibrator.hpp; the [source.calibration] keys mag_offset_uT and mag_soft_iron).
#pragma once

#include <Eigen/Core>

namespace insd::calibration {

enum class MagModel { k2d, k3d };

struct MagCalibration {
  Eigen::Vector3d offset_uT = Eigen::Vector3d::Zero();           // hard iron
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();       // maps the ellipsoid to a sphere

  Eigen::Vector3d apply(const Eigen::Vector3d& raw_uT) const { return soft_iron * (raw_uT - offset_uT); }
};

}  // namespace insd::calibration
