#include "insd/attitude/complementary_filter.hpp"

#include <algorithm>
#include <cmath>

#include "insd/attitude/alignment.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::attitude {

namespace {

// Linear fade: 1 at x = 0, 0 at x >= limit.
double fade(double x, double limit) { return std::clamp(1.0 - x / limit, 0.0, 1.0); }

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The integral action of a correction error_n (NED, rad) on the body gyro bias, with gain ki
// (1/s per second of error), bounded to the bias class.
void learn_bias(Eigen::Vector3d& bias_rad_s, const Eigen::Quaterniond& q_nb,
                const Eigen::Vector3d& error_n, double ki, double bias_max_rad_s) {
  bias_rad_s -= ki * (q_nb.conjugate() * error_n);
  bias_rad_s = bias_rad_s.cwiseMax(-bias_max_rad_s).cwiseMin(bias_max_rad_s);
}

}  // namespace

ComplementaryFilter::ComplementaryFilter(const ComplementaryParams& params)
    : params_(params), rest_(rest_config(params.rest)), gate_(params.mag) {}

void ComplementaryFilter::reset() {
  state_ = ComplementaryState{};
  rest_.reset();
  gate_ = MagGate(params_.mag);
}

void ComplementaryFilter::reset_to(const Eigen::Quaterniond& q_nb,
                                   const Eigen::Vector3d& gyro_bias_rad_s) {
  // The Earth's field did not change with the estimator: the reference the gate learnt (on the
  // ground, motors off) is kept, so a field the running motors disturb is still seen as disturbed
  // and does not pull the handed heading. The unused clock starts again: the heading is fresh.
  // So does the thrust the motors make: its low-pass goes on.
  MagGateState gate = gate_.state();
  gate.disturbed_s = 0.0;
  const HandoverMotorField thrust = state_.motor_field;
  reset();
  gate_.restore(gate);
  state_.mag_gate = gate;
  state_.motor_field.thrust = thrust.thrust;
  state_.motor_field.at_rest = thrust.at_rest;
  arm(state_.motor_field, params_.motor_field);
  state_.q_nb = q_nb.normalized();
  state_.gyro_bias_rad_s = gyro_bias_rad_s;
  state_.health.initialising = false;
  state_.health.heading_initialised = true;
}

void ComplementaryFilter::set_state(const ComplementaryState& s) {
  state_ = s;
  rest_.restore(s.rest);
  gate_.restore(s.mag_gate);
}

void ComplementaryFilter::update_imu(const Eigen::Vector3d& gyro_rad_s,
                                     const Eigen::Vector3d& accel_m_s2, double dt_s) {
  if (!finite(gyro_rad_s) || !finite(accel_m_s2) || !(dt_s > 0.0)) return;
  const bool rest = rest_.update(gyro_rad_s, accel_m_s2, dt_s, state_.gyro_bias_rad_s);
  state_.rest = rest_.state();
  state_.health.at_rest = rest;
  observe_thrust(state_.motor_field, params_.motor_field, accel_m_s2, rest, params_.gravity_m_s2, dt_s);
  if (rest) {
    // At rest the low-passed gyro reads only its bias.
    const double k = std::clamp(dt_s / params_.bias_tau_rest_s, 0.0, 1.0);
    state_.gyro_bias_rad_s += k * (rest_.gyro_mean_rad_s() - state_.gyro_bias_rad_s);
  }
  update_gyro(gyro_rad_s, dt_s);
  update_accel(accel_m_s2, dt_s);
}

void ComplementaryFilter::update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s) {
  if (!finite(gyro_rad_s) || !(dt_s > 0.0)) return;
  state_.rate_rad_s = gyro_rad_s - state_.gyro_bias_rad_s;
  if (state_.health.initialising) return;
  state_.q_nb = (state_.q_nb * navmath::quat_exp(state_.rate_rad_s * dt_s)).normalized();
  // The heading the gyro may lose while the field is not used: residual bias plus scale error on
  // the turn about the vertical.
  const double vertical_rate_rad_s = std::abs((state_.q_nb * state_.rate_rad_s).z());
  state_.heading_drift_bound_rad = std::min(
      state_.heading_drift_bound_rad +
          (params_.gyro_drift_rad_s + params_.gyro_scale_tol * vertical_rate_rad_s) * dt_s,
      M_PI);
  // ... and the tilt, from the whole turn (a scale error on any axis tilts the vertical).
  state_.tilt_drift_bound_rad = std::min(
      state_.tilt_drift_bound_rad +
          (params_.gyro_drift_rad_s + params_.gyro_scale_tol * state_.rate_rad_s.norm()) * dt_s,
      M_PI);
}

