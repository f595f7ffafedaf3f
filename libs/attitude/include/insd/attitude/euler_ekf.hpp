// The seed paper's attitude EKF (section 2.1), made sound: state = Euler angles (roll, pitch,
// yaw, ZYX), propagated with eq. (1) by RK4 (eq. 2-4) at the IMU rate; observation = the
// accelerometer's specific force (eq. 11), which corrects roll and pitch; heading from the
// tilt-compensated magnetometer (eq. 7-9) as a scalar observation of yaw. Jacobians in
// euler_model.hpp (with the paper's typos corrected).
//
// Known limit, kept on purpose: eq. (1) is singular at +-90 deg pitch (sec/tan of theta). Near
// it the filter clamps pitch and flags a numerical fault; the quaternion MEKF has no such limit.
// The seed has no bias states: the runtime's calibration removes the gyro bias, and this core
// only refines it while at rest (outside the filter state).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/attitude/ekf_health.hpp"
#include "insd/attitude/mag_gate.hpp"
#include "insd/attitude/rest_params.hpp"

namespace insd::attitude {

struct EulerEkfParams {
  double gravity_m_s2 = 9.81;
  double gyro_noise_rad_s_rthz = 0.002;  // process noise through G (eq. 5), rad/s/sqrt(Hz)
  double accel_noise_m_s2 = 3.0; 
  double accel_dyn_gain = 10.0;          // extra sigma per m/s^2 of | |f| - g |
  double accel_reject_m_s2 = 2.0;
  double accel_gate_chi2 = 16.27;        // 3 dof, 99.9 %
  double heading_noise_rad = 0.5; 
  double mag_gate_chi2 = 10.83;          // 1 dof, 99.9 %
  double declination_rad = 0.0;
  double rest_bias_tau_s = 2.0;          // bias refinement at rest
  double max_pitch_rad = 1.5697;         // 89.94 deg: the model's singularity is at 90
  double init_tilt_sigma_rad = 0.03;
  double init_heading_sigma_rad = 0.1;
  MagGateParams mag{};
  RestParams rest{};
};

struct EulerEkfState {
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();  // roll, pitch, yaw
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();
  RestState rest{};
  MagGateState mag_gate{};
  EkfHealth health{};
};

class EulerEkf {
 public:
  explicit EulerEkf(const EulerEkfParams& params = {});

  void set_site_field(const Eigen::Vector3d& field_ned_uT) { gate_.set_site_field(field_ned_uT); }
  void update_imu(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s);
  void update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s);
  void update_accel(const Eigen::Vector3d& accel_m_s2);
  void update_mag(const Eigen::Vector3d& mag_uT, double dt_s);

  Eigen::Quaterniond q_nb() const;
  const EulerEkfState& state() const { return s_; }
  void set_state(const EulerEkfState& s);
  void reset();
  void reset_to(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias_rad_s);

 private:
  void guard();
  EulerEkfParams p_;
  EulerEkfState s_;
  navmath::RestDetector rest_;
  MagGate gate_;
};

}  // namespace insd::attitude
