// The motor currents' field at a multirotor's magnetometer, learnt and removed (issue 17, item 4).
//
// Model: the currents follow the thrust, so their field is a fixed body vector times the thrust
// ratio r = T / (m g) (ArduPilot's compassmot measures the same vector against throttle):
//     m_b = R_nb^T m_ned + c r + noise        (c: uT per unit thrust ratio, body FRD)
// insd sees no throttle: r comes from the body-z specific force, r ~ -f_z / g (exact in hover
// and level flight, where thrust is the only body-z force), low-passed against the rotors'
// vibration; at rest on the ground the motors are stopped, r = 0.
//
// Learning: c is a 3-state Kalman filter (random walk) fed by what the field's own shape says,
// not by the heading: with the motors' part removed, the reading levelled by the INS's tilt must
// have the reference's horizontal magnitude and vertical component (norm and dip, both
// independent of the heading). Each sample observes c along the measured horizontal direction
// and along body-down, times r; the direction across the horizontal field, the one that moves the
// heading, is seen as the vehicle yaws (the horizontal field sweeps the body), so turns and yaw
// spins teach it, and until they have, the heading update is de-weighted by what is not known.
// (Learning against the INS heading was tried first: on the simulated flights the INS heading
// itself jumps by several degrees at take-off with no motor field at all, and the learnt vector
// absorbed that.) The reference is the field read at rest with the motors stopped, levelled by
// the INS, else the site's.
//
// Gating: until c is known, a reading that moves with thrust is de-weighted: heading_var_rad2()
// is the variance the coefficient's remaining uncertainty puts on the magnetic heading at the
// current thrust (zero on the ground, large at take-off before learning, small once learnt).
//
// Trusting the tilt: norm and dip are read through the INS's tilt, and on the simulated
// multirotor flights that tilt is 3-5 deg off for ~15 s after take-off while its covariance says
// 0.7 deg; learning then took 1.5-2.5 uT that was not there. So learning waits until the motors
// have run for settle_s without a stop, and one sample moves the coefficient by at most
// max_rate_uT_s x dt (a tilt error that outlasts the wait, a disturbance inside the gate). The rest
// reference's norm and dip come from the magnetometer against the accelerometer, not the INS.
// With these, a flight with no motor field learns 0.5 uT (was 2.5 uT).
//
// On by default for a multirotor (motor_field = "auto"), with the wind walking at gust rate: the
// two together end the survey's 20 s outage 3.3 m off instead of 27 m, and bring the heading RMSE
// of the tuned-on flights from 3.4-3.6 deg to 1.0-1.7 deg (held out 5.4 -> 2.0 deg). Either one
// alone is worse: a freer wind state turns a wrong heading into velocity error.
//
// Plain values, fixed size, no allocation: it runs on the estimator thread.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace insd::ins {

struct MotorFieldParams {
  double prior_uT = 10.0;          // 1-sigma of each coefficient before learning (uT per unit r)
  double walk_uT_sqrt_s = 0.03;    // its random walk (battery sag, wiring moving): uT/sqrt(s)
  double sensor_noise_uT = 0.5;    // per-axis noise of one sample (the chip's plus its LSB)
  // What the model misses, as an attitude error: the INS's tilt wanders by about a degree for
  // seconds at a time (take-off, vibration), which the field's norm and dip see as |m| x that. It
  // is correlated over error_time_s, so each sample is weighted as one of that many.
  double attitude_error_deg = 1.0;
  double error_time_s = 10.0;
  // Norm and dip are read through the tilt: no learning while the INS's own tilt sigma is above
  // this (the take-off transient, a fresh alignment), when the tilt, not the motors, is the news.
  double max_tilt_sigma_deg = 0.5;
  // The INS's covariance does not see all of it: after take-off the tilt is several degrees off
  // for ~15 s while its sigma says 0.7 deg. So nothing is learnt until the motors have run this
  // long without a stop (a landing starts the clock again).
  double settle_s = 30.0;
  // One sample may move the coefficient by at most this rate: a tilt error that outlives the
  // settling, or a disturbance inside the gate, teaches at most this much per second.
  double max_rate_uT_s = 0.2;
  double thrust_tau_s = 0.1;       // low-pass of the specific force (rotor vibration out)
  double gate_chi2 = 25.0;         // a residual beyond this (2 dof) is a disturbance: not learnt
};

class MotorFieldCompensation {
 public:
  void configure(const MotorFieldParams& p);
  // Forgets the coefficient and the reference (a new vehicle, a test).
  void reset();

  // The thrust-ratio proxy from the latest body specific force (FRD, m/s^2) and gravity (m/s^2).
  void observe_thrust(double dt_s, const Eigen::Vector3d& accel_b_m_s2, bool at_rest, double g_m_s2);
  double thrust_ratio() const { return at_rest_ ? 0.0 : thrust_ratio_; }

  // At rest (motors stopped): the reference field. Its vertical component and horizontal
  // magnitude come from the magnetometer against the accelerometer (at rest the specific force
  // is gravity's reaction, exactly, whatever the INS's tilt: a still-settling tilt of 1-3 deg
  // put a 1-2 uT error into the reference, which flight then learnt as a motor field); only the
  // horizontal direction (the magnetic north the heading gate needs) is the INS's.
  void observe_reference(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_b_uT,
                         const Eigen::Vector3d& accel_b_m_s2);
  // The site's field (NED), used until a rest has given one. Non-finite: none.
  void set_site_reference(const Eigen::Vector3d& field_ned_uT);
  bool reference_known() const { return have_rest_ref_ || have_site_ref_; }
  Eigen::Vector3d reference_ned_uT() const { return have_rest_ref_ ? rest_ref_ned_uT_ : site_ref_ned_uT_; }

  // One learning step from the raw reading (body, uT) at attitude q_nb, whose tilt error has
  // variance tilt_var_rad2 (rad^2). False when not learnt (no reference, no thrust, gated out).
  bool learn(double dt_s, const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_b_uT, double tilt_var_rad2);

  // The reading without the motor field at the current thrust.
  Eigen::Vector3d compensate(const Eigen::Vector3d& mag_b_uT) const { return mag_b_uT - coeff_uT_ * thrust_ratio(); }
  // Variance (rad^2) the coefficient's uncertainty puts on the magnetic heading now.
  double heading_var_rad2(const Eigen::Quaterniond& q_nb) const;

  // The motors have run for settle_s: what norm and dip say now is not the take-off's tilt error.
  bool settled() const { return running_s_ >= p_.settle_s; }

  const Eigen::Vector3d& coefficient_uT() const { return coeff_uT_; }
  Eigen::Vector3d coefficient_var_uT2() const { return p_uT2_.diagonal(); }

 private:
  MotorFieldParams p_{};
  Eigen::Vector3d coeff_uT_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d p_uT2_ = Eigen::Matrix3d::Zero();  // its covariance
  double thrust_ratio_ = 0.0;
  bool have_thrust_ = false;
  bool at_rest_ = true;
  double running_s_ = 0.0;  // how long the motors have run without a stop
  Eigen::Vector3d rest_ref_ned_uT_ = Eigen::Vector3d::Zero();
  int rest_samples_ = 0;
  bool have_rest_ref_ = false;
  Eigen::Vector3d site_ref_ned_uT_ = Eigen::Vector3d::Zero();
  bool have_site_ref_ = false;
};

}  // namespace insd::ins