void ComplementaryFilter::update_accel(const Eigen::Vector3d& accel_m_s2, double dt_s) {
  auto& h = state_.health;
  const double f_norm = accel_m_s2.norm();
  if (!finite(accel_m_s2) || !(f_norm > 1e-3) || !(dt_s > 0.0)) return;
  if (h.initialising) {
    state_.q_nb = align_from_accel(accel_m_s2);
    h.initialising = false;
    return;
  }
  const double weight = fade(std::abs(f_norm - params_.gravity_m_s2), params_.accel_fade_m_s2) *
                        fade(state_.rate_rad_s.norm(), params_.rate_fade_rad_s);
  h.accel_weight = weight;
  h.accel_rejected = weight <= 0.0;
  h.accel_down_weighted = weight > 0.0 && weight < 0.999;
  if (h.accel_rejected) return;

  // The rotation (world side, horizontal axis) that turns the measured specific force to "up".
  const Eigen::Vector3d f_n = state_.q_nb * (accel_m_s2 / f_norm);
  const Eigen::Vector3d up_n(0.0, 0.0, -1.0);
  const Eigen::Vector3d axis = f_n.cross(up_n);
  const double angle = std::atan2(axis.norm(), f_n.dot(up_n));
  if (axis.norm() < 1e-12) return;
  const Eigen::Vector3d error_n = angle * axis.normalized();
  // A horizontal acceleration hardly changes |f| (g + a^2 / 2g) but tilts it by a / g: while the
  // specific force moves about its low-passed value in NED (where a turn does not move it) the
  // accelerometer resolves the vertical no better than that.
  const Eigen::Vector3d f_n_m_s2 = state_.q_nb * accel_m_s2;
  if (!state_.accel_lp_n_valid) state_.accel_lp_n_m_s2 = f_n_m_s2;
  state_.accel_lp_n_valid = true;
  const double accel_activity_rad =
      (f_n_m_s2 - state_.accel_lp_n_m_s2).norm() / params_.gravity_m_s2;
  state_.accel_lp_n_m_s2 +=
      std::clamp(dt_s / params_.accel_activity_tau_s, 0.0, 1.0) * (f_n_m_s2 - state_.accel_lp_n_m_s2);
  // After a fast turn the gyro's tilt is worth less than the accelerometer's: the gain grows with
  // what the gyro may have lost (tilt_drift_bound) against what the accelerometer resolves. The
  // fade enters squared: a down-weighted sample is one whose error is partly not tilt.
  const double boost =
      std::min(1.0 + state_.tilt_drift_bound_rad /
                         (params_.accel_tilt_resolution_rad + accel_activity_rad),
               params_.gain_boost_max);
  const double k = std::clamp(weight * weight * boost * dt_s / params_.tau_accel_s, 0.0, 1.0);
  state_.q_nb = (navmath::quat_exp(k * error_n) * state_.q_nb).normalized();
  state_.tilt_drift_bound_rad *= 1.0 - k;
  // Integral action: a persistent tilt error is a gyro bias about the horizontal axes.
  // Driven only by trusted samples (fade and accelerometer activity, squared): a dynamic
  // acceleration is a tilt error the bias did not cause.
  const double trust =
      weight * params_.accel_tilt_resolution_rad / (params_.accel_tilt_resolution_rad + accel_activity_rad);
  const double ki = trust * trust * dt_s / (params_.tau_accel_s * params_.bias_tau_motion_s);
  learn_bias(state_.gyro_bias_rad_s, state_.q_nb, error_n, ki, params_.bias_max_rad_s);
}

bool ComplementaryFilter::learning_motor_field(const Eigen::Vector3d& mag_uT, double dt_s) {
  auto& mf = state_.motor_field;
  if (mf.phase == HandoverMotorField::Phase::kArmed) {
    MagGate probe = gate_;  // the gate's verdict on the raw field, without moving its reference
    decide(mf, params_.motor_field, gate_.state().valid && !probe.accept(state_.q_nb * mag_uT, dt_s));
  }
  if (mf.phase != HandoverMotorField::Phase::kLearning) return false;
  const MagGateState& ref = gate_.state();
  learn(mf, params_.motor_field, state_.q_nb, mag_uT,
        reference_field_ned_uT(ref.ref_norm_uT, ref.ref_dip_rad, params_.declination_rad), dt_s);
  state_.mag_unused_s += dt_s;
  state_.health.mag_rejected = true;
  return true;
}

