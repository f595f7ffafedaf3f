#include "insd/sim/truth_model.hpp"

#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "rk4_heading_position.hpp"

namespace insd::sim {

namespace {

// Unit vector of the direction of travel in NED for a vehicle pitched by `pitch`, heading `yaw`.
Eigen::Vector3d travel_direction(double pitch_rad, double yaw_rad) {
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  return {cp * std::cos(yaw_rad), cp * std::sin(yaw_rad), -sp};
}

}  // namespace

TruthModel::TruthModel(const Course* course, const navmath::wgs84::Geodetic& origin,
                       double heading0_rad, const Eigen::Vector3d& field_ned_uT)
    : course_(course),
      origin_(origin),
      earth_rate_ned_(navmath::wgs84::earth_rate_ned(origin.lat_rad)),
      field_ned_uT_(field_ned_uT),
      yaw_rad_(heading0_rad) {}

void TruthModel::derivative(double t_s, double yaw_rad, double& d_yaw,
                            Eigen::Vector3d& d_p) const {
  const Profile m = course_->at(t_s);
  d_yaw = m.yaw_rate_rad_s;
  d_p = m.speed_m_s * travel_direction(m.pitch_rad, yaw_rad);
}

void TruthModel::advance_to(double t_s) {
  rk4_advance(t_s_, t_s, kMaxStep_s, yaw_rad_, p_ned_m_,
              [this](double t, double yaw, double& d_yaw, Eigen::Vector3d& d_p) { derivative(t, yaw, d_yaw, d_p); });
}

TruthSample TruthModel::sample() const {
  const Profile m = course_->at(t_s_);
  const double yaw = navmath::wrap_pi(yaw_rad_);
  const double sp = std::sin(m.pitch_rad), cp = std::cos(m.pitch_rad);
  const double sy = std::sin(yaw), cy = std::cos(yaw);
  const double yaw_rate = m.yaw_rate_rad_s;

  TruthSample s;
  s.t_s = t_s_;
  s.euler_rad = {0.0, m.pitch_rad, yaw};
  s.q_nb = navmath::quat_from_euler(0.0, m.pitch_rad, yaw);
  s.p_ned_m = p_ned_m_;
  const Eigen::Vector3d u = travel_direction(m.pitch_rad, yaw);
  s.v_ned_m_s = m.speed_m_s * u;
  const Eigen::Vector3d du_dpitch{-sp * cy, -sp * sy, -cp};
  const Eigen::Vector3d du_dyaw{-cp * sy, cp * cy, 0.0};
  s.a_ned_m_s2 = m.accel_m_s2 * u +
                 m.speed_m_s * (du_dpitch * m.pitch_rate_rad_s + du_dyaw * yaw_rate);

  // ZYX Euler kinematics with roll = 0: w_nb_b = (-yaw' sin(pitch), pitch', yaw' cos(pitch)).
  const Eigen::Vector3d w_nb_b{-yaw_rate * sp, m.pitch_rate_rad_s, yaw_rate * cp};
  const Eigen::Matrix3d r_bn = s.q_nb.toRotationMatrix().transpose();
  s.gyro_rad_s = w_nb_b + r_bn * earth_rate_ned_;

  const double height_m = origin_.alt_m - p_ned_m_.z();
  const Eigen::Vector3d g_ned{0.0, 0.0,
                              navmath::wgs84::normal_gravity_m_s2(origin_.lat_rad, height_m)};
  s.accel_m_s2 = r_bn * (s.a_ned_m_s2 - g_ned);
  s.mag_uT = r_bn * field_ned_uT_;
  s.moving = std::abs(m.speed_m_s) > 1e-6 || std::abs(yaw_rate) > 1e-9 ||
             std::abs(m.pitch_rate_rad_s) > 1e-9;
  return s;
}

}  // namespace insd::sim
