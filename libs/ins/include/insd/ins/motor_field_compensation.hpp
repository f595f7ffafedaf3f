// The motor currents' field at a multirotor's magnetometer (issue 17, item 4): what the INS needs
// beside its motor-field state to read the magnetometer in flight.
//
// Model: the currents follow the thrust, so their field is a fixed body vector times the thrust
// ratio r = T / (m g) (ArduPilot's compassmot measures the same vector against throttle):
//     m_b = R_nb^T m_ned + c r + noise        (c: uT per unit thrust ratio, body FRD)
// insd sees no throttle: r comes from the body-z specific force (navmath/thrust_ratio.hpp), and
// at rest on the ground the motors are stopped, r = 0.
//
// c is three states of the INS's error-state filter (error_state.hpp kMotorField, a random walk
// from motor_field_prior_uT), and the magnetometer is fused on its three axes against the
// reference field (observations.hpp observe_mag_field_with_motors): heading, tilt and c in one
// update, with their correlations. So a heading read through a c still unknown says little, the
// part of c across the horizontal field is learnt where GNSS makes the heading known (the
// manoeuvres) or the vehicle yaws, and what c leaves unknown stays in the covariance, not in the
// heading. (A separate learner fed by the field's norm and dip came first: it saw only the part
// of c along the field and down, read both through the INS's tilt, so a degree of tilt error
// taught up to 1 uT that was not there, and its uncertainty reached the heading update as white
// noise, which averages away what is a bias: the flights' heading ran 2-4 deg off for minutes
// while the filter claimed 0.5 deg.)
//
// The reference: the site's field (its dip and declination) scaled to the norm the magnetometer
// read at rest with the motors stopped (a calibration's scale, a local anomaly's strength: the
// norm does not depend on the tilt); without a site field, the field read at rest, levelled by
// the accelerometer, its horizontal direction the INS's. The site's direction comes first because
// a field levelled by the accelerometer carries the accelerometer's bias as a tilt (on the
// simulated flights 1-2 deg of dip), and a three-axis update then holds the INS's tilt to it.

// Plain values, fixed size, no allocation: it runs on the estimator thread.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/thrust_ratio.hpp"

namespace insd::ins {

class MotorFieldCompensation {
 public:
  // The thrust ratio's low-pass (rotor vibration out).
  void configure(double thrust_tau_s);
  // Forgets the thrust and the rest reference (a new vehicle, a test).
  void reset();

  // The thrust-ratio proxy from the latest body specific force (FRD, m/s^2) and gravity (m/s^2).
  void observe_thrust(double dt_s, const Eigen::Vector3d& accel_b_m_s2, bool at_rest, double g_m_s2);
  double thrust_ratio() const { return at_rest_ ? 0.0 : thrust_.value(); }
  // 1-sigma of the proxy's own error: its scatter about a slower low-pass (the vibration the
  // fast one leaves; a manoeuvre's thrust change adds to it, which errs on the safe side).
  double thrust_ratio_sd() const { return at_rest_ ? 0.0 : std::sqrt(deviation_var_); }

  // At rest (motors stopped): the reference field's norm, and without a site field its shape: the
  // vertical component and horizontal magnitude from the magnetometer against the accelerometer
  // (at rest the specific force is gravity's reaction, whatever the INS's tilt), the horizontal
  // direction (the magnetic north) the INS's.
  void observe_reference(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& mag_b_uT,
                         const Eigen::Vector3d& accel_b_m_s2);
  // The site's field (NED), used until a rest has given one. Non-finite: none.
  void set_site_reference(const Eigen::Vector3d& field_ned_uT);
  bool reference_known() const { return have_rest_ref_ || have_site_ref_; }
  Eigen::Vector3d reference_ned_uT() const;

  // The reading without the motor field c (uT per unit thrust ratio) at the current thrust.
  Eigen::Vector3d compensate(const Eigen::Vector3d& mag_b_uT, const Eigen::Vector3d& coeff_uT) const {
    return mag_b_uT - coeff_uT * thrust_ratio();
  }

 private:
  double thrust_tau_s_ = 0.1;
  navmath::ThrustRatio thrust_{};
  navmath::ThrustRatio thrust_slow_{};
  double deviation_var_ = 0.0;
  bool at_rest_ = true;
  Eigen::Vector3d rest_ref_ned_uT_ = Eigen::Vector3d::Zero();
  double rest_norm_uT_ = 0.0;
  int rest_samples_ = 0;
  bool have_rest_ref_ = false;
  Eigen::Vector3d site_ref_ned_uT_ = Eigen::Vector3d::Zero();
  bool have_site_ref_ = false;
};

}  // namespace insd::ins
