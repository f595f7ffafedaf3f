// The simulated vehicle's true motion and the ideal (error-free) sensor readings it implies.
//
// Frames: navigation = NED tangent plane fixed to the Earth at the origin; body = FRD. The vehicle
// drives along its body x axis, pitched by the ground's grade, never rolled (a ground robot).
// Heading and position are integrated with RK4 from the course's smooth profiles; everything else
// (velocity, acceleration, attitude, rates) is evaluated in closed form at the requested instant,
// so the ideal measurements are exactly consistent with the truth:
//   gyro  = w_nb_b + R_bn w_ie_n       (the tangent frame turns with the Earth, at w_ie)
//   accel = R_bn (a_n - g_n),  g_n = (0, 0, normal gravity at the origin's latitude and current
//           height). The Coriolis term 2 w_ie x v (< 3e-4 m/s^2 at the robot's speeds, below one
//           ADXL345 LSB) is left out on purpose, so "accel in NED + g = dv/dt" holds exactly.
//   mag   = R_bn m_n                   (constant reference field in NED)
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/wgs84.hpp"
#include "insd/sim/course.hpp"

namespace insd::sim {

struct TruthSample {
  double t_s = 0.0;
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();  // roll, pitch, yaw (ZYX)
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_ned_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();   // ideal: w_ib in body
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();   // ideal specific force in body
  Eigen::Vector3d mag_uT = Eigen::Vector3d::Zero();       // ideal field in body
  bool moving = false;
};

class TruthModel {
 public:
  TruthModel() = default;
  TruthModel(const Course* course, const navmath::wgs84::Geodetic& origin, double heading0_rad,
             const Eigen::Vector3d& field_ned_uT);

  // Integrates forward to t_s (>= the current time) in RK4 steps of at most max_step_s.
  void advance_to(double t_s);
  TruthSample sample() const;
  double time_s() const { return t_s_; }

  static constexpr double kMaxStep_s = 0.01;

 private:
  // d/dt of (yaw, p_ned) at time t for the given yaw.
  void derivative(double t_s, double yaw_rad, double& d_yaw, Eigen::Vector3d& d_p) const;

  const Course* course_ = nullptr;
  navmath::wgs84::Geodetic origin_{};
  Eigen::Vector3d earth_rate_ned_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d field_ned_uT_ = Eigen::Vector3d::Zero();
  double t_s_ = 0.0;
  double yaw_rad_ = 0.0;
  Eigen::Vector3d p_ned_m_ = Eigen::Vector3d::Zero();
};

}  // namespace insd::sim
