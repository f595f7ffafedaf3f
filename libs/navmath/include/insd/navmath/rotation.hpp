// Attitude conventions shared by every part of insd, in one place.
//
// - Quaternions are Hamilton, scalar first in records (insd::Quat = w, x, y, z).
// - q_nb rotates a body-frame vector into NED: v_n = q_nb * v_b.
// - Euler angles are ZYX (yaw, then pitch, then roll): R_nb = Rz(yaw) Ry(pitch) Rx(roll).
// - NED <-> ENU and FRD <-> FLU are both the same fixed swap (x<->y, z -> -z for NED/ENU;
//   y -> -y, z -> -z for FRD/FLU); conversions of attitudes between them live here only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/records.hpp"

namespace insd::navmath {

inline Eigen::Quaterniond to_eigen(const Quat& q) { return {q[0], q[1], q[2], q[3]}; }
inline Quat to_array(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Eigen::Vector3d to_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
inline Vec3 to_array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// q_nb from roll, pitch, yaw (ZYX).
Eigen::Quaterniond quat_from_euler(double roll_rad, double pitch_rad, double yaw_rad);
inline Eigen::Quaterniond quat_from_euler(const Eigen::Vector3d& rpy) {
  return quat_from_euler(rpy.x(), rpy.y(), rpy.z());
}
// Roll, pitch, yaw (ZYX) of q_nb; at +-90 deg pitch roll and yaw are not separable, and the
// result puts the whole rotation about the vertical into yaw (roll = 0).
Eigen::Vector3d euler_from_quat(const Eigen::Quaterniond& q_nb);

// Skew-symmetric matrix: skew(a) * b == a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// Rotation vector (axis * angle) <-> unit quaternion.
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec_rad);
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);

// Smallest angle of the rotation between two attitudes.
double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// The fixed rotation between NED and ENU world frames (its own inverse): v_enu = kEnuFromNed * v_ned.
Eigen::Matrix3d enu_from_ned();
// The fixed rotation between FRD and FLU body frames (its own inverse).
Eigen::Matrix3d flu_from_frd();
// q_nb (body -> NED) to q (body -> ENU), same body frame.
Eigen::Quaterniond enu_attitude_from_ned(const Eigen::Quaterniond& q_nb);
Eigen::Quaterniond ned_attitude_from_enu(const Eigen::Quaterniond& q_eb);

}  // namespace insd::navmath
