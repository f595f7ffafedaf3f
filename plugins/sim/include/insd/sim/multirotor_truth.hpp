// The simulated multirotor's true motion and the ideal sensor readings it implies.
//
// Frames: navigation = NED tangent plane at the take-off point; body = FRD; heading frame H = NED
// turned by the yaw psi. The vehicle flies its plan exactly (a perfect position controller):
// psi and p_n are integrated by RK4 from the plan's v_n = Rz(psi) v_h; velocity, acceleration and
// jerk are closed-form:
//   a_n = Rz (v_h' + psi' S v_h),   j_n = Rz (v_h'' + 2 psi' S v_h' + psi'' S v_h + psi'^2 S^2 v_h)
// with S = d(Rz)/d(psi) Rz^T = [[0,-1,0],[1,0,0],[0,0,0]].
//
// Forces (per unit mass): thrust -T/m along body z, gravity g_n, rotor drag on the body-horizontal
// air-relative velocity D_b = -k P R^T (v_n - w_n) with P = diag(1, 1, 0) (blade flapping and
// induced drag, linear in airspeed: PX4 EKF2's EKF2_BCOEF/MCOEF model). The tangent frame turns
// with the Earth, so the inertial acceleration is a_i = a_n + 2 w_ie x v_n (the centrifugal part
// is inside normal gravity; 1.5e-3 m/s^2 at 10 m/s, kept: an INS mechanisation includes it):
//   a_i = g_n + R (-T/m e3 + D_b)
// The attitude FOLLOWS: R^T (a_i - g_n + k (v_n - w_n)) has no body x/y component (P removes only
// the z one), so the body z axis is along n = a_i - g_n + k (v_n - w_n):
//   z_b = -n / |n|, x_b = normalise(y_psi x z_b) with y_psi = (-sin psi, cos psi, 0) (so the ZYX
//   yaw of R is exactly psi), y_b = z_b x x_b;  T/m = -z_b . (a_i - g_n).
// Ideal sensors, derived from that dynamics (nothing added afterwards):
//   accel = R^T (a_i - g_n) = -T/m e3 + D_b       (the accelerometer sees the drag, not the tilt:
//           its body-horizontal part is -k (v_b - R^T w_n)), g_n = WGS-84 normal gravity at the
//           point's latitude and height along its local vertical (gravity_ned_m_s2())
//   gyro  = w_nb_b + R^T w_ie_n, with w_nb_b from z_b' (n' = j_n + 2 w_ie x a_n - g_n' + k (a_n - w_n')):
//           w_x = -y_b . z_b', w_y = x_b . z_b', and w_z from the ZYX kinematics with psi':
//           theta' = (w_y - psi' cos(theta) sin(phi)) / cos(phi), w_z = -theta' sin(phi) +
//           psi' cos(theta) cos(phi)
//   mag   = R^T m_n (the motors' field is added by the source, rotor_effects.hpp)
// On the ground (before take-off, after landing) the wind is zero (wind_model.hpp's ground layer)
// and the vehicle is at rest, so the same equations give a level attitude and accel = -g.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/wgs84.hpp"
#include "insd/sim/flight_plan.hpp"
#include "insd/sim/wind_model.hpp"

namespace insd::sim {

struct MultirotorSample {
  double t_s = 0.0;
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d r_nb = Eigen::Matrix3d::Identity();
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();   // roll, pitch, yaw (ZYX)
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_ned_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d g_ned_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_nb_b_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();    // ideal w_ib in body
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();    // ideal specific force in body
  Eigen::Vector3d mag_uT = Eigen::Vector3d::Zero();        // ideal Earth field in body
  double thrust_m_s2 = 0.0;        // T/m (0 with the motors off)
  double thrust_ratio = 0.0;       // T / (m g): 1 in hover, 0 with the motors off
  double height_m = 0.0;           // above the take-off point
  double height_agl_m = 0.0;       // above the ground under the vehicle (a landing may be higher)
  bool motors_on = false;
  bool moving = false;
};

class MultirotorTruth {
 public:
  MultirotorTruth() = default;
  MultirotorTruth(const FlightPlan* plan, const navmath::wgs84::Geodetic& origin,
                  double heading0_rad, double drag_1_s, const Eigen::Vector3d& field_ned_uT);

  void advance_to(double t_s);  // RK4 steps of at most kMaxStep_s
  MultirotorSample sample(const WindModel& wind) const;
  double time_s() const { return t_s_; }

  static constexpr double kMaxStep_s = 0.005;

 private:
  void derivative(double t_s, double yaw_rad, double& d_yaw, Eigen::Vector3d& d_p) const;

  const FlightPlan* plan_ = nullptr;
  navmath::wgs84::Geodetic origin_{};
  Eigen::Vector3d earth_rate_ned_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d field_ned_uT_ = Eigen::Vector3d::Zero();
  double meridian_radius_m_ = 0.0, transverse_radius_m_ = 0.0;
  double drag_1_s_ = 0.0;
  double t_s_ = 0.0;
  double yaw_rad_ = 0.0;
  Eigen::Vector3d p_ned_m_ = Eigen::Vector3d::Zero();
};

// Gravity (WGS-84 normal gravity: gravitation + centrifugal) at p_ned_m, in the origin's NED
// frame: its magnitude at the point's latitude and height, along the point's local vertical (which
// leans by |p_horizontal| / R from the tangent frame's down: 1.6e-4 rad per km).
Eigen::Vector3d gravity_ned_m_s2(const navmath::wgs84::Geodetic& origin, const Eigen::Vector3d& p_ned_m);

// Rz(psi): heading frame -> NED.
Eigen::Matrix3d heading_rotation(double yaw_rad);

}  // namespace insd::sim
