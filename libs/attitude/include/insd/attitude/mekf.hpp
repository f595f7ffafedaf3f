// Multiplicative (error-state) EKF on the unit quaternion, with gyro-bias states.
//
// Nominal state: q_nb (body -> NED) and the gyro bias b (body, rad/s). Error state (6):
//   q_true = exp(dtheta) * q_nb  (dtheta: a small rotation about the NED axes, so the attitude
//   variances are directly about N, E, D), b_true = b + db.
// Propagation integrates the bias-corrected gyro on the quaternion (no singularity anywhere).
// Updates:
//   - accelerometer: the gravity direction, f_b ~ R_nb^T (0, 0, -g). Noise grows with | |f| - g |
//     (dynamic acceleration), the update is skipped beyond a hard limit or when its innovation
//     fails a chi-square test (3 dof);
//   - magnetometer: the heading of the tilt-compensated field (scalar), with a gain that may move
//     only the rotation about NED down (and the bias component about the body's vertical), so a
//     magnetic disturbance cannot tilt the estimate; skipped when the field's norm or dip departs
//     from the reference (MagGate) or its innovation fails a chi-square test (1 dof);
//   - rest: the low-passed gyro observes the bias directly (fast bias learning).
// Fixed-size Eigen only: no heap allocation anywhere.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/attitude/ekf_health.hpp"
#include "insd/attitude/mag_gate.hpp"
#include "insd/attitude/rest_params.hpp"

namespace insd::attitude {

struct MekfParams {
  double gravity_m_s2 = 9.81;
  double gyro_noise_rad_s_rthz = 0.002;   // angle random walk (rad/s/sqrt(Hz))
  double bias_walk_rad_s2_rthz = 2e-5;    // gyro bias random walk (rad/s^2/sqrt(Hz))
  // Gyro scale-factor error (1 sigma, fraction): an angle error proportional to the rotation, which
  // no white noise models. Its variance is let grow by gyro_scale_sigma^2 per radian turned about
  // each body axis (an error correlated over about a radian of rotation), so right after a turn
  // gravity and the field are weighted as the turn deserves; at rest only the noise's own rate adds.
  double gyro_scale_sigma = 0.0;
  double accel_lpf_tau_s = 1.0;           // low-pass of the specific force in NED (0 = off): hand
                                          // or vehicle accelerations average out, gravity stays
  double accel_noise_m_s2 = 1.0;          // accelerometer noise incl. vibration, correlation (1 sigma)
  double accel_dyn_gain = 3.0;            // extra sigma per m/s^2 of | |f| - g |
  double accel_reject_m_s2 = 2.0;         // | |f| - g | beyond this: skipped
  double accel_gate_chi2 = 16.27;         // chi-square 3 dof, 99.9 %
  double heading_noise_rad = 0.5;         // of the magnetometer heading incl. slow disturbances
  double mag_gate_chi2 = 10.83;           // chi-square 1 dof, 99.9 %
  double rest_bias_noise_rad_s = 0.002;   // the low-passed gyro as a bias measurement at rest
  double declination_rad = 0.0;
  double init_tilt_sigma_rad = 0.03;      // static alignment: how well the first sample knows tilt
  double init_heading_sigma_rad = 0.1;
  double init_bias_sigma_rad_s = 0.01;
  double max_att_var_rad2 = 1.0;          // covariance bounds (a lost filter stays numerically sane)
  double max_bias_var = 1e-2;
  MagGateParams mag{};
  RestParams rest{};
};

struct MekfState {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();  // bias-corrected, last gyro sample
  Eigen::Vector3d last_accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_lp_ned_m_s2 = Eigen::Vector3d::Zero();  // low-passed specific force, NED
  bool accel_lp_primed = false;
  RestState rest{};
  MagGateState mag_gate{};
  EkfHealth health{};
};

class Mekf {
 public:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  explicit Mekf(const MekfParams& params = {});

  void set_site_field(const Eigen::Vector3d& field_ned_uT) { gate_.set_site_field(field_ned_uT); }
  // One IMU sample: rest test, propagation over dt_s, accelerometer and rest updates.
  void update_imu(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s);
  void update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s);
  void update_accel(const Eigen::Vector3d& accel_m_s2, double dt_s);
  void update_mag(const Eigen::Vector3d& mag_uT, double dt_s);

  const Eigen::Quaterniond& q_nb() const { return s_.q_nb; }
  const MekfState& state() const { return s_; }
  void set_state(const MekfState& s);
  void reset();
  void reset_to(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias_rad_s);

 private:
  void apply_correction(const Eigen::Matrix<double, 6, 1>& dx);
  void guard();
  void align_tilt(const Eigen::Vector3d& accel_m_s2);

  MekfParams p_;
  MekfState s_;
  navmath::RestDetector rest_;
  MagGate gate_;
};

}  // namespace insd::attitude
