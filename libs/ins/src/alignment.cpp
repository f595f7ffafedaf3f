#include "insd/ins/alignment.hpp"

#include <cmath>

#include "insd/navmath/rotation.hpp"

namespace insd::ins {

RollPitch level_from_specific_force(const Eigen::Vector3d& f) {
  return {std::atan2(-f.y(), -f.z()), std::atan2(f.x(), std::hypot(f.y(), f.z()))};
}

RollPitch level_in_motion(const Eigen::Vector3d& f_b, const Eigen::Vector3d& a_n, double yaw) {
  RollPitch rp = level_from_specific_force(f_b);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix3d r_nb =
        navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, yaw).toRotationMatrix();
    rp = level_from_specific_force(f_b - r_nb.transpose() * a_n);
  }
  return rp;
}

double tilt_compensated_heading(const Eigen::Vector3d& m_b, double roll, double pitch) {
  // Level the field: m_h = Ry(pitch) Rx(roll) m_b; then heading = atan2(-m_h.y, m_h.x).
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double mx = m_b.x() * cp + (m_b.y() * sr + m_b.z() * cr) * sp;  // eq. (7), FRD
  const double my = m_b.y() * cr - m_b.z() * sr;                         // eq. (8), FRD
  return std::atan2(-my, mx);                                            // eq. (9)
}

FieldShape field_shape(const Eigen::Vector3d& m_n) {
  return {m_n.norm(), std::atan2(m_n.z(), m_n.head<2>().norm())};
}

}  // namespace insd::ins
