// The motors' field at a multirotor's magnetometer, learnt by the complementary fallback at a
// failover from the heading it was handed (issue 17, item 4).
//
// Model (the INS's, libs/ins motor_field_compensation.hpp): the motor currents follow the thrust,
// so their field is a fixed body vector times the thrust ratio r ~ -f_z / g (low-passed against
// the rotors' vibration; 0 at rest, motors stopped):
//     m_b = R_nb^T m_ned + c r
// The INS learns c slowly from the field's norm and dip while GNSS is good. The fallback has no
// such time, but at a failover it is handed a heading it trusts (the primary's, from before the
// disagreement window) and it keeps its own tilt and its Earth-field reference (norm and dip,
// learnt with the motors stopped, plus the declination): it knows R_nb and m_ned, so each sample
// of the next learn_s gives c = (m_b - R_nb^T m_ned) / r directly, and the average is kept.
// The compensated field then passes the norm/dip gate again and holds the handed heading (with
// the heading loop's integral action on the gyro's vertical bias, both at a reduced gain) instead
// of leaving the gyro to drift alone or following the motors' field.
//
// Learnt only when it is needed: the raw field fails the gate at the first sample after the
// handover (a field the gate accepts is the Earth's: no compensation) and the motors run
// (r >= min_thrust_ratio). What the handed heading has wrong, e, goes into c (as the vehicle yaws
// it shows as a heading error between -e and +e), and so does the fallback's tilt error at the
// handover times the vertical field: hence field_gain below.
//
// Plain data and free functions, fixed size, no allocation: it runs on the estimator thread and
// lives in the filter's State (set_state restores it; it is not written to the state file).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/navmath/thrust_ratio.hpp"

namespace insd::attitude {

struct HandoverMotorFieldParams {
  bool enabled = false;           // a multirotor: the plugin sets it from the site's vehicle
  double learn_s = 2.0;           // average over this long after the handover (0.4 uT noise -> ~0.03 uT)
  double min_thrust_ratio = 0.3;  // below, the motors' field is too small to learn (or they are off)
  double thrust_tau_s = 0.1;      // low-pass of the body-z specific force (rotor vibration out)
  // The learnt vector carries the handover's errors: the fallback's tilt error times the vertical
  // field (~0.75 uT per degree at a 64 deg dip, i.e. ~2 deg of heading once the vehicle has turned)
  // and the handed heading's. So the compensated field corrects heading (and the gyro's vertical
  // bias) at this fraction of an undisturbed field's gain: time constant 4 x tau_mag (64 s).
  double field_gain = 0.25;
};

struct HandoverMotorField {
  enum class Phase : unsigned char { kNone, kArmed, kLearning, kKnown };
  Phase phase = Phase::kNone;
  Eigen::Vector3d coeff_uT = Eigen::Vector3d::Zero();  // c, body FRD, uT per unit thrust ratio
  Eigen::Vector3d sum_uT = Eigen::Vector3d::Zero();    // of the learning window's samples
  double learnt_s = 0.0;
  navmath::ThrustRatio thrust{};  // low-passed -f_z / g (navmath/thrust_ratio.hpp)
  bool at_rest = true;
};

// The thrust-ratio proxy from one IMU sample (body FRD specific force, m/s^2).
void observe_thrust(HandoverMotorField& m, const HandoverMotorFieldParams& p, const Eigen::Vector3d& accel_b_m_s2,
                    bool at_rest, double gravity_m_s2, double dt_s);
inline double thrust_ratio(const HandoverMotorField& m) { return m.at_rest ? 0.0 : m.thrust.value(); }

// At the handover: learn from the next samples if the field proves disturbed.
inline void arm(HandoverMotorField& m, const HandoverMotorFieldParams& p) {
  if (p.enabled) m.phase = HandoverMotorField::Phase::kArmed;
}

// The first sample after arm(): learning starts if the raw field failed the gate and the motors
// run; otherwise there is nothing to learn (phase kNone).
void decide(HandoverMotorField& m, const HandoverMotorFieldParams& p, bool raw_field_disturbed);

// One learning sample: the raw reading (body, uT) against the reference field (NED, uT) at the
// attitude q_nb. True once the window is complete (coeff_uT is known from then on).
bool learn(HandoverMotorField& m, const HandoverMotorFieldParams& p, const Eigen::Quaterniond& q_nb,
           const Eigen::Vector3d& mag_b_uT, const Eigen::Vector3d& reference_ned_uT, double dt_s);

// The reading without the motors' field at the current thrust (unchanged until it is known).
inline Eigen::Vector3d compensate(const HandoverMotorField& m, const Eigen::Vector3d& mag_b_uT) {
  if (m.phase != HandoverMotorField::Phase::kKnown) return mag_b_uT;
  return mag_b_uT - m.coeff_uT * thrust_ratio(m);
}

// The heading gain of the field relative to an undisturbed one (1 until a vector is known).
inline double field_gain(const HandoverMotorField& m, const HandoverMotorFieldParams& p) {
  return m.phase == HandoverMotorField::Phase::kKnown ? p.field_gain : 1.0;
}

// The Earth's field in NED from a reference norm and dip (positive down) and the declination.
Eigen::Vector3d reference_field_ned_uT(double norm_uT, double dip_rad, double declination_rad);

}  // namespace insd::attitude