void ComplementaryFilter::update_mag(const Eigen::Vector3d& raw_mag_uT, double dt_s) {
  auto& h = state_.health;
  if (!finite(raw_mag_uT) || !(raw_mag_uT.norm() > 1e-6) || !(dt_s > 0.0) || h.initialising) return;
  if (h.heading_initialised && learning_motor_field(raw_mag_uT, dt_s)) return;
  const Eigen::Vector3d mag_uT = compensate(state_.motor_field, raw_mag_uT);
  const Eigen::Vector3d m_n = state_.q_nb * mag_uT;
  const double heading = field_heading_ned_rad(m_n);
  if (!std::isfinite(heading)) {
    h.mag_rejected = true;
    return;
  }
  if (!h.heading_initialised) {
    state_.q_nb = rotate_about_down(state_.q_nb, params_.declination_rad - heading);
    gate_.reset_learnt();
    gate_.accept(state_.q_nb * mag_uT, dt_s);
    state_.mag_gate = gate_.state();
    state_.mag_unused_s = 0.0;
    state_.heading_drift_bound_rad = 0.0;
    state_.tilt_drift_bound_rad = 0.0;
    state_.mag_reacquiring = false;
    h.heading_initialised = true;
    h.mag_rejected = false;
    h.mag_disturbed = false;
    return;
  }
  const double error = navmath::wrap_pi(params_.declination_rad - heading);
  const bool gate_ok = gate_.accept(m_n, dt_s);
  const bool consistent =
      std::abs(error) <= params_.mag_heading_tol_rad + state_.heading_drift_bound_rad;
  h.mag_norm_ratio = gate_.state().norm_ratio;
  h.mag_disturbed = !gate_ok || !consistent;
  if (h.mag_disturbed && !state_.mag_reacquiring) {
    state_.mag_unused_s += dt_s;
    h.mag_rejected = true;
    // Disturbed for longer than any magnet passing by: the new field is the normal one.
    if (state_.mag_unused_s > params_.mag_reject_max_s) {
      state_.mag_reacquiring = true;
      gate_.reset_learnt();
    }
    state_.mag_gate = gate_.state();
    return;
  }
  state_.mag_gate = gate_.state();
  // Re-acquisition ends once the heading agrees with the field again.
  if (state_.mag_reacquiring && std::abs(error) <= params_.mag_heading_tol_rad) {
    state_.mag_reacquiring = false;
  }
  const bool reacquiring = state_.mag_reacquiring;
  state_.mag_unused_s = 0.0;
  h.mag_rejected = false;
  // The field's heading is only as good as the tilt it is levelled with: a tilt error turns into
  // a heading error through tan(dip).
  const double mag_resolution_rad =
      params_.mag_heading_resolution_rad +
      std::abs(std::tan(gate_.state().ref_dip_rad)) * state_.tilt_drift_bound_rad;
  const double boost =
      reacquiring ? 1.0 / params_.mag_reacquire_factor
                  : std::min(1.0 + state_.heading_drift_bound_rad / mag_resolution_rad,
                             params_.gain_boost_max);
  const double gain = field_gain(state_.motor_field, params_.motor_field);  // < 1: compensated
  const double k = std::clamp(gain * boost * dt_s / params_.tau_mag_s, 0.0, 1.0);
  state_.q_nb = rotate_about_down(state_.q_nb, k * error);
  // The heading is now known to the field's accuracy again, as fast as the correction pulls it.
  state_.heading_drift_bound_rad *= 1.0 - k;
  if (reacquiring) return;  // a large re-acquisition error is not a bias
  const Eigen::Vector3d error_n(0.0, 0.0, error);
  const double ki = gain * dt_s / (params_.tau_mag_s * params_.bias_tau_motion_s);
  learn_bias(state_.gyro_bias_rad_s, state_.q_nb, error_n, ki, params_.bias_max_rad_s);
}

}  // namespace insd::attitude
