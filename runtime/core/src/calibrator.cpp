#include "insd/core/calibrator.hpp"

#include "insd/navmath/rotation.hpp"

namespace insd::core {

using navmath::to_array;
using navmath::to_eigen;

Calibrator::Calibrator(const SourceCalibration& c)
    : cal_(c),
      body_from_chip_(navmath::quat_from_euler(c.mounting_rpy_rad).toRotationMatrix()),
      mag_matrix_(body_from_chip_ * c.mag_soft_iron) {}

void Calibrator::apply(SensorRecord& r) const {
  switch (r.kind) {
    case RecordKind::kImu: {
      const Eigen::Vector3d w = body_from_chip_ * (to_eigen(r.imu.gyro_rad_s) - cal_.gyro_bias_rad_s);
      const Eigen::Vector3d a =
          body_from_chip_ *
          cal_.accel_scale.cwiseProduct(to_eigen(r.imu.accel_m_s2) - cal_.accel_offset_m_s2);
      r.imu.gyro_rad_s = to_array(w);
      r.imu.accel_m_s2 = to_array(a);
      break;
    }
    case RecordKind::kMag:
      r.mag.mag_uT = to_array(Eigen::Vector3d(mag_matrix_ * (to_eigen(r.mag.mag_uT) - cal_.mag_offset_uT)));
      break;
    default:
      break;
  }
}

}  // namespace insd::core
