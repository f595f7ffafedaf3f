// Synthetic trajectories for the INS tests: a level vehicle moving in the local NED plane, its
// perfect IMU readings (specific force and rate including gravity, Earth rate, Coriolis and
// transport rate, so that a correct mechanisation reproduces the trajectory) and GNSS fixes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/wgs84.hpp"
#include "insd/records.hpp"

namespace insd::ins::testing {

// The vehicle's state at time t: NED position from the origin, velocity, acceleration, and its
// attitude (roll, pitch, yaw) with the body rate of the attitude change (d(rpy)/dt).
struct Kinematics {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_ned_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rate_rad_s = Eigen::Vector3d::Zero();  // only yaw rate is used with roll/pitch 0
};

using Trajectory = std::function<Kinematics(double t_s)>;

inline const navmath::wgs84::Geodetic kTestOrigin{0.6, 2.0, 100.0};  // ~34 deg N

struct SensorErrors {
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
};

// Rest for `rest_s`, then along `course` with constant acceleration a up to v_max, then cruise,
// heading `heading` throughout (a car: heading = course; a multirotor may fly sideways), at a
// constant roll and pitch.
Trajectory move(double heading, double course, double rest_s, double a, double v_max,
                double roll = 0.0, double pitch = 0.0);

// Perfect IMU reading (plus constant biases) at time t.
ImuSample imu_at(const Trajectory& traj, double t_s, const SensorErrors& err = {});
// Field reading of a magnetometer for the given NED field.
MagSample mag_at(const Trajectory& traj, double t_s, const Eigen::Vector3d& field_ned_uT);
// Error-free GNSS fix (position of the IMU, horizontal velocity from the trajectory) at t.
GnssFix fix_at(const Trajectory& traj, double t_s);

std::int64_t to_ns(double t_s);

}  // namespace insd::ins::testing
