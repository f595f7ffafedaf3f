// Static alignment: the attitude q_nb (body -> NED) that makes one accelerometer and one
// magnetometer sample agree with the world: specific force (0, 0, -g) in NED at rest, and the
// field's horizontal part pointing to magnetic north (true heading = magnetic + declination).
//
// Works for any body frame: q_nb is whatever rotates the body into NED (a sensor that reads +g on
// its z axis at rest simply comes out rolled by 180 deg).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace insd::attitude {

// Tilt only (yaw chosen so that the body x axis has zero heading, or the closest to it).
Eigen::Quaterniond align_from_accel(const Eigen::Vector3d& accel_m_s2);

// Tilt from the accelerometer and heading from the magnetometer. Falls back to tilt only when the
// field is (nearly) parallel to gravity.
Eigen::Quaterniond align_from_accel_mag(const Eigen::Vector3d& accel_m_s2,
                                        const Eigen::Vector3d& mag_uT, double declination_rad);

// Heading (rad, from true north) of the field's horizontal part seen through attitude q_nb,
// minus the declination: the rotation about NED down that would make the field point to magnetic
// north is  wrap_pi(declination - field_heading). NaN when the horizontal part is tiny.
double field_heading_rad(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_uT);
// The same from the field already rotated into NED (m_n = q_nb * mag_uT).
double field_heading_ned_rad(const Eigen::Vector3d& field_ned_uT);

// Rotation about NED down applied on the world side: q <- Rz(angle) * q (leaves roll/pitch
// observations of gravity unchanged).
Eigen::Quaterniond rotate_about_down(const Eigen::Quaterniond& q_nb, double angle_rad);

}  // namespace insd::attitude
