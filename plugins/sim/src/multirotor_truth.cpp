#include "insd/sim/multirotor_truth.hpp"

#include <cmath>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "rk4_heading_position.hpp"

namespace insd::sim {

namespace {

const Eigen::Matrix3d& yaw_generator() {
  static const Eigen::Matrix3d s = (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 0).finished();
  return s;
}

}  // namespace

Eigen::Matrix3d heading_rotation(double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return (Eigen::Matrix3d() << c, -s, 0, s, c, 0, 0, 0, 1).finished();
}

MultirotorTruth::MultirotorTruth(const FlightPlan* plan, const navmath::wgs84::Geodetic& origin,
                                 double heading0_rad, double drag_1_s,
                                 const Eigen::Vector3d& field_ned_uT)
    : plan_(plan),
      origin_(origin),
      earth_rate_ned_(navmath::wgs84::earth_rate_ned(origin.lat_rad)),
      field_ned_uT_(field_ned_uT),
      meridian_radius_m_(navmath::wgs84::meridian_radius_m(origin.lat_rad) + origin.alt_m),
      transverse_radius_m_(navmath::wgs84::transverse_radius_m(origin.lat_rad) + origin.alt_m),
      drag_1_s_(drag_1_s),
      yaw_rad_(heading0_rad) {}

void MultirotorTruth::derivative(double t_s, double yaw_rad, double& d_yaw,
                                 Eigen::Vector3d& d_p) const {
  const FlightRef r = plan_->at(t_s);
  d_yaw = r.yaw_rate_rad_s;
  d_p = heading_rotation(yaw_rad) * r.v_h_m_s;
}

void MultirotorTruth::advance_to(double t_s) {
  rk4_advance(t_s_, t_s, kMaxStep_s, yaw_rad_, p_ned_m_,
              [this](double t, double yaw, double& d_yaw, Eigen::Vector3d& d_p) { derivative(t, yaw, d_yaw, d_p); });
}

Eigen::Vector3d gravity_ned_m_s2(const navmath::wgs84::Geodetic& origin, const Eigen::Vector3d& p_ned_m) {
  const navmath::wgs84::Geodetic here = navmath::wgs84::geodetic_from_ned(origin, p_ned_m);
  const Eigen::Vector3d down_ecef = navmath::wgs84::ned_from_ecef(here.lat_rad, here.lon_rad).row(2).transpose();
  return navmath::wgs84::normal_gravity_m_s2(here.lat_rad, here.alt_m) *
         (navmath::wgs84::ned_from_ecef(origin.lat_rad, origin.lon_rad) * down_ecef);
}

MultirotorSample MultirotorTruth::sample(const WindModel& wind) const {
  const FlightRef r = plan_->at(t_s_);
  const double yaw = navmath::wrap_pi(yaw_rad_);
  const Eigen::Matrix3d rz = heading_rotation(yaw);
  const Eigen::Matrix3d& s = yaw_generator();
  const double psi_d = r.yaw_rate_rad_s, psi_dd = r.yaw_accel_rad_s2;

  MultirotorSample out;
  out.t_s = t_s_;
  out.motors_on = r.motors_on;
  out.p_ned_m = p_ned_m_;
  out.height_m = -p_ned_m_.z();
  out.height_agl_m = out.height_m - r.ground_m;
  out.v_ned_m_s = rz * r.v_h_m_s;
  out.a_ned_m_s2 = rz * (r.a_h_m_s2 + psi_d * s * r.v_h_m_s);
  const Eigen::Vector3d j_ned = rz * (r.j_h_m_s3 + 2.0 * psi_d * s * r.a_h_m_s2 + psi_dd * s * r.v_h_m_s +
                                      psi_d * psi_d * s * s * r.v_h_m_s);
  const double climb_m_s = -out.v_ned_m_s.z();
  out.wind_ned_m_s = wind.wind_ned_m_s(out.height_agl_m);
  const Eigen::Vector3d wind_rate = wind.wind_rate_ned_m_s2(out.height_agl_m, climb_m_s);
  out.g_ned_m_s2 = gravity_ned_m_s2(origin_, p_ned_m_);
  const double gamma = out.g_ned_m_s2.norm();
  // dg/dt along the path: the magnitude falls with height (3e-6 s^-2 per m/s), the local vertical
  // turns by v / R (kept so the rates are the attitude's exact derivative, to first order).
  const double dg_dh = navmath::wgs84::normal_gravity_m_s2(origin_.lat_rad, origin_.alt_m + out.height_m + 0.5) -
                       navmath::wgs84::normal_gravity_m_s2(origin_.lat_rad, origin_.alt_m + out.height_m - 0.5);
  const Eigen::Vector3d g_rate =
      dg_dh * climb_m_s * out.g_ned_m_s2 / gamma +
      gamma * Eigen::Vector3d(-out.v_ned_m_s.x() / meridian_radius_m_, -out.v_ned_m_s.y() / transverse_radius_m_, 0.0);
  // The tangent frame turns with the Earth: inertial acceleration = a + 2 w_ie x v (the
  // centrifugal part is in normal gravity).
  const Eigen::Vector3d coriolis = 2.0 * earth_rate_ned_.cross(out.v_ned_m_s);
  const Eigen::Vector3d coriolis_rate = 2.0 * earth_rate_ned_.cross(out.a_ned_m_s2);

  // Attitude from the thrust direction (see the header).
  const double k = drag_1_s_;
  const Eigen::Vector3d n =
      out.a_ned_m_s2 + coriolis - out.g_ned_m_s2 + k * (out.v_ned_m_s - out.wind_ned_m_s);
  const Eigen::Vector3d n_dot = j_ned + coriolis_rate - g_rate + k * (out.a_ned_m_s2 - wind_rate);
  const double n_norm = n.norm();
  const Eigen::Vector3d z_b = -n / n_norm;
  const Eigen::Vector3d y_psi{-std::sin(yaw), std::cos(yaw), 0.0};
  const Eigen::Vector3d x_b = y_psi.cross(z_b).normalized();
  const Eigen::Vector3d y_b = z_b.cross(x_b);
  out.r_nb.col(0) = x_b;
  out.r_nb.col(1) = y_b;
  out.r_nb.col(2) = z_b;
  out.q_nb = Eigen::Quaterniond(out.r_nb).normalized();
  out.euler_rad = navmath::euler_from_quat(out.q_nb);
  const double phi = out.euler_rad.x(), theta = out.euler_rad.y();

  // Body rates: z_b' = w_y x_b - w_x y_b.
  const Eigen::Vector3d z_b_dot = -(n_dot - z_b.dot(n_dot) * z_b) / n_norm;
  const double w_x = -y_b.dot(z_b_dot), w_y = x_b.dot(z_b_dot);
  const double theta_dot = (w_y - psi_d * std::cos(theta) * std::sin(phi)) / std::cos(phi);
  const double w_z = -theta_dot * std::sin(phi) + psi_d * std::cos(theta) * std::cos(phi);
  out.w_nb_b_rad_s = {w_x, w_y, w_z};

  const Eigen::Matrix3d r_bn = out.r_nb.transpose();
  out.gyro_rad_s = out.w_nb_b_rad_s + r_bn * earth_rate_ned_;
  out.accel_m_s2 = r_bn * (out.a_ned_m_s2 + coriolis - out.g_ned_m_s2);
  out.mag_uT = r_bn * field_ned_uT_;
  out.thrust_m_s2 = r.motors_on ? -z_b.dot(out.a_ned_m_s2 + coriolis - out.g_ned_m_s2) : 0.0;
  out.thrust_ratio = out.thrust_m_s2 / gamma;
  out.moving = out.v_ned_m_s.norm() > 1e-6 || std::abs(psi_d) > 1e-9 || w_x * w_x + w_y * w_y > 1e-18;
  return out;
}

}  // namespace insd::sim
