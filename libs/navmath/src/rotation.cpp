#include "insd/navmath/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace insd::navmath {

Eigen::Quaterniond quat_from_euler(double roll_rad, double pitch_rad, double yaw_rad) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX());
  return q.normalized();
}

Eigen::Vector3d euler_from_quat(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  // sin(pitch) clamped: rounding can push it past 1 at the pole.
  const double sin_pitch = std::clamp(2.0 * (w * y - x * z), -1.0, 1.0);
  const double pitch = std::asin(sin_pitch);
  if (std::abs(sin_pitch) > 1.0 - 1e-12) {
    // Gimbal lock: only yaw -/+ roll is defined; report it all as yaw.
    const double yaw = 2.0 * std::atan2(z, w);
    return {0.0, pitch, std::remainder(yaw, 2.0 * M_PI)};
  }
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec_rad) {
  const double angle = rotvec_rad.norm();
  if (angle < 1e-9) {
    // Second-order series keeps small rotations accurate without dividing by ~0.
    Eigen::Quaterniond q(1.0, 0.5 * rotvec_rad.x(), 0.5 * rotvec_rad.y(), 0.5 * rotvec_rad.z());
    return q.normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotvec_rad / angle));
}

Eigen::Vector3d quat_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(s, q.w()) * v / s;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::abs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, d));
}

Eigen::Matrix3d enu_from_ned() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return m;
}

Eigen::Matrix3d flu_from_frd() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

Eigen::Quaterniond enu_attitude_from_ned(const Eigen::Quaterniond& q_nb) {
  return (Eigen::Quaterniond(enu_from_ned()) * q_nb).normalized();
}

Eigen::Quaterniond ned_attitude_from_enu(const Eigen::Quaterniond& q_eb) {
  return (Eigen::Quaterniond(enu_from_ned()) * q_eb).normalized();
}

}  // namespace insd::navmath
