#include "insd/attitude/handover_motor_field.hpp"

#include <cmath>

namespace insd::attitude {

void observe_thrust(HandoverMotorField& m, const HandoverMotorFieldParams& p, const Eigen::Vector3d& accel_b_m_s2,
                    bool at_rest, double gravity_m_s2, double dt_s) {
  m.at_rest = at_rest;
  m.thrust.update(accel_b_m_s2.z(), gravity_m_s2, dt_s, p.thrust_tau_s);
}

void decide(HandoverMotorField& m, const HandoverMotorFieldParams& p, bool raw_field_disturbed) {
  if (m.phase != HandoverMotorField::Phase::kArmed) return;
  const bool running = thrust_ratio(m) >= p.min_thrust_ratio;
  m.phase = raw_field_disturbed && running ? HandoverMotorField::Phase::kLearning : HandoverMotorField::Phase::kNone;
  m.sum_uT.setZero();
  m.learnt_s = 0.0;
}

bool learn(HandoverMotorField& m, const HandoverMotorFieldParams& p, const Eigen::Quaterniond& q_nb,
           const Eigen::Vector3d& mag_b_uT, const Eigen::Vector3d& reference_ned_uT, double dt_s) {
  if (m.phase != HandoverMotorField::Phase::kLearning) return m.phase == HandoverMotorField::Phase::kKnown;
  const double r = thrust_ratio(m);
  if (r < p.min_thrust_ratio || !(dt_s > 0.0)) return false;  // landed meanwhile: wait for thrust
  m.sum_uT += dt_s * (mag_b_uT - q_nb.conjugate() * reference_ned_uT) / r;
  m.learnt_s += dt_s;
  if (m.learnt_s < p.learn_s) return false;
  m.coeff_uT = m.sum_uT / m.learnt_s;
  m.phase = HandoverMotorField::Phase::kKnown;
  return true;
}

Eigen::Vector3d reference_field_ned_uT(double norm_uT, double dip_rad, double declination_rad) {
  const double h = norm_uT * std::cos(dip_rad);
  return {h * std::cos(declination_rad), h * std::sin(declination_rad), norm_uT * std::sin(dip_rad)};
}

}  // namespace insd::attitude
